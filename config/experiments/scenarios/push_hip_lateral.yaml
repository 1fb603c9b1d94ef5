# Thesis 6.3.3: a 13.5 N s lateral impulse at the front right hip of the standing robot (from its right side,
# towards +y), at t = 2 s.  Mini Cheetah hip FR: body point [0.19, -0.049, 0].
name: push_hip_lateral
terrain: {type: flat}
ground: {mu: 0.6}
disturbances:
  - {time_s: 2.0, type: impulse, impulse_W: [0.0, 13.5, 0.0], point_B: [0.19, -0.049, 0.0]}
# The robot's sensors, white noise per 1 kHz sample of the order of the Mini Cheetah's (a MEMS IMU of
# ~100 ug/sqrt(Hz) and ~0.005 deg/s/sqrt(Hz), 14-bit motor encoders through the gear, velocity by
# differentiation); no biases.  The seed of cheetah-run drives it, so runs over seeds differ (docs/sim.md).
sensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001,
          qd_noise_std_rad_s: 0.02}
