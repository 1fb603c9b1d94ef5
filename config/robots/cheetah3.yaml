# MIT Cheetah 3.
# Sources:
#  - lumped control model: Bledt 2020 thesis, Table 2.1 (45 kg; I = 0.35, 2.1, 2.1 kg m^2; 0.600 x 0.256 x
#    0.200 m body; l1 = l2 = 0.34 m);
#  - abad offset, link lengths and gear ratios: the published Cheetah 3 model of the open MIT Cheetah-Software
#    release (Cheetah3.h) and Bledt et al., "MIT Cheetah 3", IROS 2018 (230 N m peak joint torque).
#  - per-link masses and inertias: not published per link; estimated here as uniform rods/boxes such that the
#    robot totals 45 kg with most mass in the trunk (the motors sit at the hip, thesis §2.1.1).
name: cheetah3

lumped:
  mass: 45.0
  inertia_B: [0.35, 2.1, 2.1]
  body_length: 0.600
  body_width: 0.256
  body_height: 0.200

trunk:
  mass: 36.2
  com_B: [0.0, 0.0, 0.0]
  inertia: [[0.33, 0, 0], [0, 1.65, 0], [0, 0, 1.7]]
  size: [0.60, 0.256, 0.20]

leg_geometry:
  abad_link: 0.045
  hip_link: 0.342
  knee_link: 0.345
  knee_y_offset: 0.0
  foot_radius: 0.03
  thigh_radius: 0.035         # collision capsules around thigh and shank [m]
  shank_radius: 0.02

links:
  abad:
    mass: 1.3
    com: [0.0, 0.03, 0.0]
    inertia: [[2.0e-3, 0, 0], [0, 2.0e-3, 0], [0, 0, 2.0e-3]]
  thigh:
    mass: 0.6
    com: [0.0, 0.0, -0.12]
    inertia: [[6.0e-3, 0, 0], [0, 6.0e-3, 0], [0, 0, 4.0e-4]]
  shank:
    mass: 0.3
    com: [0.0, 0.0, -0.17]
    inertia: [[3.0e-3, 0, 0], [0, 3.0e-3, 0], [0, 0, 1.0e-4]]

legs:
  - {name: FR, hip_B: [ 0.30, -0.128, 0.0], side: -1}
  - {name: FL, hip_B: [ 0.30,  0.128, 0.0], side:  1}
  - {name: BR, hip_B: [-0.30, -0.128, 0.0], side: -1}
  - {name: BL, hip_B: [-0.30,  0.128, 0.0], side:  1}

joints:
  q_min: [-1.0, -3.0, 0.35]
  q_max: [ 1.0,  3.0, 2.8]
  tau_max: [230.0, 230.0, 230.0]
  gear_ratio: [7.67, 7.67, 10.6]
  rotor_inertia: [3.0e-4, 3.0e-4, 3.0e-4]
  damping: [0.1, 0.1, 0.1]
  dry_friction: [1.0, 1.0, 1.0]
  qd_max: [30.0, 30.0, 30.0]

nominal:
  q_stand: [0.0, -0.8, 1.6]
  body_height: 0.48
