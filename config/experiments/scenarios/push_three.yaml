# Thesis 6.4, Fig. 6-13c: three distinct pushes on the standing robot: from the side, from behind, and on the
# front right hip (a large yaw rotation).  10 N s each, 3 s apart.
name: push_three
terrain: {type: flat}
ground: {mu: 0.6}
disturbances:
  - {time_s: 2.0, type: impulse, impulse_W: [0.0, 10.0, 0.0], point_B: [0.0, 0.0, 0.0]}
  - {time_s: 5.0, type: impulse, impulse_W: [10.0, 0.0, 0.0], point_B: [0.0, 0.0, 0.0]}
  - {time_s: 8.0, type: impulse, impulse_W: [0.0, 10.0, 0.0], point_B: [0.19, -0.049, 0.0]}
