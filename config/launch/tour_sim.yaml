description: >
  The museum tour on the simulated Pepper (make tour). Modules join this profile as they land:
  naoqi_bridge (sim backend), animate_behavior, gesture_execution, overt_attention, text_to_speech,
  behavior_controller, then perception, speech, conversation and navigation.
nodes:
  # liveness of the launch itself: /system_heartbeat/beat at 1 Hz while the system is up
  - name: system_heartbeat
    package: dec_common
    executable: heartbeat
    parameters: {rate_hz: 1.0, message: "tour_sim up"}
    respawn: true
