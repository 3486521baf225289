description: >
  A visitor accepts the tour and follows, then turns away during the first exhibit and leaves the hall:
  the robot should notice, try once to win them back, and end the tour politely.
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 5
visitors:
  - id: leaver
    photo: astronaut
    height: 1.70
    arrive_at: 2.0
    position: {x: 3.0, y: 4.4}
    view: front
    follow: true
    answers:
      - {when: "tour", text: "Oh sure, yes please", delay: 0.8}
    leave_after: {when: "smart farming", delay: 1.0}    # turns away once the first exhibit has been described
    exit: {x: 6.5, y: 0.6}
test:
  tour: [1, 2, 4]
  expect:
    status: SUCCESS
    intents: [AFFIRMATIVE]
    presented: {max: 1}                 # the tour stops once the visitor has gone
    events: [visitor_lost, visitor_reengagement, tour_finished]
    robot_says: ["are you still with me", "you had to go"]
