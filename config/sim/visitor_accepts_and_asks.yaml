description: One visitor accepts the tour, follows the robot and asks a question the knowledge base answers.
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 3
visitors:
  - id: amina
    photo: astronaut
    height: 1.68
    voice: en-us+f3
    arrive_at: 2.0
    position: {x: 3.1, y: 4.4}
    view: front
    follow: true
    follow_distance: 1.3
    answers:
      - {when: "tour", text: "Oh, yes please, I would love a tour", delay: 1.0}
      - {when: "question", text: "Well, how does mobile money work?", delay: 1.2}   # a lead-in word: a late speech onset clips it, not the question
    leave_at: never
# how the scenario runs as a test (tests/test_scenarios.py, make scenarios) and what the TourEvents must show
test:
  tour: [1, 2, 4]
  expect:
    status: SUCCESS
    intents: [AFFIRMATIVE]
    presented: ["Smart farming kiosk", "Drone delivery model"]
    events: [visitor_discovered, visitor_speech, question_answered, tour_finished]
    # asked "Do you have a question?" after the first exhibit, answered from the knowledge base
    answered: ["money"]          # the heard question ("mobile" is sometimes heard "noble"); the answer below
    robot_says: ["mobile money"]
