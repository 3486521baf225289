description: >
  Two visitors in the camera's view at different distances: one there from the start, the second
  arriving after a second (person_detection's recorded bag: tools/record_sim_bag.py).
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 11
visitors:
  - id: amina
    photo: astronaut
    height: 1.68
    arrive_at: 0.0
    position: {x: 3.4, y: 4.95}
    view: front
    leave_at: never
  - id: grace
    photo: grace_hopper
    height: 1.62
    arrive_at: 1.2
    position: {x: 4.6, y: 3.9}
    view: side
    leave_at: never
