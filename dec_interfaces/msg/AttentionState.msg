# What the overt attention controller is doing and why.
std_msgs/Header header          # stamp: when the data was produced; frame_id: its frame
string mode                     # social | scanning | seeking | location | disabled
string target_kind              # face | saliency | location | none
string target_id                # face label_id, peak index or location name; empty when none
float32 yaw                     # commanded head yaw, radians
float32 pitch                   # commanded head pitch, radians
string seeking_status           # seeking mode: searching | succeeded | failed (after seeking_timeout); empty otherwise
bool gaze_established           # true once mutual gaze with the attended face holds (seeking mode result)
SalientPoint[] inhibited        # locations under inhibition of return; score = their current suppression weight (0..1)
