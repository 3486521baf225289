# The default simulated visitors for make tour: one engaged visitor who follows the tour and answers,
# a second who arrives later, glances at an exhibit and leaves.
description: A visitor arrives, accepts the tour, follows the robot and asks a question.
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 7
room_noise: 0.003            # RMS of the microphone noise (full scale 1.0)
visitors:
  - id: amina
    photo: astronaut
    height: 1.68
    voice: en-us+f3
    arrive_at: 4.0           # seconds after the bridge becomes active
    position: {x: 3.1, y: 4.4}
    view: front              # front: faces the robot and looks at it; side: face turned; back: walks away
    follow: true
    follow_distance: 1.3
    says:
      - {at: 6.0, text: "Hello there"}
    answers:
      - {when: "tour", text: "Yes please, I would love a tour", delay: 1.0}
      - {when: "question", text: "How does mobile money work?", delay: 1.2}
      - {when: "anything else", text: "No thank you", delay: 1.0}
    leave_at: never
  - id: grace
    photo: grace_hopper
    height: 1.62
    voice: en-gb+f2
    arrive_at: 20.0
    position: {x: 5.5, y: 2.0}
    view: side
    leave_at: 70.0
    exit: {x: 6.5, y: 0.6}
