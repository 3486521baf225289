description: >
  Two simulated Peppers in one ROS domain, each robot's nodes in its own namespace (/pepper1, /pepper2):
  every registry name is relative, so each gesture_execution drives its own bridge. Address one robot
  with its prefix: dec action send_goal /pepper1/gesture_execution dec_interfaces/action/Gesture ...
nodes:
  - name: naoqi_bridge
    namespace: pepper1
    package: naoqi_bridge
    executable: naoqi_bridge
    params_files: [naoqi_bridge_configuration.yaml]
    parameters: {backend: sim, scenario: empty_room, camera_fps: 0.0, laser_rate: 0.0, publish_compressed: false}
  - name: gesture_execution
    namespace: pepper1
    package: gesture_execution
    executable: gesture_execution
    params_files: [gesture_execution_configuration.yaml]
    parameters: {interface_overrides: [localization=sim/robot_pose]}
  - name: naoqi_bridge
    namespace: pepper2
    package: naoqi_bridge
    executable: naoqi_bridge
    params_files: [naoqi_bridge_configuration.yaml]
    parameters: {backend: sim, scenario: empty_room, camera_fps: 0.0, laser_rate: 0.0, publish_compressed: false}
  - name: gesture_execution
    namespace: pepper2
    package: gesture_execution
    executable: gesture_execution
    params_files: [gesture_execution_configuration.yaml]
    parameters: {interface_overrides: [localization=sim/robot_pose]}
