# Defaults of the animate_behavior node (ROS 2 params-file format): every key of DEC's
# table (with its DEC default) plus the base-turn and housekeeping keys.
animate_behavior:
  ros__parameters:
    verbose_mode: false
    led_enabled: true
    led_white_step: 0.06
    led_dark_step: 0.04
    led_fade_duration: 0.10
    led_white_hold: 2.0
    led_dark_pause: 0.2
    gesture_update_rate: 30.0
    gesture_smoothing_factor: 0.15
    gesture_motion_speed: 0.08
    gesture_interval_min: 2.5
    gesture_interval_max: 4.5
    gesture_rotation_interval: 5.0
    rotation_speed: 0.3
    rotation_angle_deg: 45.0
    base_command_interval: 0.2
    home_speed: 0.2
    feedback_rate: 2.0
    limbs_file: ""
    seed: -1
    interfaces_file: ""
    interface_overrides: []
