<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>conversation_manager</name>
  <version>0.1.0</version>
  <description>Conversation manager: retrieval over the exhibition's knowledge (ChromaDB, all-MiniLM-L6-v2 in numpy), offline extractive answers or any OpenAI-compatible LLM, intents, answer sentences streamed to text_to_speech.</description>
  <maintainer email="maintainers@pepper-tour.dev">pepper-tour maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>dec_common</exec_depend>
  <exec_depend>dec_interfaces</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>

  <test_depend>dec_launch</test_depend>
  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
