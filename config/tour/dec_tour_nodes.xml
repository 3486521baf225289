<?xml version="1.0"?>
<!-- TreeNodesModel of the DEC node library nodes and the subtrees with ports that dec_tour.xml uses
     (ports, types and defaults, as behavior_controller.library declares them), for Groot2 and for load-time
     checks. mission_tool export writes the same model for any mission. -->
<root BTCPP_format="4">
  <TreeNodesModel>
    <Action ID="AnimateBehavior">
      <input_port name="behavior_type" type="std::string" default="All"/>
      <input_port name="selected_range" type="double" default="0.5"/>
      <input_port name="duration_seconds" type="int" default="0">0 = until halted</input_port>
      <output_port name="message" type="std::string"/>
    </Action>
    <Action ID="ConversationManager">
      <input_port name="prompt" type="std::string"/>
      <output_port name="response" type="std::string"/>
      <output_port name="intent" type="std::string"/>
    </Action>
    <Action ID="Gesture">
      <input_port name="gesture_type" type="std::string"/>
      <input_port name="gesture_name" type="std::string" default=""/>
      <input_port name="gesture_duration" type="int" default="3000">ms</input_port>
      <input_port name="bow_nod_angle" type="int" default="0">degrees</input_port>
      <input_port name="location_x" type="double" default="0"/>
      <input_port name="location_y" type="double" default="0"/>
      <input_port name="location_z" type="double" default="0"/>
      <output_port name="message" type="std::string"/>
    </Action>
    <Action ID="GetVisitorResponse">
      <input_port name="timeout" type="double" default="10.0"/>
      <output_port name="visitor_response" type="std::string"/>
    </Action>
    <Condition ID="IsListWithExhibit">
      <input_port name="exhibit_list" type="std::vector&lt;int&gt;"/>
    </Condition>
    <Condition ID="IsMutualGazeDiscovered">
      <input_port name="timeout" type="double" default="10.0"/>
      <input_port name="min_duration" type="double" default="0.5"/>
    </Condition>
    <Condition ID="IsVisitorDiscovered">
      <input_port name="timeout" type="double" default="30.0"/>
    </Condition>
    <Condition ID="IsVisitorPresent">
      <input_port name="timeout" type="double" default="3.0">seconds to wait for a face</input_port>
      <input_port name="max_age" type="double" default="1.0">seconds a detection stays valid</input_port>
      <input_port name="require_gaze" type="bool" default="false">only a face looking at the robot counts</input_port>
    </Condition>
    <Condition ID="IsVisitorResponseYes">
      <input_port name="visitor_response" type="std::string"/>
    </Condition>
    <Action ID="LogEvent">
      <input_port name="level" type="std::string" default="info"/>
      <input_port name="message" type="std::string"/>
      <input_port name="event" type="std::string" default="log"/>
    </Action>
    <Action ID="Navigate">
      <input_port name="goal_x" type="double"/>
      <input_port name="goal_y" type="double"/>
      <input_port name="goal_theta" type="double" default="0"/>
      <input_port name="frame_id" type="std::string" default="map"/>
      <output_port name="distance_remaining" type="double"/>
      <output_port name="recoveries" type="int"/>
    </Action>
    <Action ID="PopExhibitFromList">
      <inout_port name="exhibit_list" type="std::vector&lt;int&gt;"/>
      <output_port name="remaining_count" type="int"/>
    </Action>
    <Action ID="RetrieveListOfExhibits">
      <output_port name="exhibit_list" type="std::vector&lt;int&gt;"/>
    </Action>
    <Action ID="SelectExhibit">
      <input_port name="exhibit_list" type="std::vector&lt;int&gt;"/>
      <input_port name="language" type="std::string" default="english"/>
      <output_port name="exhibit_speech" type="std::string" default="{=}"/>
      <output_port name="exhibit_name" type="std::string" default="{=}"/>
      <output_port name="exhibit_goal_x" type="double" default="{=}"/>
      <output_port name="exhibit_goal_y" type="double" default="{=}"/>
      <output_port name="exhibit_goal_theta" type="double" default="{=}"/>
      <output_port name="exhibit_location_x" type="double" default="{=}"/>
      <output_port name="exhibit_location_y" type="double" default="{=}"/>
      <output_port name="exhibit_location_z" type="double" default="{=}"/>
    </Action>
    <Action ID="SetOvertAttention">
      <input_port name="enabled" type="bool" default="true"/>
      <output_port name="message" type="std::string"/>
    </Action>
    <Action ID="SetOvertAttentionMode">
      <input_port name="mode" type="std::string" default="social"/>
      <input_port name="location_x" type="double" default="0"/>
      <input_port name="location_y" type="double" default="0"/>
      <input_port name="location_z" type="double" default="0"/>
      <output_port name="message" type="std::string"/>
    </Action>
    <Action ID="SetSpeechListening">
      <input_port name="enabled" type="bool" default="true"/>
      <output_port name="message" type="std::string"/>
    </Action>
    <Action ID="SpeechWithFeedback">
      <input_port name="say" type="std::string"/>
      <output_port name="started" type="bool"/>
      <output_port name="bookmark" type="int"/>
      <output_port name="current_word" type="std::string"/>
    </Action>
    <Action ID="StopAnimateBehavior"/>
    <Action ID="TTS">
      <input_port name="text" type="std::string"/>
      <input_port name="language" type="std::string" default=""/>
    </Action>
    <SubTree ID="DriveTo">
      <input_port name="goal_x" type="double">m, map frame</input_port>
      <input_port name="goal_y" type="double">m, map frame</input_port>
      <input_port name="goal_theta" type="double" default="0">radians</input_port>
    </SubTree>
    <SubTree ID="AnswerQuestion">
      <input_port name="ask" type="std::string" default="">what to say first (empty: only listen)</input_port>
      <input_port name="listen" type="double" default="6">seconds to wait for the visitor to start speaking</input_port>
    </SubTree>
    <SubTree ID="SayGoodbye">
      <input_port name="goodbye_text" type="std::string">the words said with the goodbye gesture</input_port>
    </SubTree>
  </TreeNodesModel>
</root>
