# config/scenarios/stairs.yaml (5 steps of 5 cm, 30 cm deep, from x = 0.5 m; the 5th step is the 1 m landing,
# top 0.25 m, x 1.7-2.7 m) with the landing extended by a 3 m block of the same height (x 2.7-5.7 m), so that a
# 10 s trot at 0.5 m/s ends on the landing instead of stepping off its 0.25 m edge at x = 2.7 m.
name: stairs_landing
terrain:
  type: stairs
  stairs: {start_x_m: 0.5, step_height_m: 0.05, step_depth_m: 0.30, width_m: 2.0, num_steps: 5}
  blocks:
    - {center_W: [4.2, 0.0, 0.125], size_m: [3.0, 2.0, 0.25]}
ground: {mu: 0.6}
# The robot's sensors, white noise per 1 kHz sample of the order of the Mini Cheetah's (a MEMS IMU of
# ~100 ug/sqrt(Hz) and ~0.005 deg/s/sqrt(Hz), 14-bit motor encoders through the gear, velocity by
# differentiation); no biases.  The seed of cheetah-run drives it, so runs over seeds differ (docs/sim.md).
sensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001,
          qd_noise_std_rad_s: 0.02}
