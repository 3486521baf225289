description: >
  The robot-like replay bag (tools/record_robot_bag.py): two visitors in the camera's view, one looking at
  the robot, one with her face turned, each saying one sentence; the robot then drives forward and turns a
  little (odometry drift on, so localization has something to correct).
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 21
room_noise: 0.003
visitors:
  - id: amina
    photo: astronaut
    height: 1.68
    voice: en-us+f3
    arrive_at: 0.0
    position: {x: 3.6, y: 4.9}
    view: front
    says:
      - {at: 2.5, text: "Hello robot, where is the mobile money exhibit?"}
    leave_at: never
  - id: grace
    photo: grace_hopper
    height: 1.62
    voice: en-gb+f2
    arrive_at: 0.0
    position: {x: 4.2, y: 4.0}
    view: side
    says:
      - {at: 7.5, text: "This museum is wonderful, thank you."}
    leave_at: never
