# One tracked person seen by the person_detection node.
string label_id                 # stable identifier of the person track
string class_name               # detector class, normally "person"
float32 confidence              # detector confidence, 0..1
geometry_msgs/Point centroid    # x, y: box centre in image pixels; z: depth at the centre in metres (NaN if unknown)
float32 width                   # bounding-box width in pixels
float32 height                  # bounding-box height in pixels
geometry_msgs/Point position    # person position in the camera optical frame, metres (NaN when depth is unknown)
