# Test scenario: one visitor 2 m in front of the robot who says a line after 1.5 s.
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 3
room_noise: 0.002
visitors:
  - id: front
    photo: astronaut
    height: 1.7
    arrive_at: 0.0
    position: {x: 3.5, y: 4.5}
    view: front
    says:
      - {at: 1.5, text: "Hello robot, good morning"}
    answers:
      - {when: "tour", text: "Yes please", delay: 0.5}
