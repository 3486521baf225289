# One visitor for a tour on any map: the positions are relative to the robot's start pose (x ahead of the
# robot, y to its left), which comes with the environment knowledge base, so the scenario needs no map
# coordinates. The simulator refuses it, naming the visitor, where a point falls in a wall.
description: >
  One visitor, 1.6 m in front of the robot at the start, accepts the tour, follows it, asks a question and
  walks off once the robot has said goodbye.
relative_to: start
seed: 5
visitors:
  - id: amina
    photo: astronaut
    height: 1.68
    voice: en-us+f3
    arrive_at: 2.0
    position: {x: 1.6, y: 0.0}
    view: front
    follow: true
    follow_distance: 1.3
    answers:
      - {when: "tour", text: "Oh, yes please.", delay: 1.0}   # a lead-in word: a late speech onset clips it, not the yes
      - {when: "question", text: "Well, how does the talking drum change its pitch?", delay: 1.2}
    leave_at: never
    # once the robot has said goodbye the visitor walks off (out of the robot's way back to the start) and
    # is gone at the exit, behind the start
    leave_after: {when: "goodbye", delay: 1.0}
    exit: {x: -0.5, y: -0.4}
# the tour on the L-shaped gallery (tests/test_scenarios.py, make scenarios): its map and knowledge base
# reach every node through the tour_sim profile's arguments
test:
  tour: [1, 2, 3]
  arguments:
    map: maps/gallery_l.yaml
    environment: tour/gallery_environment.yaml
  requires: [navigation]
  expect:
    status: SUCCESS
    intents: [AFFIRMATIVE]
    presented: ["Kente loom", "Solar lantern"]
    events: [visitor_discovered, tour_finished]
