description: Ground truth of robot_sim_bag (tools/record_robot_bag.py, scenario config/sim/robot_bag.yaml); times
  in seconds from the bag's start.
scenario: robot_bag
duration: 17.0
camera_fps: 5.0
visitors:
- id: amina
  position:
  - 3.6
  - 4.9
  height: 1.68
  view: front
  mutual_gaze: true
  says:
  - t: 2.51
    text: Hello robot, where is the mobile money exhibit?
- id: grace
  position:
  - 4.2
  - 4.0
  height: 1.62
  view: side
  mutual_gaze: false
  says:
  - t: 7.51
    text: This museum is wonderful, thank you.
robot_start:
- 1.5
- 4.5
- 0.0
drive:
- from: 11.27
  to: 14.27
  forward: 0.2
  turn: 0.0
- from: 14.27
  to: 15.77
  forward: 0.0
  turn: 0.1
- from: 15.77
  to: 17.27
  forward: 0.0
  turn: -0.1
robot_path:
- - 0.103
  - 1.5
  - 4.5
  - 0.0
- - 1.122
  - 1.5
  - 4.5
  - 0.0
- - 1.703
  - 1.5
  - 4.5
  - 0.0
- - 2.205
  - 1.5
  - 4.5
  - 0.0
- - 2.706
  - 1.5
  - 4.5
  - 0.0
- - 3.304
  - 1.5
  - 4.5
  - 0.0
- - 3.807
  - 1.5
  - 4.5
  - 0.0
- - 4.407
  - 1.5
  - 4.5
  - 0.0
- - 5.005
  - 1.5
  - 4.5
  - 0.0
- - 5.619
  - 1.5
  - 4.5
  - 0.0
- - 6.208
  - 1.5
  - 4.5
  - 0.0
- - 6.811
  - 1.5
  - 4.5
  - 0.0
- - 7.406
  - 1.5
  - 4.5
  - 0.0
- - 7.952
  - 1.5
  - 4.5
  - 0.0
- - 8.535
  - 1.5
  - 4.5
  - 0.0
- - 9.115
  - 1.5
  - 4.5
  - 0.0
- - 9.705
  - 1.5
  - 4.5
  - 0.0
- - 10.305
  - 1.5
  - 4.5
  - 0.0
- - 10.82
  - 1.5
  - 4.5
  - 0.0
- - 11.337
  - 1.5002
  - 4.5
  - 0.0
- - 11.953
  - 1.6017
  - 4.5
  - 0.0
- - 12.506
  - 1.7117
  - 4.5
  - 0.0
- - 13.103
  - 1.8317
  - 4.5
  - 0.0
- - 13.606
  - 1.9317
  - 4.5
  - 0.0
- - 14.204
  - 2.0517
  - 4.5
  - 0.0
- - 14.814
  - 2.1
  - 4.5003
  - 0.05
- - 15.404
  - 2.1
  - 4.5003
  - 0.11
- - 15.905
  - 2.1
  - 4.5003
  - 0.158
- - 16.417
  - 2.1
  - 4.5003
  - 0.111
- - 17.014
  - 2.1
  - 4.5003
  - 0.051
- - 17.605
  - 2.1
  - 4.5003
  - 0.014
- - 18.204
  - 2.1
  - 4.5003
  - 0.014
topics:
  /joint_states: 174
  /naoqi_driver/audio: 214
  /naoqi_driver/camera/depth/image_raw/compressedDepth: 87
  /naoqi_driver/camera/front/camera_info: 87
  /naoqi_driver/camera/front/image_raw/compressed: 87
  /naoqi_driver/laser: 175
  /naoqi_driver/odom: 262
  /sim/face_detection/data: 87
  /sim/robot_pose: 174
  /sim/visitors: 173
  /tf: 436
  /tf_static: 1
