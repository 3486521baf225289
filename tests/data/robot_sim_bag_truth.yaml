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
- from: 10.28
  to: 13.28
  forward: 0.2
  turn: 0.0
- from: 13.28
  to: 14.78
  forward: 0.0
  turn: 0.1
- from: 14.78
  to: 16.28
  forward: 0.0
  turn: -0.1
robot_path:
- - 0.105
  - 1.5
  - 4.5
  - 0.0
- - 0.608
  - 1.5
  - 4.5
  - 0.0
- - 1.209
  - 1.5
  - 4.5
  - 0.0
- - 1.808
  - 1.5
  - 4.5
  - 0.0
- - 2.409
  - 1.5
  - 4.5
  - 0.0
- - 3.005
  - 1.5
  - 4.5
  - 0.0
- - 3.505
  - 1.5
  - 4.5
  - 0.0
- - 4.013
  - 1.5
  - 4.5
  - 0.0
- - 4.641
  - 1.5
  - 4.5
  - 0.0
- - 5.208
  - 1.5
  - 4.5
  - 0.0
- - 5.809
  - 1.5
  - 4.5
  - 0.0
- - 6.412
  - 1.5
  - 4.5
  - 0.0
- - 7.006
  - 1.5
  - 4.5
  - 0.0
- - 7.606
  - 1.5
  - 4.5
  - 0.0
- - 8.21
  - 1.5
  - 4.5
  - 0.0
- - 8.807
  - 1.5
  - 4.5
  - 0.0
- - 9.405
  - 1.5
  - 4.5
  - 0.0
- - 10.008
  - 1.5
  - 4.5
  - 0.0
- - 10.606
  - 1.5195
  - 4.5
  - 0.0
- - 11.106
  - 1.6177
  - 4.5
  - 0.0
- - 11.607
  - 1.7177
  - 4.5
  - 0.0
- - 12.206
  - 1.8377
  - 4.5
  - 0.0
- - 12.707
  - 1.9357
  - 4.5
  - 0.0
- - 13.305
  - 2.0557
  - 4.5
  - 0.0
- - 13.811
  - 2.104
  - 4.5003
  - 0.041
- - 14.406
  - 2.104
  - 4.5003
  - 0.101
- - 15.006
  - 2.104
  - 4.5003
  - 0.126
- - 15.506
  - 2.104
  - 4.5003
  - 0.076
- - 16.008
  - 2.104
  - 4.5003
  - 0.026
- - 16.616
  - 2.104
  - 4.5003
  - 0.014
- - 17.207
  - 2.104
  - 4.5003
  - 0.014
topics:
  /joint_states: 172
  /naoqi_driver/audio: 203
  /naoqi_driver/camera/depth/image_raw/compressedDepth: 85
  /naoqi_driver/camera/front/camera_info: 85
  /naoqi_driver/camera/front/image_raw/compressed: 85
  /naoqi_driver/laser: 168
  /naoqi_driver/odom: 258
  /sim/face_detection/data: 85
  /sim/robot_pose: 168
  /sim/visitors: 168
  /tf: 426
  /tf_static: 1
