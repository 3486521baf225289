# Per-limb joint definitions of the idle animation (DEC / CSSR4Africa values; radians, hands open fraction).
# home: the rest pose; max_range: the largest excursion from home at selected_range = 1;
# soft_limits (optional): [min, max] per joint, inside Pepper's hard limits. The head is never animated.
limbs:
  RArm:
    joints: [RShoulderPitch, RShoulderRoll, RElbowYaw, RElbowRoll, RWristYaw]
    home: [1.7410, -0.09664, 1.6981, 0.09664, -0.05679]
    max_range: [0.15, 0.15, 0.2, 0.35, 0.2]
  LArm:
    joints: [LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll, LWristYaw]
    home: [1.7625, 0.09970, -1.7150, -0.1334, 0.06592]
    max_range: [0.15, 0.15, 0.2, 0.35, 0.2]
  RHand:
    joints: [RHand]
    home: [0.67]
    max_range: [0.3]
    soft_limits: [[0.0, 1.0]]
  LHand:
    joints: [LHand]
    home: [0.67]
    max_range: [0.3]
    soft_limits: [[0.0, 1.0]]
  Leg:
    joints: [HipPitch, HipRoll, KneePitch]
    home: [0.0107, -0.00766, 0.03221]
    max_range: [0.1, 0.1, 0.08]
    soft_limits: [[-1.04, 1.04], [-0.51, 0.51], [-0.51, 0.51]]
  Breath:   # idle: a slow rise and fall of the shoulders and a slight sway of the hip
    joints: [RShoulderPitch, LShoulderPitch, HipPitch]
    home: [1.7410, 1.7625, 0.0107]
    max_range: [0.04, 0.04, 0.02]
# which limbs each behavior_type moves, whether the base turns, and (idle) a breathing period in seconds
# instead of random targets
modes:
  all: {limbs: [RArm, LArm, RHand, LHand, Leg], rotation: true}
  body: {limbs: [RArm, LArm, RHand, LHand, Leg], rotation: false}
  arms: {limbs: [RArm, LArm], rotation: false}
  hands: {limbs: [RHand, LHand], rotation: false}
  rotation: {limbs: [], rotation: true}
  home: {limbs: [RArm, LArm, RHand, LHand, Leg], rotation: false}
  idle: {limbs: [Breath], rotation: false, breathing_period: 4.0}
# eye LED cascade, inner to outer layer
led_layers:
  - [FaceLedRight1, FaceLedLeft1]
  - [FaceLedRight0, FaceLedRight2, FaceLedLeft0, FaceLedLeft2]
  - [FaceLedRight7, FaceLedRight3, FaceLedLeft7, FaceLedLeft3]
  - [FaceLedRight6, FaceLedRight4, FaceLedLeft6, FaceLedLeft4]
  - [FaceLedRight5, FaceLedLeft5]
