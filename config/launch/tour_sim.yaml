description: >
  The museum tour on the simulated Pepper (make tour). Modules join this profile as they land:
  naoqi_bridge (sim backend) and animate_behavior now; gesture_execution, overt_attention, text_to_speech,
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
