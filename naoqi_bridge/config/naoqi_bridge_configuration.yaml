# Defaults of the naoqi_bridge node (ROS 2 params-file format). See the package README for each key.
naoqi_bridge:
  ros__parameters:
    backend: "sim"                  # sim | naoqi
    robot_ip: "127.0.0.1"
    port: 9559
    transport: "tcp"                # tcps for NAOqi 2.9 (port 9503, user + password)
    user: ""
    password: ""
    call_timeout: 2.0
    reconnect_max_delay: 10.0
    wake_up: true
    rest_on_cleanup: true
    autonomous_life: "keep"         # keep | disabled | solitary | safeguard
    basic_awareness: "off"          # keep | on | off
    camera_type: "pepper"           # pepper | realsense (camera topic names from config/interfaces.yaml)
    joint_states_rate: 50.0
    odom_rate: 15.0
    tf_rate: 10.0
    laser_rate: 10.0
    imu_rate: 20.0
    camera_fps: 15.0
    camera_width: 640
    camera_height: 480
    publish_depth: true
    publish_compressed: true
    jpeg_quality: 80
    cmd_vel_timeout: 1.0
    max_audio_file_bytes: 50000000
    scenario: "tour_default"        # config/sim/<name>.yaml
    map_yaml: ""                    # with environment_knowledge_base: the world from a Nav2 map + DEC KB
    environment_knowledge_base: ""  # (empty: the scenario's scene file)
    seed: -1
    physics_rate: 100.0
    odom_scale_error: 0.0
    odom_yaw_drift: 0.0
    odom_noise: 0.0
    render_scale: 0.5
    visitor_gain: 0.6
    speaker_echo_gain: 0.0
    audio_chunk_frames: 4096
    output_dir: ""
    hear_robot_speech: true
    verbose_mode: false
    interfaces_file: ""
    interface_overrides: []
