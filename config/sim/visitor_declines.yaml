description: A visitor looks at the robot, is offered a tour and declines it.
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 13
visitors:
  - id: busy
    photo: grace_hopper
    height: 1.62
    voice: en-gb+f2
    arrive_at: 2.0
    position: {x: 3.0, y: 4.6}
    view: front
    answers:
      - {when: "tour", text: "No, I do not want a tour", delay: 1.0}   # heard reliably by tiny.en
    leave_at: never
test:
  tour: [1, 2, 4]
  expect:
    status: SUCCESS
    intents: [NEGATIVE]
    presented: []
    events: [visitor_discovered, visitor_speech, tour_finished]
    absent: [exhibit_selected, question_answered]
    robot_says: ["No problem"]
