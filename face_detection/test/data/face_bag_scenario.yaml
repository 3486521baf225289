# The simulator scenario of the committed face bag (tools/record_face_bag.py, scenario time 2-8 s): a visitor
# facing the robot and looking at it, one with her head turned away, and one who looks at the robot, then
# turns and walks away.
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 11
room_noise: 0.0
visitors:
  - id: amina
    photo: astronaut
    height: 1.68
    arrive_at: 0.0
    position: {x: 3.6, y: 4.6}
    view: front
    leave_at: never
  - id: grace
    photo: grace_hopper
    height: 1.62
    arrive_at: 0.0
    position: {x: 3.9, y: 3.8}
    view: side
    leave_at: never
  - id: leaver
    photo: astronaut
    height: 1.75
    arrive_at: 0.0
    position: {x: 3.4, y: 5.3}
    view: front
    leave_at: 4.5
    walk_speed: 0.8
    exit: {x: 7.5, y: 6.5}
