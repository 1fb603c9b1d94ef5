# Flat ground, default contact material (mu 0.6; the controller assumes 0.5).  Format: docs/sim.md.
name: flat
terrain: {type: flat}
ground: {mu: 0.6, stiffness_N_per_m: 2.0e5, damping_Ns_per_m: 1.0e3}
friction_model: pyramid
