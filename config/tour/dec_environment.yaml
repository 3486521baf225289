# Environment knowledge base of the project's own exhibition (DEC format): the tour order and, for each
# location, where the robot stands (map frame, theta in degrees), what it points at and what it says.
# The hall is config/maps/dec_exhibition.yaml; the exhibits match config/sim/dec_exhibition_scene.yaml.
tour_specification: [1, 2, 3, 4, 5, 6]
locations:
  1:
    robot_location_description: "Welcome point"
    robot_location_pose: {x: 1.5, y: 4.5, theta: 0.0}
    gesture_target: {x: 3.0, y: 4.5, z: 1.2}
    gesture_message_english: "This is where our tour begins and ends."
    gesture_message_swahili: "Hapa ndipo ziara yetu inapoanzia na kuishia."
    cultural_knowledge: []
  2:
    robot_location_description: "Smart farming kiosk"
    robot_location_pose: {x: 3.0, y: 7.6, theta: 90.0}
    gesture_target: {x: 3.0, y: 8.82, z: 1.35}
    gesture_message_english: "Over here is the smart farming kiosk. Soil sensors send readings to a farmer's phone, so water and fertiliser go only where the crops need them."
    gesture_message_swahili: "Hapa kuna kioski cha kilimo janja. Vihisi vya udongo hutuma taarifa kwa simu ya mkulima."
    cultural_knowledge: ["DeicticShape"]
  3:
    robot_location_description: "Mobile money wall"
    robot_location_pose: {x: 1.4, y: 5.5, theta: 180.0}
    gesture_target: {x: 0.18, y: 5.5, z: 1.35}
    gesture_message_english: "This wall tells the story of mobile money. A basic phone became a bank account, and millions of people now pay, save and send money with a few key presses."
    gesture_message_swahili: "Ukuta huu unaeleza historia ya pesa kwa simu. Simu ya kawaida ikawa akaunti ya benki."
    cultural_knowledge: ["DeicticShape"]
  4:
    robot_location_description: "Drone delivery model"
    robot_location_pose: {x: 4.6, y: 5.0, theta: 90.0}
    gesture_target: {x: 4.6, y: 6.22, z: 0.9}
    gesture_message_english: "Here is a model of a delivery drone. Drones like it carry blood and medicine to rural clinics in minutes instead of hours."
    cultural_knowledge: ["DeicticShape"]
  5:
    robot_location_description: "Robotics lab window"
    robot_location_pose: {x: 5.8, y: 7.0, theta: 0.0}
    gesture_target: {x: 6.98, y: 7.0, z: 1.45}
    gesture_message_english: "Through this window you can see our robotics lab, where students build and program robots like me."
    cultural_knowledge: ["DeicticShape"]
  6:
    robot_location_description: "3-D printing corner"
    robot_location_pose: {x: 9.9, y: 3.9, theta: 270.0}
    gesture_target: {x: 9.9, y: 2.68, z: 0.9}
    gesture_message_english: "In the printing corner, objects grow layer by layer from a digital design. Engineers use it to make spare parts and prototypes quickly."
    cultural_knowledge: ["DeicticShape"]
