# Defaults of the face_detection node (ROS 2 params-file format); face_detection/README.md explains them.
face_detection:
  ros__parameters:
    camera_type: "pepper"
    use_compressed: false
    use_depth: true
    algorithm: "mediapipe"
    min_confidence: 0.5
    headpose_angle: 10.0
    gaze_mode: "pose_and_iris"
    iris_tolerance: 0.1
    tile_every: 6
    detect_every: 3
    pitch_bias: 9.5
    crop_scale: 1.5
    require_person_detection: true
    person_detection_timeout: 0.5
    prioritize_face_depth: true
    depth_min_m: 0.2
    depth_max_m: 10.0
    sync_max_interval: 0.05
    sixdrep_model: ""
    face_detector_model: ""
    onnx_threads: 1
    track_threshold: 0.45
    track_buffer: 30
    match_threshold: 0.8
    frame_rate: 15.0
    verbose_mode: false
    interfaces_file: ""
    interface_overrides: []
