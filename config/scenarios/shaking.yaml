# A kinematic platform under the robot, moving as A sin(2 pi f t) (the ground plane lies under the platform's travel).
name: shaking
terrain: {type: flat}
ground: {mu: 0.6}
platform: {size_m: [1.6, 1.2, 0.1], top_z_m: 0.0, amplitude_m: [0.02, 0.01, 0.01], frequency_hz: 2.0}
# The robot's sensors, white noise per 1 kHz sample of the order of the Mini Cheetah's (a MEMS IMU of
# ~100 ug/sqrt(Hz) and ~0.005 deg/s/sqrt(Hz), 14-bit motor encoders through the gear, velocity by
# differentiation); no biases.  The seed of cheetah-run drives it, so runs over seeds differ (docs/sim.md).
sensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001,
          qd_noise_std_rad_s: 0.02}
