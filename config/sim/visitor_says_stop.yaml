description: >
  A visitor accepts the tour, then asks the robot to stop right after the first exhibit: the robot should
  stop the tour there and say goodbye.
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 19
visitors:
  - id: hurried
    photo: grace_hopper
    height: 1.62
    voice: en-gb+f2
    arrive_at: 2.0
    position: {x: 3.0, y: 4.5}
    view: front
    follow: true
    answers:
      - {when: "tour", text: "Oh, yes please", delay: 1.0}
      - {when: "smart farming", text: "Stop please, I have to go", delay: 0.4}
    leave_at: never
test:
  tour: [1, 2, 4]
  expect:
    status: SUCCESS
    intents: [AFFIRMATIVE, STOP]
    presented: ["Smart farming kiosk"]
    events: [tour_finished]
    robot_says: ["we will stop here"]
