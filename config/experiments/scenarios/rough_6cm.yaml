# Random height field for the rough-terrain experiment: heights uniform in [0, 6 cm] on a 5 cm grid, i.e.
# +-3 cm about the mean, over a 10 m square (a 0.5 m/s trot of 10 s stays on it).
name: rough_6cm
terrain:
  type: rough
  rough: {amplitude_m: 0.06, cell_m: 0.05, size_m: 10.0, seed: 23}
ground: {mu: 0.6}
