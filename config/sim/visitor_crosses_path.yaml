description: >
  Navigation: a visitor waits beside the straight path from the start to the east doorway and, once the
  robot comes within 3 m, walks across it at a slow pace; the robot must slow or stop, never touch them,
  and go on to its goal (pepper_navmap's simulator test).
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 6
visitors:
  - id: crosser
    photo: grace_hopper
    height: 1.65
    arrive_at: 0.0
    position: {x: 4.0, y: 2.2}
    view: side
    walk_speed: 0.6
    moves:
      - {at: 0.0, robot_within: 3.0, walk_to: {x: 4.0, y: 6.0}}
