description: Nobody in the room; only the exhibits and the walls to look at (overt attention scanning tests).
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 4
visitors: []
