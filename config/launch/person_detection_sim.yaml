description: >
  person_detection on the simulated Pepper: two visitors in view (scenario person_detection_bag), tracked
  on /person_detection/data (dec topic echo /person_detection/data); verbose mode publishes the annotated
  image on /person_detection/debug and the depth on /person_detection/depth_debug.
nodes:
  - name: naoqi_bridge
    package: naoqi_bridge
    executable: naoqi_bridge
    params_files: [naoqi_bridge_configuration.yaml]
    parameters: {backend: sim, scenario: person_detection_bag, publish_compressed: false}
  - name: person_detection
    package: person_detection
    executable: person_detection
    params_files: [person_detection_configuration.yaml]
    parameters: {verbose_mode: true}
    respawn: true
