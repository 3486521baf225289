# Logical robot topic names -> ROS names. Every node resolves robot and camera topics here, never in code.
# Camera topics depend on the camera_type parameter (pepper: Pepper's own cameras through the NAOqi bridge;
# realsense: an Intel RealSense D435 mounted on the head). A node may override single entries with its
# topic_overrides parameter ("logical_name=/ros/name"), and ROS remapping applies on top.
robot:
  joint_states: /joint_states
  joint_angles: /joint_angles
  joint_angles_trajectory: /joint_angles_trajectory
  cmd_vel: /cmd_vel
  speech: /speech
  odom: /naoqi_driver/odom
  audio: /naoqi_driver/audio
  laser: /naoqi_driver/laser
  imu_torso: /naoqi_driver/imu/torso
  sonar_front: /naoqi_driver/sonar/front
  sonar_back: /naoqi_driver/sonar/back
  localization: /localization
  map: /map
cameras:
  pepper:
    color_image: /naoqi_driver/camera/front/image_raw
    color_info: /naoqi_driver/camera/front/camera_info
    depth_image: /naoqi_driver/camera/depth/image_raw
    depth_info: /naoqi_driver/camera/depth/camera_info
    bottom_image: /naoqi_driver/camera/bottom/image_raw
    bottom_info: /naoqi_driver/camera/bottom/camera_info
  realsense:
    color_image: /camera/color/image_raw
    color_info: /camera/color/camera_info
    depth_image: /camera/aligned_depth_to_color/image_raw
    depth_info: /camera/aligned_depth_to_color/camera_info
# image_transport convention: the compressed stream of an image topic is <topic>/compressed
compressed_suffix: /compressed
