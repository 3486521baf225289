# person_detection: defaults of every parameter (DEC's values: confidence 0.6, ByteTrack 0.45 / 30 / 0.8).
person_detection:
  ros__parameters:
    camera_type: "pepper"            # pepper | realsense
    use_compressed: false            # JPEG colour + compressedDepth
    use_depth: true
    model_path: ""                   # empty: the shipped SSDLite-MobileNetV2 person model; or a YOLOv8/11 ONNX
    model_precision: "int8"          # shipped model: int8 (quantised) | float
    confidence_threshold: 0.6
    nms_iou_threshold: 0.45          # YOLO models (the SSD graph does its own NMS)
    target_classes: ["person"]
    num_threads: 1
    max_rate: 0.0                    # 0: every frame
    image_timeout: 2.0
    sync_max_interval: 0.05
    depth_core_fraction: 0.4
    track_threshold: 0.45
    track_buffer: 30
    match_threshold: 0.8
    frame_rate: 30.0
    verbose_mode: false
    interfaces_file: ""
    interface_overrides: []
