# Thesis 6.3.3: a 13.5 N s lateral impulse at the front right hip of the standing robot (from its right side,
# towards +y), at t = 2 s.  Mini Cheetah hip FR: body point [0.19, -0.049, 0].
name: push_hip_lateral
terrain: {type: flat}
ground: {mu: 0.6}
disturbances:
  - {time_s: 2.0, type: impulse, impulse_W: [0.0, 13.5, 0.0], point_B: [0.19, -0.049, 0.0]}
