<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pepper_navmap</name>
  <version>0.1.0</version>
  <description>Nav2-compatible navigation in Python: map server with keep-out mask, particle-filter localization, navigator (costmaps, A* planner, regulated pure pursuit, recoveries) and the navmap_tool command line.</description>
  <maintainer email="maintainers@pepper-tour.dev">pepper-tour maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>dec_common</exec_depend>
  <exec_depend>dec_interfaces</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>

  <test_depend>dec_launch</test_depend>
  <test_depend>naoqi_bridge</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
