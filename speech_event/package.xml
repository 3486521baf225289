<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>speech_event</name>
  <version>0.1.0</version>
  <description>Pepper listens: voice activity with silero VAD, speech recognition with faster-whisper (Whisper tiny.en ships), muting while the robot speaks, barge-in and the sound direction from the four head microphones.</description>
  <maintainer email="maintainers@pepper-tour.dev">pepper-tour maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>dec_common</exec_depend>
  <exec_depend>dec_interfaces</exec_depend>
  <exec_depend>naoqi_bridge_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>

  <test_depend>naoqi_bridge</test_depend>
  <test_depend>espeak-ng</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
