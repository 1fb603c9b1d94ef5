# Soft and bouncy patches: stiffness and damping map to ERP/CFM, restitution to ODE's bounce.
name: compliant
terrain: {type: flat}
ground: {mu: 0.6}
patches:
  - {x_m: [-0.5, 0.5], y_m: [-1.0, 1.0], stiffness_N_per_m: 1.0e4, damping_Ns_per_m: 100.0}
  - {x_m: [0.5, 1.5], y_m: [-1.0, 1.0], stiffness_N_per_m: 5.0e4, damping_Ns_per_m: 20.0, restitution: 0.5}
