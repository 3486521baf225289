# The interface registry: every cross-node topic, service and action of the tour system.
#
# Nodes never spell another node's names: they ask dec_common for a logical name
# (`self.interface("tts_action")`) and get the ROS name below. Names are relative, so a node started in a
# namespace (`--ros-args -r __ns:=/pepper1`, or `namespace:` in a launch profile) finds its robot's graph
# under that namespace. A node may override single entries with its `interface_overrides` parameter
# ("logical=ros/name"; a leading slash makes the name global), and ROS remapping (-r from:=to) applies on top.
#
# Fields of an entry:
#   kind        topic | service | action
#   name        the ROS name (relative); `names` instead for camera topics: one name per camera_type
#   type        the interface type (package/msg|srv|action/Name)
#   qos         topics: the dec_common.qos profile (sensor, reliable_sensor, command, latched);
#               `depth` changes its history depth
#   providers   topics: the nodes that publish it; services and actions: the server
#   users       topics: the nodes that subscribe; services and actions: the clients
#   compressed  image topics: the image_transport stream beside it (its suffix)
#   optional    present only in some configurations (a stream that can be switched off, simulator-only)
#   description what it carries, with units
# `./dec graph check` compares a running graph against this file; docs/interfaces.md is rendered from it.

nodes:
  naoqi_bridge: {package: naoqi_bridge, description: "The only contact with the robot: a real Pepper over NAOqi or the simulated one"}
  animate_behavior: {package: animate_behavior, description: "Lifelike idle motion of arms, hands, hips and base; eye LED cascade"}
  gesture_execution: {package: gesture_execution, description: "Named gestures, pointing at a place, bows and nods"}
  saliency_node: {package: overt_attention, description: "Boolean Map Saliency peaks of the camera image"}
  overt_attention: {package: overt_attention, description: "Where the head looks: faces, salient places, scanning, a location"}
  attention_visualization: {package: overt_attention, description: "The attention overlay image"}
  text_to_speech: {package: text_to_speech, description: "Speech synthesis and playback on the robot or the computer"}
  person_detection: {package: person_detection, description: "People in the camera image, tracked, with depth"}
  face_detection: {package: face_detection, description: "Faces, head pose and mutual gaze, tracked"}
  speech_event: {package: speech_event, description: "Voice activity, speech recognition, sound direction"}
  conversation_manager: {package: conversation_manager, description: "Answers from the knowledge base; intents"}
  behavior_controller: {package: behavior_controller, description: "The tour mission: a BehaviorTree.CPP v4 tree"}
  map_server: {package: pepper_navmap, description: "Nav2 map files as /map and the keep-out mask"}
  localization: {package: pepper_navmap, description: "Particle-filter localization on the laser against the map"}
  navigator: {package: pepper_navmap, description: "navigate_to_pose: costmaps, planner, controller, recoveries"}

interfaces:
  # ------------------------------------------------------------------ the robot (naoqi_bridge)
  joint_states:
    kind: topic
    name: joint_states
    type: sensor_msgs/msg/JointState
    qos: reliable_sensor
    providers: [naoqi_bridge]
    users: [animate_behavior, gesture_execution, overt_attention]
    description: Measured joint angles (rad) of every joint, 50 Hz
  joint_angles:
    kind: topic
    name: joint_angles
    type: naoqi_bridge_msgs/msg/JointAnglesWithSpeed
    qos: command
    providers: [animate_behavior, gesture_execution, overt_attention]
    users: [naoqi_bridge]
    description: Joint targets (rad) with a fraction of maximum speed
  joint_angles_trajectory:
    kind: topic
    name: joint_angles_trajectory
    type: naoqi_bridge_msgs/msg/JointAnglesTrajectory
    qos: command
    providers: [gesture_execution]
    users: [naoqi_bridge]
    description: Timed keyframes (rad, s) for several joints
  cmd_vel:
    kind: topic
    name: cmd_vel
    type: geometry_msgs/msg/Twist
    qos: command
    providers: [animate_behavior, gesture_execution, navigator, overt_attention]
    users: [naoqi_bridge]
    description: Base velocity (m/s, rad/s) in base_footprint; the bridge stops the base when it goes quiet
  speech:
    kind: topic
    name: speech
    type: std_msgs/msg/String
    qos: command
    providers: [text_to_speech]
    users: [naoqi_bridge]
    optional: true
    description: Text for Pepper's own synthesiser (text_to_speech engine naoqi_ros)
  odom:
    kind: topic
    name: naoqi_driver/odom
    type: nav_msgs/msg/Odometry
    qos: reliable_sensor
    providers: [naoqi_bridge]
    users: [localization]
    description: Wheel odometry (m, rad) in the odom frame
  audio:
    kind: topic
    name: naoqi_driver/audio
    type: naoqi_bridge_msgs/msg/AudioBuffer
    qos: reliable_sensor
    depth: 50                     # about 8 s of chunks: a listener busy transcribing loses no samples
    providers: [naoqi_bridge]
    users: [speech_event]
    description: Microphone samples, 48 kHz, 4 interleaved channels on Pepper
  laser:
    kind: topic
    name: naoqi_driver/laser
    type: sensor_msgs/msg/LaserScan
    qos: sensor
    providers: [naoqi_bridge]
    users: [localization, navigator]
    description: Pepper's three laser segments as one scan (m)
  imu_base:
    kind: topic
    name: naoqi_driver/imu/base
    type: sensor_msgs/msg/Imu
    qos: sensor
    providers: [naoqi_bridge]
    users: [localization]
    optional: true
    description: Base inertial unit (rad/s, m/s^2)
  imu_torso:
    kind: topic
    name: naoqi_driver/imu/torso
    type: sensor_msgs/msg/Imu
    qos: sensor
    providers: [naoqi_bridge]
    users: []
    optional: true
    description: Torso inertial unit (rad/s, m/s^2)
  sonar_front:
    kind: topic
    name: naoqi_driver/sonar/front
    type: sensor_msgs/msg/Range
    qos: sensor
    providers: [naoqi_bridge]
    users: []
    optional: true
    description: Front sonar range (m)
  sonar_back:
    kind: topic
    name: naoqi_driver/sonar/back
    type: sensor_msgs/msg/Range
    qos: sensor
    providers: [naoqi_bridge]
    users: []
    optional: true
    description: Back sonar range (m)
  contacts:
    kind: topic
    name: naoqi_driver/contacts
    type: diagnostic_msgs/msg/KeyValue
    qos: command
    providers: [naoqi_bridge]
    users: []
    optional: true
    description: "Bumper and touch events of a real Pepper: key the sensor (bumper_front_right, bumper_front_left, bumper_back, head_front, head_middle, head_rear, hand_left, hand_right), value pressed or released"
  tf:
    kind: topic
    name: tf
    type: tf2_msgs/msg/TFMessage
    qos: command
    providers: [naoqi_bridge, localization]
    users: [navigator]
    optional: true
    description: Moving frames (odom -> base_footprint, base_link and Head from the bridge, map -> odom from localization)
  tf_static:
    kind: topic
    name: tf_static
    type: tf2_msgs/msg/TFMessage
    qos: latched
    providers: [naoqi_bridge]
    users: [localization, navigator]
    optional: true
    description: Fixed robot frames (the camera mounts on Head and their optical frames)

  # ------------------------------------------------------------------ cameras (by camera_type)
  color_image:
    kind: topic
    names: {pepper: naoqi_driver/camera/front/image_raw, realsense: camera/color/image_raw}
    type: sensor_msgs/msg/Image
    qos: sensor
    compressed: /compressed
    providers: [naoqi_bridge]
    users: [saliency_node, attention_visualization, person_detection, face_detection]
    description: Colour image (rgb8 or bgr8) of the head camera
  color_info:
    kind: topic
    names: {pepper: naoqi_driver/camera/front/camera_info, realsense: camera/color/camera_info}
    type: sensor_msgs/msg/CameraInfo
    qos: sensor
    providers: [naoqi_bridge]
    users: [overt_attention, attention_visualization, person_detection]
    description: Intrinsics of the colour image (pixels)
  depth_image:
    kind: topic
    names: {pepper: naoqi_driver/camera/depth/image_raw, realsense: camera/aligned_depth_to_color/image_raw}
    type: sensor_msgs/msg/Image
    qos: sensor
    compressed: /compressedDepth
    providers: [naoqi_bridge]
    users: [saliency_node, person_detection, face_detection]
    optional: true
    description: Depth image (16UC1 mm or 32FC1 m)
  depth_info:
    kind: topic
    names: {pepper: naoqi_driver/camera/depth/camera_info, realsense: camera/aligned_depth_to_color/camera_info}
    type: sensor_msgs/msg/CameraInfo
    qos: sensor
    providers: [naoqi_bridge]
    users: [person_detection]
    optional: true
    description: Intrinsics of the depth image (pixels)
  bottom_image:
    kind: topic
    names: {pepper: naoqi_driver/camera/bottom/image_raw}
    type: sensor_msgs/msg/Image
    qos: sensor
    providers: [naoqi_bridge]
    users: []
    optional: true
    description: Pepper's mouth camera
  bottom_info:
    kind: topic
    names: {pepper: naoqi_driver/camera/bottom/camera_info}
    type: sensor_msgs/msg/CameraInfo
    qos: sensor
    providers: [naoqi_bridge]
    users: []
    optional: true
    description: Intrinsics of the mouth camera

  # ------------------------------------------------------------------ robot services and actions
  load_audio_file:
    kind: service
    name: naoqi_driver/load_audio_file
    type: naoqi_bridge_msgs/srv/LoadAudioFile
    providers: [naoqi_bridge]
    users: [text_to_speech]
    description: Store a WAV on the robot for play_audio
  unload_audio_file:
    kind: service
    name: naoqi_driver/unload_audio_file
    type: naoqi_bridge_msgs/srv/UnloadAudioFile
    providers: [naoqi_bridge]
    users: [text_to_speech]
    description: Forget a stored WAV
  send_audio_buffer:
    kind: service
    name: naoqi_driver/send_audio_buffer
    type: naoqi_bridge_msgs/srv/SendAudioBuffer
    providers: [naoqi_bridge]
    users: [text_to_speech]
    description: Stream samples to the robot's speakers (48 kHz stereo)
  reset_odometry:
    kind: service
    name: naoqi_driver/reset_odometry
    type: std_srvs/srv/Trigger
    providers: [naoqi_bridge]
    users: []
    description: Odometry back to zero at the current pose
  run_led:
    kind: action
    name: naoqi_driver/run_led
    type: naoqi_bridge_msgs/action/RunLed
    providers: [naoqi_bridge]
    users: [animate_behavior, behavior_controller]
    description: Set, fade or blink LED groups
  led_fade:
    kind: topic
    name: naoqi_driver/fade_rgb
    type: naoqi_bridge_msgs/msg/FadeRGB
    qos: command
    providers: [animate_behavior]
    users: [naoqi_bridge]
    description: "Fire-and-forget fades (the eye cascade): an LED, a group or a comma-separated list of LEDs to a colour"
  play_audio:
    kind: action
    name: naoqi_driver/play_audio
    type: naoqi_bridge_msgs/action/PlayAudio
    providers: [naoqi_bridge]
    users: [text_to_speech]
    description: Play a stored WAV on the robot
  speech_with_feedback:
    kind: action
    name: naoqi_driver/speech_with_feedback
    type: naoqi_bridge_msgs/action/SpeechWithFeedback
    providers: [naoqi_bridge]
    users: [behavior_controller]
    description: Pepper's own speech, with word progress

  # ------------------------------------------------------------------ simulator ground truth
  sim_robot_pose:
    kind: topic
    name: sim/robot_pose
    type: nav_msgs/msg/Odometry
    qos: reliable_sensor
    providers: [naoqi_bridge]
    users: [gesture_execution, overt_attention]   # in the test profiles without localization only
    optional: true
    description: The simulated robot's true pose in the map frame (tests, benchmarks, report)
  sim_visitors:
    kind: topic
    name: sim/visitors
    type: dec_interfaces/msg/PersonDetection
    qos: reliable_sensor
    providers: [naoqi_bridge]
    users: []
    optional: true
    description: The simulated visitors' true positions (tests, benchmarks, report)
  sim_leds:
    kind: topic
    name: sim/leds
    type: diagnostic_msgs/msg/DiagnosticStatus
    qos: reliable_sensor
    providers: [naoqi_bridge]
    users: []
    optional: true
    description: The simulated LED colours (tests)
  sim_contacts:
    kind: topic
    name: sim/contacts
    type: diagnostic_msgs/msg/DiagnosticStatus
    qos: reliable_sensor
    providers: [naoqi_bridge]
    users: []
    optional: true
    description: Each contact of the simulated base with a wall or a visitor, once (tests, benchmarks, report)
  sim_faces:
    kind: topic
    name: sim/face_detection/data
    type: dec_interfaces/msg/FaceDetection
    qos: reliable_sensor
    providers: [naoqi_bridge]
    users: [overt_attention, attention_visualization, behavior_controller]   # until face_detection runs
    optional: true
    description: Ground-truth faces in face_detection's format (tests and comparisons)

  # ------------------------------------------------------------------ actuator modules
  animate_behavior_action:
    kind: action
    name: animate_behavior
    type: dec_interfaces/action/AnimateBehavior
    providers: [animate_behavior]
    users: [behavior_controller]
    description: Animate limbs for a duration (s; 0 = until cancelled)
  animate_stop:
    kind: service
    name: animate_behavior/stop
    type: std_srvs/srv/Trigger
    providers: [animate_behavior]
    users: [behavior_controller]
    description: Stop animating and go to the home pose
  gesture_action:
    kind: action
    name: gesture_execution
    type: dec_interfaces/action/Gesture
    providers: [gesture_execution]
    users: [behavior_controller]
    description: Run a named, deictic, bow or nod gesture
  gesture_marker:
    kind: topic
    name: gesture_execution/visualization
    type: visualization_msgs/msg/Marker
    qos: command
    providers: [gesture_execution]
    users: []
    description: The pointing target as an RViz marker
  saliency_peaks:
    kind: topic
    name: overt_attention/saliency_peak
    type: dec_interfaces/msg/SaliencyPeaks
    qos: command
    providers: [saliency_node]
    users: [overt_attention, attention_visualization]
    description: Salient image points (pixels) with scores
  saliency_map:
    kind: topic
    name: overt_attention/saliency_map/compressed
    type: sensor_msgs/msg/CompressedImage
    qos: command
    providers: [saliency_node]
    users: [attention_visualization]
    optional: true
    description: The annotated saliency map as JPEG
  attention_target:
    kind: topic
    name: overt_attention/target_angles
    type: geometry_msgs/msg/Vector3
    qos: command
    providers: [overt_attention]
    users: []
    description: Head target (x yaw rad, y pitch rad, z confidence)
  attention_state:
    kind: topic
    name: overt_attention/state
    type: dec_interfaces/msg/AttentionState
    qos: latched
    providers: [overt_attention]
    users: [attention_visualization, behavior_controller, gesture_execution]
    description: Mode, target and seeking status of the attention controller
  attention_overlay:
    kind: topic
    name: overt_attention/visualization
    type: sensor_msgs/msg/Image
    qos: sensor
    providers: [attention_visualization]
    users: []
    description: The camera image with faces, peaks, inhibited places and the target drawn
  attention_set_enabled:
    kind: service
    name: overt_attention/set_enabled
    type: std_srvs/srv/SetBool
    providers: [overt_attention]
    users: [behavior_controller]
    description: Switch attention on or off (off sends the head home)
  attention_set_mode:
    kind: service
    name: overt_attention/set_mode
    type: dec_interfaces/srv/SetAttentionMode
    providers: [overt_attention]
    users: [behavior_controller, gesture_execution]
    description: social, scanning, seeking, location (with a point) or disabled
  tts_action:
    kind: action
    name: text_to_speech
    type: dec_interfaces/action/TTS
    providers: [text_to_speech]
    users: [behavior_controller]
    description: Speak a text; ends when the audio has played
  tts_input:
    kind: topic
    name: text_to_speech/input
    type: std_msgs/msg/String
    qos: command
    providers: [conversation_manager]
    users: [text_to_speech]
    description: Text to speak, queued in order
  tts_speaking:
    kind: topic
    name: text_to_speech/speaking
    type: std_msgs/msg/Bool
    qos: latched
    providers: [text_to_speech]
    users: [speech_event, behavior_controller]
    description: True exactly while the robot's audio plays

  # ------------------------------------------------------------------ perception
  persons:
    kind: topic
    name: person_detection/data
    type: dec_interfaces/msg/PersonDetection
    qos: reliable_sensor
    providers: [person_detection]
    users: [face_detection, navigator, behavior_controller]
    description: Tracked people with boxes (pixels) and positions (m, camera frame)
  person_debug:
    kind: topic
    name: person_detection/debug
    type: sensor_msgs/msg/Image
    qos: sensor
    providers: [person_detection]
    users: []
    optional: true
    description: Boxes, track ids, confidence and depth drawn on the image
  person_depth_debug:
    kind: topic
    name: person_detection/depth_debug
    type: sensor_msgs/msg/Image
    qos: sensor
    providers: [person_detection]
    users: []
    optional: true
    description: The depth image with the boxes drawn
  faces:
    kind: topic
    name: face_detection/data
    type: dec_interfaces/msg/FaceDetection
    qos: reliable_sensor
    providers: [face_detection]
    users: [overt_attention, attention_visualization, behavior_controller]
    description: Tracked faces with head pose and mutual gaze; empty when nobody is seen
  face_debug:
    kind: topic
    name: face_detection/debug
    type: sensor_msgs/msg/Image
    qos: sensor
    providers: [face_detection]
    users: []
    optional: true
    description: Face boxes, ids, head-pose axes and gaze drawn on the image
  face_depth_debug:
    kind: topic
    name: face_detection/depth_debug
    type: sensor_msgs/msg/Image
    qos: sensor
    providers: [face_detection]
    users: []
    optional: true
    description: The depth image with the face boxes drawn

  # ------------------------------------------------------------------ speech and conversation
  speech_text:
    kind: topic
    name: speech_event/text
    type: std_msgs/msg/String
    qos: command
    providers: [speech_event]
    users: [behavior_controller]
    description: Each final transcript
  vad_speech_prob:
    kind: topic
    name: speech_event/vad_speech_prob
    type: std_msgs/msg/Float32
    qos: sensor
    providers: [speech_event]
    users: []
    description: Speech probability (0-1) per 32 ms frame
  voice_activity:
    kind: topic
    name: speech_event/voice_activity
    type: std_msgs/msg/Bool
    qos: command
    providers: [speech_event]
    users: [text_to_speech]
    description: "True while a visitor speaks (text_to_speech stops on it: barge-in)"
  speech_direction:
    kind: topic
    name: speech_event/direction
    type: geometry_msgs/msg/Vector3Stamped
    qos: command
    providers: [speech_event]
    users: [overt_attention]
    description: Sound direction (x azimuth deg in the head frame, y elevation deg, z confidence)
  speech_recognition_action:
    kind: action
    name: speech_recognition
    type: dec_interfaces/action/SpeechRecognition
    providers: [speech_event]
    users: [behavior_controller]
    description: Wait for an utterance and return its transcript
  speech_set_enabled:
    kind: service
    name: speech_event/set_enabled
    type: std_srvs/srv/SetBool
    providers: [speech_event]
    users: [text_to_speech, behavior_controller]
    description: Recognition on or off (off while the robot speaks; voice activity keeps running)
  speech_set_language:
    kind: service
    name: speech_event/set_language
    type: dec_interfaces/srv/SetLanguage
    providers: [speech_event]
    users: [behavior_controller]
    description: Recognition language
  conversation_action:
    kind: action
    name: conversation_manager
    type: dec_interfaces/action/ConversationManager
    providers: [conversation_manager]
    users: [behavior_controller]
    description: Answer a prompt from the knowledge base, with its intent
  conversation_clear_history:
    kind: service
    name: conversation_manager/clear_history
    type: std_srvs/srv/Trigger
    providers: [conversation_manager]
    users: [behavior_controller]
    description: Forget the conversation so far
  conversation_reload_knowledge:
    kind: service
    name: conversation_manager/reload_knowledge
    type: std_srvs/srv/Trigger
    providers: [conversation_manager]
    users: []
    description: Read the knowledge files again (the index is rebuilt when they changed)
  conversation_set_language:
    kind: service
    name: conversation_manager/set_language
    type: dec_interfaces/srv/SetLanguage
    providers: [conversation_manager]
    users: [behavior_controller]
    description: Answer language

  # ------------------------------------------------------------------ navigation
  map:
    kind: topic
    name: map
    type: nav_msgs/msg/OccupancyGrid
    qos: latched
    providers: [map_server]
    users: [localization, navigator]
    description: The occupancy grid map (m per cell, origin in the map frame)
  keepout_mask:
    kind: topic
    name: keepout_filter_mask
    type: nav_msgs/msg/OccupancyGrid
    qos: latched
    providers: [map_server]
    users: [navigator]
    optional: true
    description: Keep-out zones (Nav2's filter-mask convention)
  load_map:
    kind: service
    name: map_server/load_map
    type: dec_interfaces/srv/LoadMap
    providers: [map_server]
    users: []
    description: Load another Nav2 map YAML and publish it (Nav2's LoadMap fields)
  localization:
    kind: topic
    name: localization
    type: nav_msgs/msg/Odometry
    qos: reliable_sensor
    providers: [localization]
    users: [gesture_execution, overt_attention, behavior_controller, navigator]
    description: The robot's pose (m, rad) in the map frame, with covariance
  initial_pose:
    kind: topic
    name: initialpose
    type: geometry_msgs/msg/PoseWithCovarianceStamped
    qos: command
    providers: []
    users: [localization]
    description: An operator's pose estimate (RViz's 2D Pose Estimate)
  localization_set_pose:
    kind: service
    name: localization/set_pose
    type: dec_interfaces/srv/SetPose
    providers: [localization]
    users: [behavior_controller]
    description: Set the robot's pose (m, theta rad)
  plan:
    kind: topic
    name: plan
    type: nav_msgs/msg/Path
    qos: command
    providers: [navigator]
    users: []
    description: The current global path
  navigate_action:
    kind: action
    name: navigate_to_pose
    type: dec_interfaces/action/NavigateToPose
    providers: [navigator]
    users: [behavior_controller]
    description: Drive to a pose in the map frame (Nav2's NavigateToPose fields)

  # ------------------------------------------------------------------ the mission
  tour_events:
    kind: topic
    name: behavior_controller/events
    type: dec_interfaces/msg/TourEvent
    qos: command
    depth: 50
    providers: [behavior_controller]
    users: [naoqi_bridge]
    description: Every status change and log line of the mission; the simulator hears the robot's speech here
