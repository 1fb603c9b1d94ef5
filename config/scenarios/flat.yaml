# Flat ground, default contact material (mu 0.6; the controller assumes 0.5).  Format: docs/sim.md.
name: flat
terrain: {type: flat}
ground: {mu: 0.6, stiffness_N_per_m: 2.0e5, damping_Ns_per_m: 1.0e3}
friction_model: pyramid
# The robot's sensors, white noise per 1 kHz sample of the order of the Mini Cheetah's (a MEMS IMU of
# ~100 ug/sqrt(Hz) and ~0.005 deg/s/sqrt(Hz), 14-bit motor encoders through the gear, velocity by
# differentiation); no biases.  The seed of cheetah-run drives it, so runs over seeds differ (docs/sim.md).
sensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001,
          qd_noise_std_rad_s: 0.02}
