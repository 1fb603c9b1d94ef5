# Flat ground with boxes to step on or over (heights 3-6 cm).
name: blocks
terrain:
  type: blocks
  blocks:
    - {center_W: [0.60, 0.00, 0.015], size_m: [0.20, 0.40, 0.03]}
    - {center_W: [1.00, 0.15, 0.025], size_m: [0.25, 0.25, 0.05], yaw_deg: 20}
    - {center_W: [1.40, -0.10, 0.030], size_m: [0.30, 0.30, 0.06], yaw_deg: -15}
ground: {mu: 0.6}
# The robot's sensors, white noise per 1 kHz sample of the order of the Mini Cheetah's (a MEMS IMU of
# ~100 ug/sqrt(Hz) and ~0.005 deg/s/sqrt(Hz), 14-bit motor encoders through the gear, velocity by
# differentiation); no biases.  The seed of cheetah-run drives it, so runs over seeds differ (docs/sim.md).
sensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001,
          qd_noise_std_rad_s: 0.02}
