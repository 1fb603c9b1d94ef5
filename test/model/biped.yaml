# A two-legged test model (the biped of thesis §7.1 uses the same abad-hip-knee leg): Mini Cheetah legs under
# a narrower, lighter trunk.  Used by the tests to show that the model file decides the number of legs.
name: biped_test

lumped:
  mass: 6.0
  inertia_B: [0.05, 0.04, 0.03]
  body_length: 0.12
  body_width: 0.20
  body_height: 0.25

trunk:
  mass: 3.5
  com_B: [0.0, 0.0, 0.05]
  inertia: [[0.03, 0, 0], [0, 0.025, 0], [0, 0, 0.015]]
  size: [0.12, 0.20, 0.25]

leg_geometry:
  abad_link: 0.062
  hip_link: 0.209
  knee_link: 0.195
  knee_y_offset: 0.004
  foot_radius: 0.02
  thigh_radius: 0.022
  shank_radius: 0.012

links:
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

legs:
  - {name: R, hip_B: [0.0, -0.08, -0.12], side: -1}
  - {name: L, hip_B: [0.0,  0.08, -0.12], side:  1}

joints:
  q_min: [-1.0, -3.5, 0.35]
  q_max: [ 1.0,  3.5, 2.8]
  tau_max: [17.0, 17.0, 26.0]
  gear_ratio: [6.0, 6.0, 9.33]
  rotor_inertia: [33.0e-6, 33.0e-6, 63.0e-6]
  damping: [0.01, 0.01, 0.01]
  dry_friction: [0.2, 0.2, 0.2]
  qd_max: [40.0, 40.0, 26.0]

nominal:
  q_stand: [0.0, -0.8, 1.6]
  body_height: 0.45
