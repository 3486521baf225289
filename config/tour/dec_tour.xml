<?xml version="1.0"?>
<!-- The museum tour (make tour), in DEC's shape (BehaviorTree.CPP v4, DEC node IDs; open in Groot2 to edit).
     Animate while waiting for a visitor, engage them (seek mutual gaze, welcome gesture and greeting), offer
     a tour and route on the intent of the answer (speech_event hears it, conversation_manager classifies
     it; silence, after asking once more, counts as a yes). Then walk the visitor to each exhibit of the
     environment knowledge base ("please follow me"; overt attention off while driving, two tries; an
     exhibit the robot cannot reach is skipped with a warning), point at it while describing it, listen 3 s
     (a "stop" ends the tour there, a question is answered from the knowledge base), ask whether they have
     a question before the next exhibit, and check that the visitor is still there (turn round; if not:
     visitor_lost, one re-engagement try, then the tour ends). At the end: the last exhibit's words, one
     more question, the goodbye, and back to the start. A visitor who declined gets DEC's short decline and
     a bow; one who stopped the tour or left gets a short goodbye, then the robot goes back to the start.
     tour_outcome: completed, declined, stopped or visitor_gone. Phrases come from the culture knowledge
     base ({phrase_greeting}, {utility_phrase_1}, ...), exhibits and the start pose from the environment
     knowledge base (theta converted to radians when it is loaded); the node library's ports are in
     dec_tour_nodes.xml. -->
<root BTCPP_format="4" main_tree_to_execute="DecTour">
  <include path="dec_tour_nodes.xml"/>
  <BehaviorTree ID="DecTour">
    <Sequence name="Tour">
      <LogEvent event="tour_started" message="waiting for a visitor"/>
      <Script code="tour_outcome := 'declined'; tour_intent := ''; question_intent := ''; at_exhibit := 'no'"/>
      <SetOvertAttention enabled="true"/>
      <SetOvertAttentionMode mode="scanning"/>
      <SubTree ID="DetectVisitor" _autoremap="true"/>
      <SubTree ID="EngageVisitor" _autoremap="true"/>
      <IfThenElse name="TourOrDecline">
        <SubTree ID="QueryVisitorResponse" _autoremap="true"/>
        <Sequence>
          <Script code="tour_outcome := 'completed'"/>
          <ForceSuccess>
            <TTS text="{phrase_tour_start}"/>
          </ForceSuccess>
          <SubTree ID="VisitExhibits" _autoremap="true"/>
        </Sequence>
        <Script code="tour_outcome := 'declined'"/>
      </IfThenElse>
      <SubTree ID="EndTour" _autoremap="true"/>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="DetectVisitor">
    <Parallel name="AnimateUntilVisitor" success_count="1" failure_count="1">
      <Action ID="AnimateBehavior" behavior_type="All" selected_range="0.5" duration_seconds="0"/>
      <Condition ID="IsVisitorDiscovered" timeout="300"/>
    </Parallel>
  </BehaviorTree>

  <!-- seek the visitor's gaze (not finding it does not stop the greeting), greet, offer the tour -->
  <BehaviorTree ID="EngageVisitor">
    <Sequence>
      <ForceSuccess>
        <StopAnimateBehavior/>
      </ForceSuccess>
      <SetOvertAttentionMode mode="seeking"/>
      <ForceSuccess>
        <RetryUntilSuccessful num_attempts="2">
          <IsMutualGazeDiscovered timeout="5.0" min_duration="0.3"/>
        </RetryUntilSuccessful>
      </ForceSuccess>
      <SetOvertAttentionMode mode="social"/>
      <Parallel name="Greet" success_count="-1" failure_count="1">
        <ForceSuccess>
          <Gesture gesture_type="welcome" gesture_duration="3000"/>
        </ForceSuccess>
        <SpeechWithFeedback say="{phrase_greeting}"/>
      </Parallel>
      <TTS text="{phrase_offer_tour}"/>
    </Sequence>
  </BehaviorTree>

  <!-- the answer to the offer: heard once, or after "I did not catch that" and the offer again; its intent
       from conversation_manager (DEC's yes words where that is not available). Succeeds unless the intent is
       NEGATIVE or STOP: silence takes the tour -->
  <BehaviorTree ID="QueryVisitorResponse">
    <Sequence>
      <Script code="visitor_response := ''; tour_intent := ''"/>
      <ForceSuccess>
        <SetSpeechListening enabled="true"/>
      </ForceSuccess>
      <ForceSuccess>
        <Fallback name="HearTheAnswer">
          <GetVisitorResponse timeout="10.0" visitor_response="{visitor_response}"/>
          <Sequence name="AskAgain">
            <TTS text="{utility_phrase_6}"/>
            <TTS text="{phrase_offer_tour}"/>
            <GetVisitorResponse timeout="10.0" visitor_response="{visitor_response}"/>
          </Sequence>
        </Fallback>
      </ForceSuccess>
      <ForceSuccess>
        <Sequence name="Classify">
          <ScriptCondition code="visitor_response != ''"/>
          <Fallback>
            <ConversationManager prompt="{visitor_response}" response="{tour_reply}" intent="{tour_intent}"/>
            <Sequence name="YesWords">
              <IsVisitorResponseYes visitor_response="{visitor_response}"/>
              <Script code="tour_intent := 'AFFIRMATIVE'"/>
            </Sequence>
            <Script code="tour_intent := 'NEGATIVE'"/>
          </Fallback>
          <LogEvent event="visitor_intent" message="{tour_intent}"/>
        </Sequence>
      </ForceSuccess>
      <ScriptCondition code="tour_intent != 'NEGATIVE' &amp;&amp; tour_intent != 'STOP'"/>
    </Sequence>
  </BehaviorTree>

  <!-- each exhibit of the tour specification, in order; the loop ends when the list is empty, the visitor
       said stop or the visitor has gone -->
  <BehaviorTree ID="VisitExhibits">
    <Sequence>
      <RetrieveListOfExhibits exhibit_list="{exhibit_queue}"/>
      <ForceSuccess>
        <KeepRunningUntilFailure>
          <Sequence name="VisitOne">
            <IsListWithExhibit exhibit_list="{exhibit_queue}"/>
            <SelectExhibit exhibit_list="{exhibit_queue}" language="{language}"/>
            <PopExhibitFromList exhibit_list="{exhibit_queue}" remaining_count="{remaining}"/>
            <Script code="at_exhibit := 'no'"/>
            <ForceSuccess>
              <TTS text="{utility_phrase_1}"/>
            </ForceSuccess>
            <IfThenElse>
              <SubTree ID="DriveTo" goal_x="{exhibit_goal_x}" goal_y="{exhibit_goal_y}"
                       goal_theta="{exhibit_goal_theta}"/>
              <SubTree ID="PresentExhibit" _autoremap="true"/>
              <LogEvent level="warn" event="exhibit_skipped" message="{exhibit_name}"/>
            </IfThenElse>
            <!-- before the next exhibit: is the visitor still with us? (after a skipped exhibit the robot is
                 not where the visitor expects it: the check waits for the next presentation) -->
            <IfThenElse>
              <ScriptCondition code="remaining > 0 &amp;&amp; at_exhibit == 'yes'"/>
              <SubTree ID="KeepVisitor" _autoremap="true"/>
              <AlwaysSuccess/>
            </IfThenElse>
          </Sequence>
        </KeepRunningUntilFailure>
      </ForceSuccess>
    </Sequence>
  </BehaviorTree>

  <!-- at the exhibit: point at it while describing it (a description that fails, reported as a TourEvent,
       does not end the tour), listen 3 s, then (more exhibits to come, nothing heard yet) ask for a
       question. Fails when the visitor says stop -->
  <BehaviorTree ID="PresentExhibit">
    <Sequence>
      <LogEvent event="exhibit_reached" message="{exhibit_name}"/>
      <Script code="at_exhibit := 'yes'"/>
      <ForceSuccess>
        <Delay delay_msec="500">
          <TTS text="{utility_phrase_2}"/>
        </Delay>
      </ForceSuccess>
      <SetOvertAttentionMode mode="location" location_x="{exhibit_location_x}"
                             location_y="{exhibit_location_y}" location_z="{exhibit_location_z}"/>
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
      <SubTree ID="AnswerQuestion" ask="" listen="3" _autoremap="true"/>
      <IfThenElse>
        <ScriptCondition code="remaining > 0 &amp;&amp; question_intent == ''"/>
        <SubTree ID="AnswerQuestion" ask="{utility_phrase_5}" listen="6" _autoremap="true"/>
        <AlwaysSuccess/>
      </IfThenElse>
    </Sequence>
  </BehaviorTree>

  <!-- say ask (unless empty), listen up to listen s and classify what was heard (conversation_manager):
       STOP fails this subtree (tour_outcome stopped); a bare yes gets "please, go ahead" and one more
       listen; a question (any intent but AFFIRMATIVE / NEGATIVE) is answered from the knowledge base
       (question_answered); a no or silence lets the tour go on. question_intent: '' when nothing was heard -->
  <BehaviorTree ID="AnswerQuestion">
    <Sequence>
      <Script code="question := ''; question_intent := ''"/>
      <ForceSuccess>
        <Sequence name="Hear">
          <IfThenElse>
            <ScriptCondition code="ask != ''"/>
            <TTS text="{ask}"/>
            <AlwaysSuccess/>
          </IfThenElse>
          <GetVisitorResponse timeout="{listen}" visitor_response="{question}"/>
          <ConversationManager prompt="{question}" response="{answer}" intent="{question_intent}"/>
          <IfThenElse>
            <ScriptCondition code="question_intent == 'AFFIRMATIVE' &amp;&amp; ask != ''"/>
            <Sequence name="GoAhead">
              <TTS text="{phrase_go_ahead}"/>
              <GetVisitorResponse timeout="8.0" visitor_response="{question}"/>
              <ConversationManager prompt="{question}" response="{answer}" intent="{question_intent}"/>
            </Sequence>
            <AlwaysSuccess/>
          </IfThenElse>
        </Sequence>
      </ForceSuccess>
      <IfThenElse>
        <ScriptCondition code="question_intent == 'STOP'"/>
        <Sequence name="VisitorSaysStop">
          <LogEvent event="visitor_intent" message="{question_intent}"/>
          <Script code="tour_outcome := 'stopped'"/>
          <AlwaysFailure/>
        </Sequence>
        <ForceSuccess>
          <Sequence name="Answer">
            <ScriptCondition code="question_intent != '' &amp;&amp; question_intent != 'AFFIRMATIVE' &amp;&amp; question_intent != 'NEGATIVE'"/>
            <LogEvent event="question_answered" message="{question}"/>
            <TTS text="{answer}"/>
          </Sequence>
        </ForceSuccess>
      </IfThenElse>
    </Sequence>
  </BehaviorTree>

  <!-- (at an exhibit) the engaged visitor must still be seen. A visitor who follows stands behind the robot,
       so it first turns round on the spot (attention stays social). Then a face within the last second,
       waiting up to 4 s; if not: visitor_lost, one re-engagement try (seek, ask, wait for mutual gaze), and
       the subtree fails when the visitor does not come back (tour_outcome visitor_gone) -->
  <BehaviorTree ID="KeepVisitor">
    <Sequence>
      <ForceSuccess>
        <Sequence name="TurnToVisitor">
          <Script code="facing_back := exhibit_goal_theta + 3.14159"/>
          <Navigate goal_x="{exhibit_goal_x}" goal_y="{exhibit_goal_y}" goal_theta="{facing_back}"/>
        </Sequence>
      </ForceSuccess>
      <Fallback>
        <IsVisitorPresent timeout="4" max_age="1.0"/>
        <Sequence name="Reengage">
          <LogEvent level="warn" event="visitor_lost" message="the visitor is no longer seen"/>
          <SetOvertAttentionMode mode="seeking"/>
          <LogEvent event="visitor_reengagement" message="seeking the visitor"/>
          <ForceSuccess>
            <TTS text="{phrase_still_there}"/>
          </ForceSuccess>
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

  <!-- a completed tour: the last exhibit's words, one more question, the goodbye, back to the start.
       Declined: DEC's decline and a bow. Stopped or left: a short goodbye, then back to the start -->
  <BehaviorTree ID="EndTour">
    <Sequence>
      <Switch3 variable="{tour_outcome}" case_1="completed" case_2="declined" case_3="stopped">
        <Sequence name="EndOfTour">
          <ForceSuccess>
            <TTS text="{utility_phrase_4}"/>
          </ForceSuccess>
          <ForceSuccess>
            <SubTree ID="AnswerQuestion" ask="{phrase_last_question}" listen="10" _autoremap="true"/>
          </ForceSuccess>
          <SubTree ID="SayGoodbye" goodbye_text="{phrase_goodbye}"/>
          <SubTree ID="BackToStart" _autoremap="true"/>
        </Sequence>
        <Sequence name="Declined">
          <TTS text="{phrase_decline}"/>
          <ForceSuccess>
            <Gesture gesture_type="bow" bow_nod_angle="15" gesture_duration="2000"/>
          </ForceSuccess>
        </Sequence>
        <Sequence name="StoppedByTheVisitor">
          <SubTree ID="SayGoodbye" goodbye_text="{phrase_stopped}"/>
          <SubTree ID="BackToStart" _autoremap="true"/>
        </Sequence>
        <Sequence name="VisitorGone">
          <SubTree ID="SayGoodbye" goodbye_text="{phrase_visitor_gone}"/>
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

  <!-- back to the start (the tour has ended), attention off while driving -->
  <BehaviorTree ID="BackToStart">
    <IfThenElse>
      <SubTree ID="DriveTo" goal_x="{start_x}" goal_y="{start_y}" goal_theta="{start_theta}"/>
      <LogEvent event="returned_to_start" message="back at the start"/>
      <LogEvent level="warn" event="start_not_reached" message="the start pose was not reached"/>
    </IfThenElse>
  </BehaviorTree>
</root>
