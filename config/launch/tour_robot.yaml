description: >
  The museum tour on a real Pepper: the tour_sim modules (speech_event listening to the head microphones
  included) with the NAOqi bridge's naoqi backend.
  Set the robot's address: dec launch tour_robot --set naoqi_bridge.robot_ip=192.168.1.20
  (NAOqi 2.9: --set naoqi_bridge.transport=tcps --set naoqi_bridge.port=9503 plus user and password).
  As in tour_sim, nothing reads a simulator topic: people and faces come from person_detection and
  face_detection, the pose from localization (Pepper's laser against the map of map_server). Your site's
  map and environment knowledge base (its start pose included) reach every node with
  --set map=PATH --set environment=PATH (the arguments of tour_sim; dec launch tour_robot --arguments).
include: [tour_sim]
overrides:
  naoqi_bridge.backend: naoqi
