description: >
  The museum tour on the simulated Pepper (make tour): naoqi_bridge (sim backend), the navigation stack
  (map_server, localization, navigator), person_detection, face_detection, animate_behavior,
  gesture_execution, overt_attention, speech_event, text_to_speech, conversation_manager and
  behavior_controller. Every module works from the robot's own sensors: the pose from localization (laser
  against the map), people from person_detection; no module reads the simulator's ground truth (sim/).
nodes:
  - name: naoqi_bridge
    package: naoqi_bridge
    executable: naoqi_bridge
    params_files: [naoqi_bridge_configuration.yaml]
    # nothing in the tour reads the JPEG stream: not encoding it leaves the CPU to the modules
    parameters: {backend: sim, scenario: tour_default, publish_compressed: false}
    respawn: true
    max_respawns: 3
  # the navigation stack: the map, the pose from the laser against it, and navigate_to_pose
  - name: map_server
    package: pepper_navmap
    executable: map_server
    params_files: [pepper_navmap_configuration.yaml]
    respawn: true
  - name: localization
    package: pepper_navmap
    executable: localization
    params_files: [pepper_navmap_configuration.yaml]
    respawn: true
  - name: navigator
    package: pepper_navmap
    executable: navigator
    params_files: [pepper_navmap_configuration.yaml]
    # people in the local costmap from person_detection (its registry name): the robot's own camera
    respawn: true
  - name: person_detection
    package: person_detection
    executable: person_detection
    params_files: [person_detection_configuration.yaml]
    # five frames a second leaves the CPU to the other modules; the tracker keeps lost tracks 2 s
    parameters: {max_rate: 5.0, frame_rate: 10.0}
    respawn: true
  - name: animate_behavior
    package: animate_behavior
    executable: animate_behavior
    params_files: [animate_behavior_configuration.yaml]
    respawn: true
  - name: gesture_execution
    package: gesture_execution
    executable: gesture_execution
    params_files: [gesture_execution_configuration.yaml]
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
    # faces from face_detection, the pose from localization
    respawn: true
  - name: face_detection
    package: face_detection
    executable: face_detection
    params_files: [face_detection_configuration.yaml]
    # faces tracked on their own (face_<n> ids): the tour does not wait for person boxes on a loaded machine
    parameters: {require_person_detection: false}
    respawn: true
  # before text_to_speech (DEC's order): its mute service is up when the robot first speaks
  - name: speech_event
    package: speech_event
    executable: speech_event
    params_files: [speech_event_configuration.yaml]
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
    parameters: {scenario_specification: dec_tour, exit_when_done: true}
    ends_launch: true
# Run on your own site: `dec launch tour_sim --set map=PATH --set environment=PATH [--set mission=PATH]`
# points every node at the same files (`dec launch tour_sim --arguments` lists them; README "Running on your
# own map"). An argument not given leaves the nodes' own defaults (the project's exhibition).
arguments:
  map:
    description: >
      Nav2 map YAML (a path, relative to the current folder or to config/): the navigation stack's map and the simulated room
      (walls where it is occupied). Set environment with it.
    sets:
      map_server.yaml_filename: "{map}"
      naoqi_bridge.map_yaml: "{map}"
  environment:
    description: >
      DEC environment knowledge base (a path, relative to the current folder or to config/): the tour's stops and speech, the
      start pose of localization and of the simulated robot, the simulated exhibits at the gesture targets,
      and conversation_manager's knowledge of the exhibits.
    sets:
      naoqi_bridge.environment_knowledge_base: "{environment}"
      localization.start_pose_knowledge_base: "{environment}"
      behavior_controller.environment_knowledge_base: "{environment}"
      conversation_manager.knowledge_files: ["knowledge/dec_exhibition.json", "{environment}"]
  culture:
    description: DEC culture knowledge base (a path, or a name under config/tour/) of behavior_controller.
    sets:
      behavior_controller.culture_knowledge_base: "{culture}"
  mission:
    description: The mission (BehaviorTree.CPP XML; a path, or a name under config/tour/) behavior_controller runs.
    sets:
      behavior_controller.scenario_specification: "{mission}"
  scenario:
    description: The simulated visitors (a path, or a name under config/sim/); on your own map use one whose
      positions are relative to the start or the first exhibit (e.g. any_map_visitor).
    sets:
      naoqi_bridge.scenario: "{scenario}"
