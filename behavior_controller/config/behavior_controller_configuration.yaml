# behavior_controller: DEC's keys (scenario_specification, knowledge bases, verbose_mode) plus the tick
# rate, server names and timeout. Names under config/tour/ or paths.
behavior_controller:
  ros__parameters:
    scenario_specification: "first_tour"
    environment_knowledge_base: "dec_environment"
    culture_knowledge_base: "dec_culture"
    main_tree: ""
    language: "english"
    tick_rate: 50.0
    server_timeout: 5.0
    navigate_action: "/navigate_to_pose"
    navigate_action_type: "dec_interfaces/action/NavigateToPose"
    use_speech_with_feedback: false
    tick_thread_priority: 0          # SCHED_FIFO priority for the tick thread when permitted (0 = off)
    print_tree: false
    restart_when_done: false
    animate_behavior_action: "/animate_behavior"
    gesture_action: "/gesture_execution"
    tts_action: "/text_to_speech"
    speech_with_feedback_action: "/naoqi_driver/speech_with_feedback"
    speech_recognition_action: "/speech_recognition"
    conversation_action: "/conversation_manager"
    animate_stop_service: "/animate_behavior/stop"
    attention_enabled_service: "/overt_attention/set_enabled"
    attention_mode_service: "/overt_attention/set_mode"
    speech_listening_service: "/speech_event/set_enabled"
    faces_topic: "/face_detection/data"
    persons_topic: "/person_detection/data"
    speech_text_topic: "/speech_event/text"
    verbose_mode: false
