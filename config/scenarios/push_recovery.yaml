# Flat ground and a disturbance schedule: a lateral push, a sustained force, a kick on a swing leg.
name: push_recovery
terrain: {type: flat}
ground: {mu: 0.6}
initial: {drop_height_m: 0.0, v_W: [0.0, 0.0, 0.0]}
disturbances:
  - {time_s: 1.0, type: impulse, impulse_W: [0.0, 4.0, 0.0], point_B: [0.0, 0.0, 0.0]}
  - {time_s: 2.0, type: force, force_W: [15.0, 0.0, 0.0], point_B: [0.1, 0.0, 0.05], duration_s: 0.5}
  - {time_s: 3.0, type: leg_impulse, leg: FR, link: shank, impulse_W: [0.5, 0.0, 0.0], point_L: [0.0, 0.0, -0.1]}
# The robot's sensors, white noise per 1 kHz sample of the order of the Mini Cheetah's (a MEMS IMU of
# ~100 ug/sqrt(Hz) and ~0.005 deg/s/sqrt(Hz), 14-bit motor encoders through the gear, velocity by
# differentiation); no biases.  The seed of cheetah-run drives it, so runs over seeds differ (docs/sim.md).
sensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001,
          qd_noise_std_rad_s: 0.02}
