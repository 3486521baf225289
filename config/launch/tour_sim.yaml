description: >
  The museum tour on the simulated Pepper (make tour). Modules join this profile as they land:
  naoqi_bridge (sim backend), animate_behavior, gesture_execution, overt_attention, text_to_speech,
  conversation_manager and behavior_controller now; then perception, speech and navigation.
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
    # until face_detection and localization land, the simulator's ground truth stands in
    parameters: {localization_topic: /sim/robot_pose, faces_topic: /sim/face_detection/data}
    respawn: true
  - name: text_to_speech
    package: text_to_speech
    executable: text_to_speech
    params_files: [text_to_speech_configuration.yaml]
    respawn: true
  - name: conversation_manager
    package: conversation_manager
    executable: conversation_manager
    params_files: [conversation_manager_configuration.yaml]
    # configure takes well under a second; the knowledge index then loads in the background (its first goal
    # waits for it). Offline extractive answers unless --set conversation_manager.llm.backend=openai
    respawn: true
  - name: behavior_controller
    package: behavior_controller
    executable: behavior_controller
    params_files: [behavior_controller_configuration.yaml]
    # until face_detection lands, the simulator's ground-truth faces tell the mission a visitor is there
    parameters: {scenario_specification: first_tour, faces_topic: /sim/face_detection/data, exit_when_done: true}
    ends_launch: true
