# Move joints to angles (naoqi_bridge_msgs upstream; NAOqi ALMotion.setAngles / changeAngles).
std_msgs/Header header          # stamp: when the data was produced; frame_id: its frame
string[] joint_names            # NAOqi joint names, or one group keyword such as "Body", "Head", "RArm"
float32[] joint_angles          # radians (RHand/LHand: open fraction 0..1), one per joint name
float32 speed                   # fraction of each joint's maximum velocity, 0..1
uint8 relative                  # 0: absolute angles; 1: angles are added to the current ones
