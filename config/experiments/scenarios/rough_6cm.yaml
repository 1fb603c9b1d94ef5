# Random height field for the rough-terrain experiment: heights uniform in [0, 6 cm] on a 5 cm grid, i.e.
# +-3 cm about the mean, over a 10 m square (a 0.5 m/s trot of 10 s stays on it).
name: rough_6cm
terrain:
  type: rough
  rough: {amplitude_m: 0.06, cell_m: 0.05, size_m: 10.0, seed: 23}
ground: {mu: 0.6}
# The robot's sensors, white noise per 1 kHz sample of the order of the Mini Cheetah's (a MEMS IMU of
# ~100 ug/sqrt(Hz) and ~0.005 deg/s/sqrt(Hz), 14-bit motor encoders through the gear, velocity by
# differentiation); no biases.  The seed of cheetah-run drives it, so runs over seeds differ (docs/sim.md).
sensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001,
          qd_noise_std_rad_s: 0.02}
