# Flat ground with ideal sensors (no noise, no bias): the estimator's error from its model alone.
name: ideal_sensors
terrain: {type: flat}
ground: {mu: 0.6, stiffness_N_per_m: 2.0e5, damping_Ns_per_m: 1.0e3}
friction_model: pyramid
