# Dropped from 10 cm above touching the ground, moving forward at 0.5 m/s.
name: drop
terrain: {type: flat}
initial: {drop_height_m: 0.10, v_W: [0.5, 0.0, 0.0]}
