# Flat ground and a disturbance schedule: a lateral push, a sustained force, a kick on a swing leg.
name: push_recovery
terrain: {type: flat}
ground: {mu: 0.6}
initial: {drop_height_m: 0.0, v_W: [0.0, 0.0, 0.0]}
disturbances:
  - {time_s: 1.0, type: impulse, impulse_W: [0.0, 4.0, 0.0], point_B: [0.0, 0.0, 0.0]}
  - {time_s: 2.0, type: force, force_W: [15.0, 0.0, 0.0], point_B: [0.1, 0.0, 0.05], duration_s: 0.5}
  - {time_s: 3.0, type: leg_impulse, leg: FR, link: shank, impulse_W: [0.5, 0.0, 0.0], point_L: [0.0, 0.0, -0.1]}
