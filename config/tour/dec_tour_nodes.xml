<?xml version="1.0"?>
<!-- TreeNodesModel of the DEC node library (ports and defaults), for Groot2 and for load-time checks. -->
<root BTCPP_format="4">
  <TreeNodesModel>
    <Action ID="AnimateBehavior">
      <input_port name="behavior_type" type="std::string" default="All"/>
      <input_port name="selected_range" type="double" default="0.5"/>
      <input_port name="duration_seconds" type="int" default="0"/>
      <output_port name="message" type="std::string"/>
    </Action>
    <Action ID="Gesture">
      <input_port name="gesture_type" type="std::string"/>
      <input_port name="gesture_name" type="std::string" default=""/>
      <input_port name="gesture_duration" type="int" default="3000"/>
      <input_port name="bow_nod_angle" type="int" default="0"/>
      <input_port name="location_x" type="double" default="0"/>
      <input_port name="location_y" type="double" default="0"/>
      <input_port name="location_z" type="double" default="0"/>
      <output_port name="message" type="std::string"/>
    </Action>
    <Action ID="TTS">
      <input_port name="text" type="std::string"/>
    </Action>
    <Action ID="Navigate">
      <input_port name="goal_x" type="double"/>
      <input_port name="goal_y" type="double"/>
      <input_port name="goal_theta" type="double" default="0"/>
      <input_port name="frame_id" type="std::string" default="map"/>
      <output_port name="distance_remaining" type="double"/>
      <output_port name="recoveries" type="int"/>
    </Action>
    <Condition ID="IsVisitorDiscovered">
      <input_port name="timeout" type="double" default="30.0"/>
    </Condition>
    <Condition ID="IsMutualGazeDiscovered">
      <input_port name="timeout" type="double" default="10.0"/>
      <input_port name="min_duration" type="double" default="0.5"/>
    </Condition>
  </TreeNodesModel>
</root>
