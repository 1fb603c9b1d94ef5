# A kinematic platform under the robot, moving as A sin(2 pi f t) (the ground plane lies under the platform's travel).
name: shaking
terrain: {type: flat}
ground: {mu: 0.6}
platform: {size_m: [1.6, 1.2, 0.1], top_z_m: 0.0, amplitude_m: [0.02, 0.01, 0.01], frequency_hz: 2.0}
