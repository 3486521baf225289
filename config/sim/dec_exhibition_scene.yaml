# The simulated exhibition hall: the room comes from the occupancy map, exhibits are panels in it.
# Exhibit positions are in the map frame (m); yaw is the direction the panel's front faces (rad).
map: ../maps/dec_exhibition.yaml
wall_height: 2.6
wall_color: [205, 200, 188]
floor_color: [128, 112, 96]
floor_color_2: [108, 94, 82]
ceiling_color: [236, 236, 232]
exhibits:
  - {name: "Smart farming kiosk", x: 3.0, y: 8.82, yaw: -1.5708, width: 1.4, z_min: 0.8, z_max: 1.9, color: [40, 150, 60]}
  - {name: "Mobile money wall", x: 0.18, y: 5.5, yaw: 0.0, width: 1.2, z_min: 0.9, z_max: 1.8, color: [220, 170, 20]}
  - {name: "Drone delivery model", x: 4.6, y: 6.22, yaw: -1.5708, width: 0.6, z_min: 0.0, z_max: 1.3, color: [30, 90, 200]}
  - {name: "Robotics lab window", x: 6.98, y: 7.0, yaw: 3.1416, width: 1.6, z_min: 0.9, z_max: 2.0, color: [200, 50, 50]}
  - {name: "3-D printing corner", x: 9.9, y: 2.68, yaw: 1.5708, width: 0.6, z_min: 0.0, z_max: 1.4, color: [150, 60, 170]}
