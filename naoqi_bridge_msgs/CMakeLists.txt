cmake_minimum_required(VERSION 3.8)
project(naoqi_bridge_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/JointAnglesWithSpeed.msg"
  "msg/JointAngleTrajectory.msg"
  "msg/JointAnglesTrajectory.msg"
  "msg/AudioBuffer.msg"
  "msg/FadeRGB.msg"
  "action/SpeechWithFeedback.action"
  "action/RunLed.action"
  "action/PlayAudio.action"
  "srv/LoadAudioFile.srv"
  "srv/UnloadAudioFile.srv"
  "srv/SendAudioBuffer.srv"
  DEPENDENCIES builtin_interfaces std_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
