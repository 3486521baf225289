description: One visitor standing still to the robot's front right, looking at it (overt attention tests and benchmarks).
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 3
visitors:
  - id: offcentre
    photo: astronaut
    height: 1.68
    arrive_at: 0.0
    position: {x: 3.0, y: 3.9}
    view: front
    leave_at: never
