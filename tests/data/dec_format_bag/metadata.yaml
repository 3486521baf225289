rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data: null
  duration:
    nanoseconds: 2548878640
  files:
  - duration:
      nanoseconds: 2548878640
    message_count: 28
    path: dec_format_bag.db3
    starting_time:
      nanoseconds_since_epoch: 1797349058829882417
  message_count: 28
  relative_file_paths:
  - dec_format_bag.db3
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1797349058829882417
  storage_identifier: sqlite3
  topics_with_message_count:
  - message_count: 14
    topic_metadata:
      name: /camera/color/camera_info
      offered_qos_profiles: []
      serialization_format: cdr
      type: sensor_msgs/msg/CameraInfo
      type_description_hash: 
        RIHS01_b3dfd68ff46c9d56c80fd3bd4ed22c7a4ddce8c8348f2f59c299e73118e7e275
  - message_count: 14
    topic_metadata:
      name: /camera/color/image_raw/compressed
      offered_qos_profiles: []
      serialization_format: cdr
      type: sensor_msgs/msg/CompressedImage
      type_description_hash: 
        RIHS01_15640771531571185e2efc8a100baf923961a4d15d5569652e6cb6691e8e371a
  version: 9
