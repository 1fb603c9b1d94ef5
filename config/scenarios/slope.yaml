# A plane through the origin rising along +x.
name: slope
terrain: {type: slope, slope_deg: 10.0}
ground: {mu: 0.6}
