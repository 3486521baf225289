description: >
  Two visitors: the first accepts the tour, the second joins during the first exhibit, both follow, and
  the second asks the question at the end.
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 17
visitors:
  - id: amina
    photo: astronaut
    height: 1.68
    voice: en-us+f3
    arrive_at: 2.0
    position: {x: 3.1, y: 4.3}
    view: front
    follow: true
    follow_distance: 1.3
    answers:
      - {when: "tour", text: "Oh, yes please", delay: 1.0}
    leave_at: never
  - id: grace
    photo: grace_hopper
    height: 1.62
    voice: en-gb+f2
    arrive_at: 16.0
    position: {x: 3.4, y: 5.2}
    view: front
    follow: true
    follow_distance: 1.6
    answers:
      - {when: "question", text: "Well, how does mobile money work?", delay: 1.2}   # a lead-in word: a late speech onset clips it, not the question
    leave_at: never
test:
  tour: [1, 2, 4]
  expect:
    status: SUCCESS
    intents: [AFFIRMATIVE]
    presented: ["Smart farming kiosk", "Drone delivery model"]
    events: [visitor_discovered, question_answered, tour_finished]
    answered: ["mobile money"]          # the second visitor's question, after an exhibit or at the end
    robot_says: ["mobile money"]
