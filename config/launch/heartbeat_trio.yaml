description: Three heartbeat nodes (launcher tests and a smoke check of the machinery).
environment:
  DEC_PROFILE: heartbeat_trio
nodes:
  - name: beat_a
    package: dec_common
    executable: heartbeat
    params_files: [dec_common_configuration.yaml]
    parameters: {message: a, rate_hz: 5.0}
    respawn: true
    max_respawns: 2
    respawn_delay: 0.5
  - name: beat_b
    package: dec_common
    executable: heartbeat
    parameters: {message: b}
    remappings: {/beat_b/beat: /heartbeats/b}
    respawn: true
  - name: beat_c
    package: dec_common
    executable: heartbeat
    namespace: robot
    parameters: {message: c}
