# One tracked face seen by the face_detection node.
string label_id                 # stable identifier of the face track (same id while the track lives)
geometry_msgs/Point centroid    # x, y: face centre in image pixels; z: depth of the face in metres (NaN if unknown)
float32 width                   # face bounding-box width in pixels
float32 height                  # face bounding-box height in pixels
float32 confidence              # detector confidence, 0..1
bool mutual_gaze                # true when the visitor looks at the robot
float32 head_yaw                # visitor head yaw relative to the camera, radians (0 = facing the camera)
float32 head_pitch              # visitor head pitch relative to the camera, radians (0 = level)
