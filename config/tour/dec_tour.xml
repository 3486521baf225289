<?xml version="1.0"?>
<!-- The complete DEC tour shape (BehaviorTree.CPP v4, DEC node IDs): detect a visitor, engage, ask whether
     they want a tour, walk them from exhibit to exhibit (navigation with retries, attention off while
     driving), describe each while pointing, answer questions, say goodbye and return to the start. It
     needs speech_event, conversation_manager and navigation, which later issues add; until then
     first_tour.xml is the mission of make tour. Open in Groot2 to edit. -->
<root BTCPP_format="4" main_tree_to_execute="DecTour">
  <include path="dec_tour_nodes.xml"/>
  <BehaviorTree ID="DecTour">
    <Sequence>
      <SetOvertAttention enabled="true"/>
      <SubTree ID="DetectVisitor" _autoremap="true"/>
      <SubTree ID="EngageVisitor" _autoremap="true"/>
      <Fallback name="TourOrDecline">
        <Sequence>
          <SubTree ID="QueryVisitorResponse" _autoremap="true"/>
          <SubTree ID="VisitExhibits" _autoremap="true"/>
          <SubTree ID="EndTour" _autoremap="true"/>
        </Sequence>
        <Sequence name="Declined">
          <TTS text="{phrase_decline}"/>
          <Gesture gesture_type="bow" bow_nod_angle="15" gesture_duration="2000"/>
        </Sequence>
      </Fallback>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="DetectVisitor">
    <Parallel success_count="1" failure_count="1">
      <Action ID="AnimateBehavior" behavior_type="All" selected_range="0.5" duration_seconds="0"/>
      <Condition ID="IsVisitorDiscovered" timeout="300"/>
    </Parallel>
  </BehaviorTree>

  <BehaviorTree ID="EngageVisitor">
    <Sequence>
      <StopAnimateBehavior/>
      <SetOvertAttentionMode mode="seeking"/>
      <RetryUntilSuccessful num_attempts="3">
        <IsMutualGazeDiscovered timeout="10.0" min_duration="0.5"/>
      </RetryUntilSuccessful>
      <Parallel success_count="-1" failure_count="1">
        <Gesture gesture_type="welcome" gesture_duration="3000"/>
        <SpeechWithFeedback say="{phrase_greeting}"/>
      </Parallel>
      <TTS text="{phrase_offer_tour}"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="QueryVisitorResponse">
    <Sequence>
      <SetSpeechListening enabled="true"/>
      <RetryUntilSuccessful num_attempts="2">
        <Fallback>
          <GetVisitorResponse timeout="10.0" visitor_response="{visitor_response}"/>
          <Sequence>
            <TTS text="{utility_phrase_6}"/>
            <AlwaysFailure/>
          </Sequence>
        </Fallback>
      </RetryUntilSuccessful>
      <IsVisitorResponseYes visitor_response="{visitor_response}"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="VisitExhibits">
    <Sequence>
      <RetrieveListOfExhibits exhibit_list="{exhibit_queue}"/>
      <ForceSuccess>
        <KeepRunningUntilFailure>
          <Sequence>
            <IsListWithExhibit exhibit_list="{exhibit_queue}"/>
            <SelectExhibit exhibit_list="{exhibit_queue}" language="{language}"/>
            <TTS text="{utility_phrase_1}"/>
            <SetOvertAttention enabled="false"/>
            <RetryUntilSuccessful num_attempts="3">
              <Navigate goal_x="{exhibit_goal_x}" goal_y="{exhibit_goal_y}" goal_theta="{exhibit_goal_theta}"
                        distance_remaining="{distance}" recoveries="{recoveries}"/>
            </RetryUntilSuccessful>
            <SetOvertAttentionMode mode="seeking"/>
            <Delay delay_msec="500">
              <TTS text="{utility_phrase_2}"/>
            </Delay>
            <Parallel success_count="-1" failure_count="1">
              <Gesture gesture_type="point" location_x="{exhibit_location_x}" location_y="{exhibit_location_y}"
                       location_z="{exhibit_location_z}" gesture_duration="4000"/>
              <TTS text="{exhibit_speech}"/>
            </Parallel>
            <SubTree ID="AnswerQuestion" _autoremap="true"/>
            <PopExhibitFromList exhibit_list="{exhibit_queue}" remaining_count="{remaining}"/>
          </Sequence>
        </KeepRunningUntilFailure>
      </ForceSuccess>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="AnswerQuestion">
    <ForceSuccess>
      <Sequence>
        <TTS text="{utility_phrase_5}"/>
        <GetVisitorResponse timeout="6.0" visitor_response="{question}"/>
        <Inverter>
          <CheckBlackboard key="question" expected="no"/>
        </Inverter>
        <ConversationManager prompt="{question}" response="{answer}" intent="{intent}"/>
        <TTS text="{answer}"/>
      </Sequence>
    </ForceSuccess>
  </BehaviorTree>

  <BehaviorTree ID="EndTour">
    <Sequence>
      <TTS text="{utility_phrase_4}"/>
      <Parallel success_count="-1" failure_count="1">
        <Gesture gesture_type="goodbye" gesture_duration="3000"/>
        <TTS text="{phrase_goodbye}"/>
      </Parallel>
      <LogEvent level="info" event="tour_finished" message="returning to the start"/>
      <SetOvertAttention enabled="false"/>
      <Navigate goal_x="{start_x}" goal_y="{start_y}" goal_theta="{start_theta}"/>
    </Sequence>
  </BehaviorTree>
</root>
