# Defaults of the heartbeat example node (ROS 2 params-file format).
heartbeat:
  ros__parameters:
    rate_hz: 2.0
    message: "alive"
    mode: "normal"
    verbose_mode: false
    interfaces_file: ""
    interface_overrides: []
