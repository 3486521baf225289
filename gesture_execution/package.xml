<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>gesture_execution</name>
  <version>0.1.0</version>
  <description>Gesture execution for Pepper: named gestures on Bezier trajectories, deictic pointing with pinocchio inverse kinematics, bow and nod.</description>
  <maintainer email="maintainers@pepper-tour.dev">pepper-tour maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>dec_common</exec_depend>
  <exec_depend>dec_interfaces</exec_depend>
  <exec_depend>naoqi_bridge_msgs</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>

  <test_depend>dec_launch</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
