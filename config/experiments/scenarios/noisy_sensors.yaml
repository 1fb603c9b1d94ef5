# Flat ground with sensor noise and IMU biases of the order of a MEMS IMU and the Mini Cheetah encoders,
# for the estimator-error experiment (per 1 kHz sample).
name: noisy_sensors
terrain: {type: flat}
ground: {mu: 0.6}
sensors:
  accel_bias_B: [0.05, -0.03, 0.02]
  accel_noise_std: 0.1
  gyro_bias_B: [0.002, -0.001, 0.001]
  gyro_noise_std: 0.005
  quat_noise_std_rad: 0.002
  q_noise_std_rad: 0.0005
  qd_noise_std_rad_s: 0.05
