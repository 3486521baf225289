description: A visitor who stands in front of the robot, looks at it, and never answers.
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 11
visitors:
  - id: silent
    photo: grace_hopper
    height: 1.62
    arrive_at: 2.0
    position: {x: 3.0, y: 4.6}
    view: front
    leave_at: never
test:
  tour: [1, 2, 4]
  expect:
    status: SUCCESS
    intents: []                 # nothing heard, nothing to classify: asked again, then silence is a yes
    presented: ["Smart farming kiosk", "Drone delivery model"]
    events: [visitor_discovered, tour_finished]
    absent: [visitor_speech, question_answered]
    robot_says: ["did not catch that", "goodbye"]
