# Environment knowledge base of a second site (DEC format): a small L-shaped gallery,
# config/maps/gallery_l.yaml (tools/make_gallery_map.py). The tour begins and ends at the entrance;
# robot poses are in the map frame with theta in degrees, gesture targets are what the robot points at.
# Run the tour there: ./dec launch tour_sim --set map=config/maps/gallery_l.yaml
#   --set environment=config/tour/gallery_environment.yaml --set scenario=any_map_visitor
tour_specification: [1, 2, 3, 4]
locations:
  1:
    robot_location_description: "Gallery entrance"
    robot_location_pose: {x: 1.0, y: 1.0, theta: 90.0}
    gesture_target: {x: 1.0, y: 2.5, z: 1.2}
    gesture_message_english: "Welcome to the gallery. Our tour starts and ends here at the entrance."
    cultural_knowledge: []
  2:
    robot_location_description: "Kente loom"
    robot_location_pose: {x: 5.7, y: 1.0, theta: 0.0}
    gesture_target: {x: 6.95, y: 1.0, z: 1.3}
    gesture_message_english: "On this wall hangs a kente loom. Weavers pass the shuttle by hand and build the cloth's bright patterns strip by strip."
    cultural_knowledge: ["DeicticShape"]
  3:
    robot_location_description: "Solar lantern"
    robot_location_pose: {x: 5.5, y: 5.2, theta: 90.0}
    gesture_target: {x: 5.5, y: 6.45, z: 1.2}
    gesture_message_english: "This solar lantern charges in the sun by day and lights a family's evening, with no kerosene and no smoke."
    cultural_knowledge: ["DeicticShape"]
  4:
    robot_location_description: "Talking drum"
    robot_location_pose: {x: 5.7, y: 4.0, theta: 180.0}
    gesture_target: {x: 4.5, y: 4.0, z: 0.9}
    gesture_message_english: "On the pedestal stands a talking drum. Squeezing its cords changes the pitch, so a drummer can imitate the tones of speech."
    cultural_knowledge: ["DeicticShape"]
