# Stairs up along +x; the last step is a 1 m landing.
name: stairs
terrain:
  type: stairs
  stairs: {start_x_m: 0.5, step_height_m: 0.05, step_depth_m: 0.30, width_m: 2.0, num_steps: 5}
ground: {mu: 0.6}
