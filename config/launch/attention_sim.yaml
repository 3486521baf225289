description: >
  Overt attention on the simulated Pepper: the bridge, saliency_node, the overt_attention controller and
  attention_visualization (dec topic echo /overt_attention/state; the overlay on /overt_attention/visualization).
nodes:
  - name: naoqi_bridge
    package: naoqi_bridge
    executable: naoqi_bridge
    params_files: [naoqi_bridge_configuration.yaml]
    parameters: {backend: sim, scenario: tour_default}
  - name: saliency_node
    package: overt_attention
    executable: saliency_node
    params_files: [overt_attention_configuration.yaml]
    parameters: {process_hz: 4.0}
    parameters: {interface_overrides: [faces=sim/face_detection/data]}
    managed: false
    respawn: true
  - name: overt_attention
    package: overt_attention
    executable: overt_attention
    params_files: [overt_attention_configuration.yaml]
    parameters: {interface_overrides: [localization=sim/robot_pose, faces=sim/face_detection/data]}
    respawn: true
  - name: attention_visualization
    package: overt_attention
    executable: attention_visualization
    params_files: [overt_attention_configuration.yaml]
    parameters: {interface_overrides: [faces=sim/face_detection/data]}
    managed: false
