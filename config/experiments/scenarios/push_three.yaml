# Thesis 6.4, Fig. 6-13c: three distinct pushes on the standing robot: from the side, from behind, and on the
# front right hip (a large yaw rotation).  10 N s each, 3 s apart.
name: push_three
terrain: {type: flat}
ground: {mu: 0.6}
disturbances:
  - {time_s: 2.0, type: impulse, impulse_W: [0.0, 10.0, 0.0], point_B: [0.0, 0.0, 0.0]}
  - {time_s: 5.0, type: impulse, impulse_W: [10.0, 0.0, 0.0], point_B: [0.0, 0.0, 0.0]}
  - {time_s: 8.0, type: impulse, impulse_W: [0.0, 10.0, 0.0], point_B: [0.19, -0.049, 0.0]}
# The robot's sensors, white noise per 1 kHz sample of the order of the Mini Cheetah's (a MEMS IMU of
# ~100 ug/sqrt(Hz) and ~0.005 deg/s/sqrt(Hz), 14-bit motor encoders through the gear, velocity by
# differentiation); no biases.  The seed of cheetah-run drives it, so runs over seeds differ (docs/sim.md).
sensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001,
          qd_noise_std_rad_s: 0.02}
