description: >
  The museum tour on the simulated Pepper (make tour). Modules join this profile as they land:
  naoqi_bridge (sim backend), animate_behavior, gesture_execution, overt_attention, face_detection,
  text_to_speech and behavior_controller now; then person detection, speech, conversation and navigation.
nodes:
  - name: naoqi_bridge
    package: naoqi_bridge
    executable: naoqi_bridge
    params_files: [naoqi_bridge_configuration.yaml]
    # nothing in the tour reads the JPEG stream: not encoding it leaves the CPU to the modules
    parameters: {backend: sim, scenario: tour_default, publish_compressed: false}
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
  - name: saliency_node
    package: overt_attention
    executable: saliency_node
    params_files: [overt_attention_configuration.yaml]
    parameters: {process_hz: 4.0, publish_map: false}
    managed: false
    respawn: true
  - name: overt_attention
    package: overt_attention
    executable: overt_attention
    params_files: [overt_attention_configuration.yaml]
    # faces from face_detection (its default faces_topic); until localization lands the simulator's pose
    parameters: {localization_topic: /sim/robot_pose}
    respawn: true
  - name: face_detection
    package: face_detection
    executable: face_detection
    params_files: [face_detection_configuration.yaml]
    # until person_detection joins the profile, faces are tracked on their own (face_<n> ids)
    parameters: {require_person_detection: false}
    respawn: true
  - name: text_to_speech
    package: text_to_speech
    executable: text_to_speech
    params_files: [text_to_speech_configuration.yaml]
    respawn: true
  - name: behavior_controller
    package: behavior_controller
    executable: behavior_controller
    params_files: [behavior_controller_configuration.yaml]
    parameters: {scenario_specification: first_tour, exit_when_done: true}
    ends_launch: true
