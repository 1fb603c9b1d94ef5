# Flat ground with patches of low friction ahead of the robot.
name: slippery
terrain: {type: flat}
ground: {mu: 0.6}
patches:
  - {x_m: [0.4, 1.2], y_m: [-1.0, 1.0], mu: 0.15}
  - {x_m: [1.2, 2.0], y_m: [-1.0, 0.0], mu: 0.05}
