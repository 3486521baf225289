# Defaults of the gesture_execution node (ROS 2 params-file format). verbose_mode is DEC's
# single key (verboseMode in DEC); the rest replace what DEC hard-coded.
gesture_execution:
  ros__parameters:
    verbose_mode: false
    gestures_file: ""                 # empty: the package's data/gesture.yaml
    pose_timeout: 2.0
    return_to_rest_time: 1.0
    default_deictic_duration_ms: 3000
    default_bow_angle_deg: 20
    default_nod_angle_deg: 15
    max_arm_azimuth_deg: 75.0
    turn_to_azimuth_deg: 30.0
    base_turn_speed: 0.4
    base_turn_tolerance_deg: 2.0
    base_turn_timeout: 15.0
    head_speed: 0.2
    interpolation: bezier
    marker_period: 0.5
    attention_timeout: 1.0
    interfaces_file: ""
    interface_overrides: []
