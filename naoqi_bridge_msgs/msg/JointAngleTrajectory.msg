# Timed joint trajectory (upstream spelling; NAOqi ALMotion.angleInterpolation).
std_msgs/Header header          # stamp: when the data was produced; frame_id: its frame
string[] joint_names            # NAOqi joint names
float32[] joint_angles          # radians, one target per joint (or joint-major keyframes)
float32[] times                 # seconds from the start at which each angle is reached
uint8 relative                  # 0: absolute; 1: relative to the current angles
