<?xml version="1.0"?>
<!-- The simulated tour (make tour). Wait for a visitor while animating, greet with the welcome gesture and
     speech, ask whether they want a tour and route on the intent of the answer (speech_event hears it,
     conversation_manager classifies it), then walk the visitor to each exhibit of the environment knowledge
     base (navigate_to_pose; overt attention off while driving, as in DEC's mission), point at it while
     describing it, listen briefly for a "stop" (STOP intent: the tour ends there), check before the next
     exhibit that the visitor is still seen (if not: visitor_lost, one re-engagement try, then the tour
     ends), go back to the start, take one question and answer it from the knowledge base, say goodbye.
     A visitor who declined, stopped the tour or left gets a short goodbye without the end-of-tour words. An exhibit the robot cannot reach is skipped with a warning. dec_tour.xml is DEC's own shape of
     the same tour. Phrases come from the culture knowledge base ({phrase_greeting}, {utility_phrase_1},
     ...), exhibits and the start pose from the environment knowledge base (theta converted to radians
     when it is loaded). -->
<root BTCPP_format="4" main_tree_to_execute="FirstTour">
  <BehaviorTree ID="FirstTour">
    <Sequence name="Tour">
      <LogEvent event="tour_started" message="waiting for a visitor"/>
      <SetOvertAttentionMode mode="scanning"/>
      <SubTree ID="DetectVisitor" _autoremap="true"/>
      <SubTree ID="EngageVisitor" _autoremap="true"/>
      <!-- a no or a stop declines the tour; no answer: the tour goes on. tour_outcome: completed, declined,
           stopped (the visitor said stop between exhibits) or visitor_gone (lost and not won back) -->
      <IfThenElse>
        <ScriptCondition code="tour_intent != 'NEGATIVE' &amp;&amp; tour_intent != 'STOP'"/>
        <Sequence>
          <Script code="tour_outcome := 'completed'"/>
          <SubTree ID="PresentExhibits" _autoremap="true"/>
        </Sequence>
        <Script code="tour_outcome := 'declined'"/>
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
        <ScriptCondition code="tour_intent != 'NEGATIVE' &amp;&amp; tour_intent != 'STOP'"/>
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
          <Sequence name="VisitOne">
            <IsListWithExhibit exhibit_list="{exhibit_queue}"/>
            <SelectExhibit exhibit_list="{exhibit_queue}" language="{language}"/>
            <Script code="at_exhibit := 'no'"/>
            <TTS text="{utility_phrase_1}"/>
            <IfThenElse>
              <SubTree ID="DriveTo" goal_x="{exhibit_goal_x}" goal_y="{exhibit_goal_y}"
                       goal_theta="{exhibit_goal_theta}"/>
              <Sequence name="PresentOne">
                <LogEvent event="exhibit_reached" message="{exhibit_name}"/>
                <Script code="at_exhibit := 'yes'"/>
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
                <LogEvent event="exhibit_presented" message="{exhibit_name}"/>
                <SubTree ID="ListenForStop" _autoremap="true"/>
              </Sequence>
              <LogEvent level="warn" event="exhibit_skipped" message="{exhibit_name}"/>
            </IfThenElse>
            <PopExhibitFromList exhibit_list="{exhibit_queue}" remaining_count="{remaining}"/>
            <!-- before the next exhibit: is the visitor still with us? -->
            <IfThenElse>
              <ScriptCondition code="remaining > 0"/>
              <SubTree ID="KeepVisitor" _autoremap="true"/>
              <AlwaysSuccess/>
            </IfThenElse>
          </Sequence>
        </KeepRunningUntilFailure>
      </ForceSuccess>
    </Sequence>
  </BehaviorTree>

  <!-- a short listen after a description: a STOP ends the exhibit loop (this subtree fails); anything
       else, or silence, lets the tour go on -->
  <BehaviorTree ID="ListenForStop">
    <Sequence>
      <Script code="exhibit_intent := ''"/>
      <ForceSuccess>
        <Sequence name="ListenAfterExhibit">
          <GetVisitorResponse timeout="3" visitor_response="{exhibit_answer}"/>
          <ConversationManager prompt="{exhibit_answer}" response="{exhibit_reply}" intent="{exhibit_intent}"/>
        </Sequence>
      </ForceSuccess>
      <IfThenElse>
        <ScriptCondition code="exhibit_intent == 'STOP'"/>
        <Sequence name="VisitorSaysStop">
          <LogEvent event="visitor_intent" message="{exhibit_intent}"/>
          <Script code="tour_outcome := 'stopped'"/>
          <AlwaysFailure/>
        </Sequence>
        <AlwaysSuccess/>
      </IfThenElse>
    </Sequence>
  </BehaviorTree>

  <!-- the engaged visitor must still be seen. A visitor who follows stands behind the robot at an exhibit,
       so it first turns round on the spot (attention stays social). Then a face within the last second,
       waiting up to 4 s; if not: visitor_lost, one re-engagement try (seek, ask, wait for mutual gaze), and
       the subtree fails when the visitor does not come back (tour_outcome visitor_gone) -->
  <BehaviorTree ID="KeepVisitor">
    <Sequence>
      <IfThenElse>
        <ScriptCondition code="at_exhibit == 'yes'"/>
        <ForceSuccess>
          <Sequence name="TurnToVisitor">
            <Script code="facing_back := exhibit_goal_theta + 3.14159"/>
            <Navigate goal_x="{exhibit_goal_x}" goal_y="{exhibit_goal_y}" goal_theta="{facing_back}"/>
          </Sequence>
        </ForceSuccess>
        <AlwaysSuccess/>
      </IfThenElse>
      <Fallback>
        <IsVisitorPresent timeout="4" max_age="1.0"/>
        <Sequence name="Reengage">
          <LogEvent level="warn" event="visitor_lost" message="the visitor is no longer seen"/>
          <SetOvertAttentionMode mode="seeking"/>
          <LogEvent event="visitor_reengagement" message="seeking the visitor"/>
          <TTS text="Are you still with me?"/>
          <IfThenElse>
            <IsMutualGazeDiscovered timeout="8" min_duration="0.3"/>
            <Sequence>
              <SetOvertAttentionMode mode="social"/>
              <LogEvent event="visitor_reengaged" message="the visitor looks at the robot again"/>
            </Sequence>
            <Sequence>
              <SetOvertAttentionMode mode="social"/>
              <Script code="tour_outcome := 'visitor_gone'"/>
              <LogEvent level="warn" event="visitor_gone" message="the visitor did not come back"/>
              <AlwaysFailure/>
            </Sequence>
          </IfThenElse>
        </Sequence>
      </Fallback>
    </Sequence>
  </BehaviorTree>

  <!-- drive to a pose with overt attention off (the head looks ahead), two tries; attention comes back in
       social mode whether the pose was reached or not -->
  <BehaviorTree ID="DriveTo">
    <Sequence>
      <SetOvertAttention enabled="false"/>
      <IfThenElse>
        <RetryUntilSuccessful num_attempts="2">
          <Navigate goal_x="{goal_x}" goal_y="{goal_y}" goal_theta="{goal_theta}"/>
        </RetryUntilSuccessful>
        <SetOvertAttentionMode mode="social"/>
        <Sequence>
          <SetOvertAttentionMode mode="social"/>
          <AlwaysFailure/>
        </Sequence>
      </IfThenElse>
    </Sequence>
  </BehaviorTree>

  <!-- a completed tour: back to the start, one question, the culture's goodbye. Declined, stopped or
       left: a short goodbye without the end-of-tour words, then (stopped or left) back to the start -->
  <BehaviorTree ID="EndTour">
    <Sequence>
      <Switch3 variable="{tour_outcome}" case_1="completed" case_2="declined" case_3="stopped">
        <Sequence name="EndOfTour">
          <Sequence name="ReturnToStart">
            <TTS text="{utility_phrase_4}"/>
            <TTS text="{utility_phrase_1}"/>
            <IfThenElse>
              <SubTree ID="DriveTo" goal_x="{start_x}" goal_y="{start_y}" goal_theta="{start_theta}"/>
              <LogEvent event="returned_to_start" message="back at the start"/>
              <LogEvent level="warn" event="start_not_reached" message="the start pose was not reached"/>
            </IfThenElse>
          </Sequence>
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
          <SubTree ID="SayGoodbye" goodbye_text="{phrase_goodbye}"/>
        </Sequence>
        <SubTree ID="SayGoodbye"
                 goodbye_text="No problem. Enjoy the exhibition, and ask me if you need anything. Goodbye!"/>
        <Sequence name="StoppedByTheVisitor">
          <SubTree ID="SayGoodbye" goodbye_text="Of course, we will stop here. Thank you for your visit. Goodbye!"/>
          <SubTree ID="BackToStart" _autoremap="true"/>
        </Sequence>
        <Sequence name="VisitorGone">
          <SubTree ID="SayGoodbye" goodbye_text="It seems you had to go. Thank you for your visit. Goodbye!"/>
          <SubTree ID="BackToStart" _autoremap="true"/>
        </Sequence>
      </Switch3>
      <LogEvent event="tour_finished" message="goodbye said"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="SayGoodbye">
    <Parallel name="Goodbye" success_count="-1" failure_count="1">
      <ForceSuccess>
        <Gesture gesture_type="goodbye" gesture_duration="3000"/>
      </ForceSuccess>
      <TTS text="{goodbye_text}"/>
    </Parallel>
  </BehaviorTree>

  <!-- back to the start without a word (the tour has ended) -->
  <BehaviorTree ID="BackToStart">
    <IfThenElse>
      <SubTree ID="DriveTo" goal_x="{start_x}" goal_y="{start_y}" goal_theta="{start_theta}"/>
      <LogEvent event="returned_to_start" message="back at the start"/>
      <LogEvent level="warn" event="start_not_reached" message="the start pose was not reached"/>
    </IfThenElse>
  </BehaviorTree>
</root>
