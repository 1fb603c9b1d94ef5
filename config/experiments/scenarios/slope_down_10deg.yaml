# config/scenarios/slope.yaml (a 10 deg plane through the origin rising along +x) with the robot facing -x
# (initial yaw 180 deg): a forward trot walks down the slope.
name: slope_down_10deg
terrain: {type: slope, slope_deg: 10.0}
ground: {mu: 0.6}
initial: {yaw_deg: 180.0}
# The robot's sensors, white noise per 1 kHz sample of the order of the Mini Cheetah's (a MEMS IMU of
# ~100 ug/sqrt(Hz) and ~0.005 deg/s/sqrt(Hz), 14-bit motor encoders through the gear, velocity by
# differentiation); no biases.  The seed of cheetah-run drives it, so runs over seeds differ (docs/sim.md).
sensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001,
          qd_noise_std_rad_s: 0.02}
