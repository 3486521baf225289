# Keyframed joint trajectory (DEC fork; NAOqi angleInterpolationBezier or angleInterpolation).
# joint_angles and times are flattened joint-major: all keyframes of joint_names[0], then of joint_names[1], ...
std_msgs/Header header          # stamp: when the data was produced; frame_id: its frame
string[] joint_names            # NAOqi joint names
float32[] joint_angles          # radians, keyframes of every joint, joint-major
float32[] times                 # seconds from the start of each keyframe, flattened the same way
uint8 relative                  # 0: absolute; 1: relative to the current angles
bool use_bezier                 # true: Bezier interpolation (angleInterpolationBezier); false: linear timing
