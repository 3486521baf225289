description: A visitor accepts the tour, follows for a while, then turns away and leaves mid-tour.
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
      - {when: "tour", text: "Sure", delay: 0.8}
    moves:
      - {at: 45.0, view: side}
    leave_at: 50.0
    exit: {x: 0.6, y: 8.4}
