# MIT Mini Cheetah.
# Sources:
#  - lumped control model (mass, body inertia, body dimensions, link lengths): Bledt 2020 thesis, Table 2.2;
#  - per-link masses, centres of mass, inertias, abad/hip offsets, rotor inertias, gear ratios, damping and
#    friction: the published Mini Cheetah model of the open MIT Cheetah-Software release (MiniCheetah.h) and
#    Katz 2018 (S.M. thesis, the actuator), which give 17 / 17 / 26 N m joint torque (gear 6 / 6 / 9.33).
# Frames: body frame x forward, y left, z up, origin at the trunk's geometric centre.
# Link inertias are given for the LEFT legs in each link's own frame (origin at its joint); the loader mirrors
# y for the right legs (side = -1).  Units SI.
name: mini_cheetah
actuators: ../actuators/mini_cheetah.yaml   # motor-controller settings and mounting (CAN host side, leg boards)

lumped:                       # the controller's single-rigid-body model (thesis Table 2.2)
  mass: 9.0                   # [kg]
  inertia_B: [0.07, 0.26, 0.242]   # Ixx Iyy Izz [kg m^2]
  body_length: 0.380          # [m]
  body_width: 0.203           # [m]
  body_height: 0.102          # [m]

trunk:                        # the multibody simulator's trunk link
  mass: 3.3
  com_B: [0.0, 0.0, 0.0]
  inertia: [[0.011253, 0, 0], [0, 0.036203, 0], [0, 0, 0.042673]]
  size: [0.38, 0.098, 0.10]   # box for collisions [m]

leg_geometry:
  abad_link: 0.062            # hip joint offset along y from the abad axis (times side) [m]
  hip_link: 0.209             # thigh length l1 [m]
  knee_link: 0.195            # shank length l2 to the foot centre [m]
  knee_y_offset: 0.004        # shank offset along y (times side) [m]
  foot_radius: 0.02           # [m]
  thigh_radius: 0.022         # collision capsule around the thigh, hip to knee [m]
  shank_radius: 0.012         # collision capsule around the shank, knee to two foot radii above the foot [m]

links:                        # left-leg values; com and inertia in the link frame at its joint
  abad:
    mass: 0.54
    com: [0.0, 0.036, 0.0]
    inertia: [[381.0e-6, 58.0e-6, 0.45e-6], [58.0e-6, 560.0e-6, 0.95e-6], [0.45e-6, 0.95e-6, 444.0e-6]]
  thigh:
    mass: 0.634
    com: [0.0, 0.016, -0.02]
    inertia: [[1983.0e-6, 245.0e-6, 13.0e-6], [245.0e-6, 2103.0e-6, 1.5e-6], [13.0e-6, 1.5e-6, 408.0e-6]]
  shank:
    mass: 0.064
    com: [0.0, 0.0, -0.061]
    inertia: [[6.0e-6, 0, 0], [0, 248.0e-6, 0], [0, 0, 6.0e-6]]

legs:                         # thesis order FR, FL, BR, BL; hip = abad joint location in the body frame
  - {name: FR, hip_B: [ 0.19, -0.049, 0.0], side: -1}
  - {name: FL, hip_B: [ 0.19,  0.049, 0.0], side:  1}
  - {name: BR, hip_B: [-0.19, -0.049, 0.0], side: -1}
  - {name: BL, hip_B: [-0.19,  0.049, 0.0], side:  1}

joints:                       # abad, hip, knee
  q_min: [-1.0, -3.5, 0.35]                # [rad] (right legs mirror the abad range)
  q_max: [ 1.0,  3.5, 2.8]                 # [rad]
  tau_max: [17.0, 17.0, 26.0]              # joint-side torque limit [N m]
  gear_ratio: [6.0, 6.0, 9.33]
  rotor_inertia: [33.0e-6, 33.0e-6, 63.0e-6]   # rotor inertia about its axis, motor side [kg m^2]
  damping: [0.01, 0.01, 0.01]              # viscous joint damping [N m s/rad]
  dry_friction: [0.2, 0.2, 0.2]            # Coulomb friction [N m]
  qd_max: [40.0, 40.0, 26.0]               # joint speed limit [rad/s] (motor 240 rad/s / gear)

nominal:
  q_stand: [0.0, -0.8, 1.6]                # standing joint angles, left-leg sign convention [rad]
  body_height: 0.29                        # standing CoM height [m]
