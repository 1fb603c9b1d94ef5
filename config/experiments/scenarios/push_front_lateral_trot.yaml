# A yaw push while trotting: 10 N s towards +y (from the robot's right side) at the front end of the trunk,
# body point [0.19, 0, 0] (half the 0.38 m trunk box ahead of its centre, on the centre line), at t = 4.125 s:
# mid-stance of the FR-BL pair of the 0.5 m/s trot that starts at 1.5 s (stance 4.0-4.25 s).  Its angular
# impulse about z is 10 x 0.19 = 1.9 N m s; the same 10 N s as the trotting pushes at the CoM (and the thesis'
# three pushes of Fig. 6-13c, push_three.yaml), so the two rows differ only in the point pushed.  The world
# direction is fixed; the trot keeps the heading within ~2 deg of +x, so the push is lateral to the body.
name: push_front_lateral_trot
terrain: {type: flat}
ground: {mu: 0.6}
disturbances:
  - {time_s: 4.125, type: impulse, impulse_W: [0.0, 10.0, 0.0], point_B: [0.19, 0.0, 0.0]}
# The robot's sensors, white noise per 1 kHz sample of the order of the Mini Cheetah's (a MEMS IMU of
# ~100 ug/sqrt(Hz) and ~0.005 deg/s/sqrt(Hz), 14-bit motor encoders through the gear, velocity by
# differentiation); no biases.  The seed of cheetah-run drives it, so runs over seeds differ (docs/sim.md).
sensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001,
          qd_noise_std_rad_s: 0.02}
