cmake_minimum_required(VERSION 3.8)
project(tf2_msgs)

# The one message of ROS 2's tf2_msgs that the tour system uses (/tf and /tf_static), with the same
# package, name and definition, so ROS tools on other computers read our transforms. Where a ROS 2
# install provides tf2_msgs, put a COLCON_IGNORE file in this folder and the system's package is used.
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TFMessage.msg"
  DEPENDENCIES geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
