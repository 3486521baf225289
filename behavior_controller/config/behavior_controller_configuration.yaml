# behavior_controller: DEC's keys (scenario_specification, knowledge bases, verbose_mode) plus the tick
# rate and server timeout (files: names under config/tour/ or paths). Other nodes' names come from the
# interface registry (config/interfaces.yaml).
behavior_controller:
  ros__parameters:
    scenario_specification: "dec_tour"
    environment_knowledge_base: "dec_environment"
    culture_knowledge_base: "dec_culture"
    main_tree: ""
    language: "english"
    tick_rate: 50.0
    server_timeout: 5.0
    navigate_action_type: "dec_interfaces/action/NavigateToPose"
    use_speech_with_feedback: false
    tick_thread_priority: 0          # SCHED_FIFO priority for the tick thread when permitted (0 = off)
    print_tree: false
    restart_when_done: false
    exit_when_done: false            # end the process with the mission (exit 0 on success, 3 on failure)
    output_dir: ""                   # run folder for events, transcript and summary (empty: $DEC_RUN_DIR)
    verbose_mode: false
    interfaces_file: ""
    interface_overrides: []
