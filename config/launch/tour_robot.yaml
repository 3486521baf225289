description: >
  The museum tour on a real Pepper: the tour_sim modules (speech_event listening to the head microphones
  included) with the NAOqi bridge's naoqi backend.
  Set the robot's address: dec launch tour_robot --set naoqi_bridge.robot_ip=192.168.1.20
  (NAOqi 2.9: --set naoqi_bridge.transport=tcps --set naoqi_bridge.port=9503 plus user and password).
  There is no simulator ground truth on a robot: people and faces come from person_detection and
  face_detection (as in tour_sim) and the pose from localization, which joins this profile when that module
  lands (until then pointing gestures fail for want of a pose while the mission goes on).
include: [tour_sim]
overrides:
  naoqi_bridge.backend: naoqi
  overt_attention.interface_overrides: []
  gesture_execution.interface_overrides: []
