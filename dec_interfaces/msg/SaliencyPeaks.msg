# The strongest peaks of one saliency map.
std_msgs/Header header          # stamp and frame_id of the image the map was computed from
SalientPoint[] peaks            # strongest first
