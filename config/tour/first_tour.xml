<?xml version="1.0"?>
<!-- The first simulated tour (make tour): what the modules that exist can do. Wait for a visitor while
     animating, greet with the welcome gesture and speech, present each exhibit from the start pose by
     pointing at it while describing it, say goodbye. Navigation, listening and conversation join this
     mission (see dec_tour.xml) as their modules land. Phrases come from the culture knowledge base
     ({phrase_greeting}, {utility_phrase_1}, ...), exhibits from the environment knowledge base. -->
<root BTCPP_format="4" main_tree_to_execute="FirstTour">
  <BehaviorTree ID="FirstTour">
    <Sequence name="Tour">
      <LogEvent event="tour_started" message="waiting for a visitor"/>
      <SetOvertAttentionMode mode="scanning"/>
      <SubTree ID="DetectVisitor" _autoremap="true"/>
      <SubTree ID="EngageVisitor" _autoremap="true"/>
      <SubTree ID="PresentExhibits" _autoremap="true"/>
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
      <TTS text="Let me show you what we have in this hall."/>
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
