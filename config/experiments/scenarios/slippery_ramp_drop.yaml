# Slippery ramp ending in a drop (thesis 6.3.4, Fig. 6-10): flat ground, then a shallow ramp rising 0.12 m
# over 1.2 m (12 steps of 1 cm x 10 cm: boxes cannot tilt, so the ramp is a fine staircase, ~5.7 deg),
# a 0.5 m plateau and a sudden 0.12 m drop back to the ground at x = 3.2 m.  Ramp and plateau have mu 0.3
# (the controller assumes 0.5).  The robot starts at the origin; a 1.5 m/s trot reaches the ramp at speed.
name: slippery_ramp_drop
terrain:
  type: blocks
  blocks:
    - {center_W: [1.550, 0.0, 0.005], size_m: [0.100, 3.0, 0.010]}
    - {center_W: [1.650, 0.0, 0.010], size_m: [0.100, 3.0, 0.020]}
    - {center_W: [1.750, 0.0, 0.015], size_m: [0.100, 3.0, 0.030]}
    - {center_W: [1.850, 0.0, 0.020], size_m: [0.100, 3.0, 0.040]}
    - {center_W: [1.950, 0.0, 0.025], size_m: [0.100, 3.0, 0.050]}
    - {center_W: [2.050, 0.0, 0.030], size_m: [0.100, 3.0, 0.060]}
    - {center_W: [2.150, 0.0, 0.035], size_m: [0.100, 3.0, 0.070]}
    - {center_W: [2.250, 0.0, 0.040], size_m: [0.100, 3.0, 0.080]}
    - {center_W: [2.350, 0.0, 0.045], size_m: [0.100, 3.0, 0.090]}
    - {center_W: [2.450, 0.0, 0.050], size_m: [0.100, 3.0, 0.100]}
    - {center_W: [2.550, 0.0, 0.055], size_m: [0.100, 3.0, 0.110]}
    - {center_W: [2.900, 0.0, 0.060], size_m: [0.600, 3.0, 0.120]}
ground: {mu: 0.6}
patches:
  - {x_m: [1.5, 3.2], y_m: [-1.5, 1.5], mu: 0.3}
# The robot's sensors, white noise per 1 kHz sample of the order of the Mini Cheetah's (a MEMS IMU of
# ~100 ug/sqrt(Hz) and ~0.005 deg/s/sqrt(Hz), 14-bit motor encoders through the gear, velocity by
# differentiation); no biases.  The seed of cheetah-run drives it, so runs over seeds differ (docs/sim.md).
sensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001,
          qd_noise_std_rad_s: 0.02}
