# Overt attention: one file for its three nodes (DEC's keys with their defaults).
/**:
  ros__parameters:
    verbose_mode: false
    interfaces_file: ""
    interface_overrides: []
    use_compressed: false
    camera_type: "pepper"          # pepper | realsense
saliency_node:
  ros__parameters:
    publish_map: true
    use_depth_weighting: true
    depth_min_m: 0.3
    depth_max_m: 10.0
    depth_weight_min: 0.2
    min_peak: 0.5
    num_peaks: 5
    process_hz: 1.0
overt_attention:
  ros__parameters:
    head_speed: 0.2
    start_enabled: true
    start_mode: "scanning"
    move_to_default_on_disable: true
    default_yaw: 0.0
    default_pitch: -0.2
    default_move_speed: 0.1
    saliency_yaw_lim: 1.2
    saliency_pitch_up: 0.3
    saliency_pitch_dn: -0.3
    face_max_dwell: 6.0
    face_timeout: 2.0
    sound_min_confidence: 0.3       # social mode, nobody in view: turn to a located voice this sure
    sound_max_age: 0.5
    engaged_priority_bonus: 2.0
    face_switch_cooldown: 1.0
    prefer_closer_faces: true
    max_face_distance: 5.0
    min_angular_change_deg: 2.0
    target_smoothing_alpha: 0.4
    saliency_min_score: 0.30
    saliency_min_cooldown: 1.5
    saliency_max_dwell: 3.0
    switch_score_ratio: 1.4
    same_target_threshold_deg: 5.0
    enable_ior: true
    ior_max_suppression: 0.9
    ior_half_life: 3.0
    ior_radius_deg: 15.0
    location_max_head_yaw: 1.5
    location_turn_speed: 0.4
    control_rate: 25.0
    seeking_yaw_range: 1.0
    seeking_scan_dwell: 1.0
    seeking_timeout: 10.0
    seeking_gaze_duration: 0.5
attention_visualization:
  ros__parameters:
    show_face_ids: true
    show_depth: true
    saliency_alpha: 0.4
