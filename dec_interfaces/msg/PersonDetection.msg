# All persons found in one camera image.
std_msgs/Header header          # stamp and frame_id of the image the persons were found in
Person[] persons                # one entry per tracked person
