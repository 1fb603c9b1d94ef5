# Soft and bouncy patches: stiffness and damping map to ERP/CFM, restitution to ODE's bounce.
name: compliant
terrain: {type: flat}
ground: {mu: 0.6}
patches:
  - {x_m: [-0.5, 0.5], y_m: [-1.0, 1.0], stiffness_N_per_m: 1.0e4, damping_Ns_per_m: 100.0}
  - {x_m: [0.5, 1.5], y_m: [-1.0, 1.0], stiffness_N_per_m: 5.0e4, damping_Ns_per_m: 20.0, restitution: 0.5}
# The robot's sensors, white noise per 1 kHz sample of the order of the Mini Cheetah's (a MEMS IMU of
# ~100 ug/sqrt(Hz) and ~0.005 deg/s/sqrt(Hz), 14-bit motor encoders through the gear, velocity by
# differentiation); no biases.  The seed of cheetah-run drives it, so runs over seeds differ (docs/sim.md).
sensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001,
          qd_noise_std_rad_s: 0.02}
