rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data: null
  duration:
    nanoseconds: 5933362944
  files:
  - duration:
      nanoseconds: 5933362944
    message_count: 360
    path: sim_faces_bag.mcap
    starting_time:
      nanoseconds_since_epoch: 1797314742000000000
  message_count: 360
  relative_file_paths:
  - sim_faces_bag.mcap
  ros_distro: rosbags
  starting_time:
    nanoseconds_since_epoch: 1797314742000000000
  storage_identifier: mcap
  topics_with_message_count:
  - message_count: 90
    topic_metadata:
      name: /naoqi_driver/camera/front/image_raw/compressed
      offered_qos_profiles: []
      serialization_format: cdr
      type: sensor_msgs/msg/CompressedImage
      type_description_hash: 
        RIHS01_15640771531571185e2efc8a100baf923961a4d15d5569652e6cb6691e8e371a
  - message_count: 90
    topic_metadata:
      name: /naoqi_driver/camera/front/camera_info
      offered_qos_profiles: []
      serialization_format: cdr
      type: sensor_msgs/msg/CameraInfo
      type_description_hash: 
        RIHS01_b3dfd68ff46c9d56c80fd3bd4ed22c7a4ddce8c8348f2f59c299e73118e7e275
  - message_count: 90
    topic_metadata:
      name: /naoqi_driver/camera/depth/image_raw/compressedDepth
      offered_qos_profiles: []
      serialization_format: cdr
      type: sensor_msgs/msg/CompressedImage
      type_description_hash: 
        RIHS01_15640771531571185e2efc8a100baf923961a4d15d5569652e6cb6691e8e371a
  - message_count: 90
    topic_metadata:
      name: /sim/face_detection/data
      offered_qos_profiles: []
      serialization_format: cdr
      type: dec_interfaces/msg/FaceDetection
      type_description_hash: 
        RIHS01_f795fc0118a6f67ef832278b66df763ac467bc7166d9c61bfe40cdb2def6fb92
  version: 9
