description: >
  The museum tour on a real Pepper: the tour_sim modules (speech_event listening to the head microphones
  included) with the NAOqi bridge's naoqi backend.
  Set the robot's address: dec launch tour_robot --set naoqi_bridge.robot_ip=192.168.1.20
  (NAOqi 2.9: --set naoqi_bridge.transport=tcps --set naoqi_bridge.port=9503 plus user and password).
  person_detection comes with tour_sim and reads the robot's own camera topics.
  There is no simulator ground truth on a robot: faces come from face_detection and the pose from
  localization, which join this profile when those modules land (until then the mission waits for a
  visitor it cannot see, and pointing gestures fail for want of a pose while the mission goes on).
include: [tour_sim]
overrides:
  naoqi_bridge.backend: naoqi
  overt_attention.interface_overrides: []
  gesture_execution.interface_overrides: []
  behavior_controller.interface_overrides: []
