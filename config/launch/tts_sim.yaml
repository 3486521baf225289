description: >
  Speech on the simulated Pepper: the bridge and text_to_speech (espeak-ng streamed to the robot's
  speakers; the audio lands in the run folder's robot_audio/). Try
  ./dec action send_goal /text_to_speech dec_interfaces/action/TTS "{text: 'Welcome to the Digital Experience Center.'}"
nodes:
  - name: naoqi_bridge
    package: naoqi_bridge
    executable: naoqi_bridge
    params_files: [naoqi_bridge_configuration.yaml]
    parameters: {backend: sim, scenario: tour_default, camera_fps: 0.0}
  - name: text_to_speech
    package: text_to_speech
    executable: text_to_speech
    params_files: [text_to_speech_configuration.yaml]
