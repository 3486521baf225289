cmake_minimum_required(VERSION 3.8)
project(dec_interfaces)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
find_package(nav_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/Face.msg"
  "msg/FaceDetection.msg"
  "msg/Person.msg"
  "msg/PersonDetection.msg"
  "msg/SalientPoint.msg"
  "msg/SaliencyPeaks.msg"
  "msg/AttentionState.msg"
  "msg/TourEvent.msg"
  "srv/SetAttentionMode.srv"
  "srv/SetLanguage.srv"
  "srv/SetPose.srv"
  "srv/LoadMap.srv"
  "action/AnimateBehavior.action"
  "action/Gesture.action"
  "action/TTS.action"
  "action/SpeechRecognition.action"
  "action/ConversationManager.action"
  "action/NavigateToPose.action"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs nav_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
