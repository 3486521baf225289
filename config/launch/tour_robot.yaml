description: >
  The museum tour on a real Pepper: the same modules as tour_sim with the NAOqi bridge's naoqi backend
  (robot_ip, port, user and password from the bridge's parameters; see the README).
include: [tour_sim]
