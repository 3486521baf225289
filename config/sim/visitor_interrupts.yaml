description: >
  A visitor accepts the tour, then talks over the robot while it describes the first exhibit ("stop"):
  the robot stops speaking at once (barge-in), hears the whole sentence, ends the tour and says goodbye.
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 23
visitors:
  - id: impatient
    photo: grace_hopper
    height: 1.62
    voice: en-gb+f2
    arrive_at: 2.0
    position: {x: 3.0, y: 4.5}
    view: front
    follow: true
    answers:
      - {when: "tour", text: "Oh, yes please", delay: 1.0}
      # 3 s after the robot began the description: while it still speaks
      - {when: "smart farming", text: "Stop please, I have to go", delay: 3.0, over_robot: true}
    leave_at: never
test:
  tour: [1, 2, 4]
  expect:
    status: SUCCESS
    intents: [AFFIRMATIVE, STOP]
    presented: ["Smart farming kiosk"]
    events: [tour_finished]
    robot_says: ["we will stop here"]
