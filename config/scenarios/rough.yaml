# Random height field: heights uniform in [0, amplitude] on a grid, from its own seed.
name: rough
terrain:
  type: rough
  rough: {amplitude_m: 0.03, cell_m: 0.05, size_m: 4.0, seed: 11}
ground: {mu: 0.6}
