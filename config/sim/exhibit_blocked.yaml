description: >
  A barrier the robot's map does not have closes the door to the east room, so the 3-D printing corner
  cannot be reached: the robot should give that exhibit up, say so, and go on with the tour.
scene: dec_exhibition_scene.yaml
robot_start: {x: 1.5, y: 4.5, theta: 0.0}
seed: 23
obstacles:
  - {x_min: 6.8, y_min: 3.0, x_max: 7.4, y_max: 5.2}   # the doorway in the wall at x = 7 m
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
      - {when: "tour", text: "Oh, yes please", delay: 1.0}
    leave_at: never
test:
  tour: [1, 2, 6, 4]
  requires: [navigation]
  expect:
    status: SUCCESS
    intents: [AFFIRMATIVE]
    presented: ["Smart farming kiosk", "Drone delivery model"]
    events: [navigation_failed, tour_finished]
