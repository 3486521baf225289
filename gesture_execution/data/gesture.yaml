# Named gestures (DEC format): for each gesture, the limbs it uses, keyframes per limb (radians, in the
# limb's joint order) and the time of each keyframe (s). Limb joint orders:
#   RArm / LArm: [ShoulderPitch, ShoulderRoll, ElbowYaw, ElbowRoll, WristYaw];  Leg: [HipPitch, HipRoll, KneePitch]
# The arm returns to its rest pose after the last keyframe. Every keyframe must be inside Pepper's limits.
gestures:
  welcome:
    joints: [RArm, LArm, Leg]
    joint_angles:
      RArm: [[1.2, -0.15, 1.5708, 0.3, 1.0472], [1.047197, -0.2618, 1.5708, 0.00873, 1.047198], [1.3, -0.15, 1.5708, 0.3, 0.5]]
      LArm: [[1.2, 0.15, -1.5708, -0.3, -1.0472], [1.047197, 0.2618, -1.5708, -0.00873, -1.047198], [1.3, 0.15, -1.5708, -0.3, -0.5]]
      Leg: [[-0.1, 0.0, 0.0], [-0.5, 0.0, 0.0], [-0.1, 0.0, 0.0]]
    times:
      RArm: [1.0, 2.5, 5.0]
      LArm: [1.0, 2.5, 5.0]
      Leg: [1.0, 2.5, 5.0]
  wave:
    joints: [RArm]
    joint_angles:
      RArm:
        - [0.0414, -0.77252, 1.48997, 0.5236, 0.0]
        - [0.0414, -0.77252, 1.48997, 1.308996, 0.0]
        - [0.0414, -0.77252, 1.48997, 0.5236, 0.0]
        - [0.0414, -0.77252, 1.48997, 1.308996, 0.0]
        - [0.0414, -0.77252, 1.48997, 0.5236, 0.0]
        - [0.0414, -0.77252, 1.48997, 1.308996, 0.0]
        - [0.0414, -0.77252, 1.48997, 0.5236, 0.0]
        - [0.0414, -0.77252, 1.48997, 1.308996, 0.0]
        - [0.0414, -0.77252, 1.48997, 0.5236, 0.0]
    times:
      RArm: [1.0, 2.5, 3.2, 3.9, 4.6, 5.3, 6.0, 6.7, 8.2]
  shake:
    # the DEC file had RShoulderRoll +0.1 here, outside the right arm's limits; -0.02 keeps the pose
    joints: [RArm]
    joint_angles:
      RArm: [[0.6, -0.1, 1.0, 0.6, 1.0], [0.183, -0.02, -0.082, 0.5, 1.634], [0.25, -0.02, -0.082, 0.45, 1.634], [0.9, -0.1, 1.2, 0.5, 0.5]]
    times:
      RArm: [1.0, 3.5, 8.5, 11.0]
  goodbye:
    joints: [RArm]
    joint_angles:
      RArm: [[-0.6, -0.35, 1.4, 0.6, 0.0], [-0.6, -0.6, 1.4, 1.2, 0.0], [-0.6, -0.35, 1.4, 0.6, 0.0], [-0.6, -0.6, 1.4, 1.2, 0.0]]
    times:
      RArm: [1.2, 2.0, 2.8, 3.6]
  follow_me:
    # "follow me": the left arm sweeps from the front out to the side the robot will go
    joints: [LArm]
    joint_angles:
      LArm: [[0.3, 0.1, -1.5708, -0.1, -1.0], [0.3, 0.9, -1.5708, -0.1, -1.0], [0.4, 1.2, -1.5708, -0.3, -1.0]]
    times:
      LArm: [1.0, 2.2, 3.2]
  thinking:
    joints: [RArm]
    joint_angles:
      RArm: [[0.3, -0.2, 1.8, 1.4, 0.8], [0.25, -0.15, 1.8, 1.5, 0.8]]
    times:
      RArm: [1.5, 3.5]
  both_hands_up:
    # CSSR4Africa symbolic_shape_respect "BOTH_HANDS_UP"
    joints: [RArm, LArm]
    joint_angles:
      RArm: [[-0.9, -0.2, 1.5, 0.3, 0.0], [-1.0, -0.2, 1.5, 0.3, 0.0]]
      LArm: [[-0.9, 0.2, -1.5, -0.3, 0.0], [-1.0, 0.2, -1.5, -0.3, 0.0]]
    times:
      RArm: [1.5, 3.0]
      LArm: [1.5, 3.0]
