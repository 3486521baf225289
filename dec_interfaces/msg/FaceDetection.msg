# All faces found in one camera image.
std_msgs/Header header          # stamp and frame_id of the image the faces were found in
Face[] faces                    # one entry per tracked face
