<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>text_to_speech</name>
  <version>0.1.0</version>
  <description>Pepper's speech: espeak-ng, Kokoro-82M (kokoro-onnx), ElevenLabs or NAOqi engines, local or on-robot playback (file or stream), sentence pipelining, microphone muting and barge-in.</description>
  <maintainer email="maintainers@pepper-tour.dev">pepper-tour maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>dec_common</exec_depend>
  <exec_depend>dec_interfaces</exec_depend>
  <exec_depend>naoqi_bridge_msgs</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>espeak-ng</exec_depend>

  <test_depend>naoqi_bridge</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
