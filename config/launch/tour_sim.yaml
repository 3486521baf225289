description: >
  The museum tour on the simulated Pepper (make tour). Modules join this profile as they land:
  naoqi_bridge (sim backend), animate_behavior and gesture_execution now; overt_attention, text_to_speech,
  behavior_controller, then perception, speech, conversation and navigation.
nodes:
  - name: naoqi_bridge
    package: naoqi_bridge
    executable: naoqi_bridge
    params_files: [naoqi_bridge_configuration.yaml]
    parameters: {backend: sim, scenario: tour_default}
    respawn: true
    max_respawns: 3
  - name: animate_behavior
    package: animate_behavior
    executable: animate_behavior
    params_files: [animate_behavior_configuration.yaml]
    respawn: true
  - name: gesture_execution
    package: gesture_execution
    executable: gesture_execution
    params_files: [gesture_execution_configuration.yaml]
    # until the localization module lands, the simulator's ground truth is the pose
    parameters: {localization_topic: /sim/robot_pose}
    respawn: true
