<?xml version="1.0"?>
<!-- The first simulated tour (make tour): what the modules that exist can do. Wait for a visitor while
     animating, greet with the welcome gesture and speech, ask whether they want a tour and route on the
     intent of the answer (speech_event hears it, conversation_manager classifies it), present each exhibit
     from the start pose by pointing at it while describing it, take one question and answer it from the
     knowledge base, say goodbye. Navigation joins this mission (see dec_tour.xml) when it lands. Phrases
     come from the culture knowledge base ({phrase_greeting}, {utility_phrase_1}, ...), exhibits from the
     environment knowledge base. -->
<root BTCPP_format="4" main_tree_to_execute="FirstTour">
  <BehaviorTree ID="FirstTour">
    <Sequence name="Tour">
      <LogEvent event="tour_started" message="waiting for a visitor"/>
      <SetOvertAttentionMode mode="scanning"/>
      <SubTree ID="DetectVisitor" _autoremap="true"/>
      <SubTree ID="EngageVisitor" _autoremap="true"/>
      <!-- a visitor who declines gets a friendly word instead of the tour; no answer: the tour goes on -->
      <IfThenElse>
        <ScriptCondition code="tour_intent != 'NEGATIVE'"/>
        <SubTree ID="PresentExhibits" _autoremap="true"/>
        <TTS text="No problem. Enjoy the exhibition, and ask me if you need anything."/>
      </IfThenElse>
      <SubTree ID="EndTour" _autoremap="true"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="DetectVisitor">
    <Parallel name="AnimateUntilVisitor" success_count="1" failure_count="1">
      <AnimateBehavior behavior_type="All" selected_range="0.5" duration_seconds="0"/>
      <IsVisitorDiscovered timeout="120"/>
    </Parallel>
  </BehaviorTree>

  <BehaviorTree ID="EngageVisitor">
    <Sequence>
      <SetOvertAttentionMode mode="social"/>
      <ForceSuccess>
        <IsMutualGazeDiscovered timeout="5" min_duration="0.3"/>
      </ForceSuccess>
      <Parallel name="Greet" success_count="-1" failure_count="1">
        <ForceSuccess>
          <Gesture gesture_type="welcome" gesture_duration="3000"/>
        </ForceSuccess>
        <TTS text="{phrase_greeting}"/>
      </Parallel>
      <Script code="tour_intent := ''"/>
      <TTS text="Would you like a tour of the hall?"/>
      <ForceSuccess>
        <Sequence name="AskForTour">
          <GetVisitorResponse timeout="10" visitor_response="{tour_answer}"/>
          <ConversationManager prompt="{tour_answer}" response="{tour_reply}" intent="{tour_intent}"/>
          <LogEvent event="visitor_intent" message="{tour_intent}"/>
        </Sequence>
      </ForceSuccess>
      <IfThenElse>
        <ScriptCondition code="tour_intent != 'NEGATIVE'"/>
        <TTS text="Let me show you what we have in this hall."/>
        <AlwaysSuccess/>
      </IfThenElse>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="PresentExhibits">
    <Sequence>
      <RetrieveListOfExhibits exhibit_list="{exhibit_queue}"/>
      <ForceSuccess>
        <KeepRunningUntilFailure>
          <Sequence name="PresentOne">
            <IsListWithExhibit exhibit_list="{exhibit_queue}"/>
            <SelectExhibit exhibit_list="{exhibit_queue}" language="{language}"/>
            <SetOvertAttentionMode mode="location" location_x="{exhibit_location_x}"
                                   location_y="{exhibit_location_y}" location_z="{exhibit_location_z}"/>
            <!-- a description that fails (a speech error is reported as a TourEvent) does not end the tour -->
            <ForceSuccess>
              <Parallel name="PointAndDescribe" success_count="-1" failure_count="1">
                <ForceSuccess>
                  <Gesture gesture_type="point" gesture_duration="4000" location_x="{exhibit_location_x}"
                           location_y="{exhibit_location_y}" location_z="{exhibit_location_z}"/>
                </ForceSuccess>
                <TTS text="{exhibit_speech}"/>
              </Parallel>
            </ForceSuccess>
            <SetOvertAttentionMode mode="social"/>
            <PopExhibitFromList exhibit_list="{exhibit_queue}" remaining_count="{remaining}"/>
            <LogEvent event="exhibit_presented" message="{exhibit_name}"/>
          </Sequence>
        </KeepRunningUntilFailure>
      </ForceSuccess>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="EndTour">
    <Sequence>
      <TTS text="{utility_phrase_4}"/>
      <!-- one question from the visitor, answered from the knowledge base -->
      <ForceSuccess>
        <Sequence name="TakeAQuestion">
          <TTS text="Do you have a question for me?"/>
          <GetVisitorResponse timeout="10" visitor_response="{question}"/>
          <ConversationManager prompt="{question}" response="{answer}" intent="{question_intent}"/>
          <ScriptCondition code="question_intent != 'NEGATIVE' &amp;&amp; question_intent != 'STOP'"/>
          <LogEvent event="question_answered" message="{question}"/>
          <TTS text="{answer}"/>
        </Sequence>
      </ForceSuccess>
      <Parallel name="Goodbye" success_count="-1" failure_count="1">
        <ForceSuccess>
          <Gesture gesture_type="goodbye" gesture_duration="3000"/>
        </ForceSuccess>
        <TTS text="{phrase_goodbye}"/>
      </Parallel>
      <LogEvent event="tour_finished" message="goodbye said"/>
    </Sequence>
  </BehaviorTree>
</root>
