# Flat ground with boxes to step on or over (heights 3-6 cm).
name: blocks
terrain:
  type: blocks
  blocks:
    - {center_W: [0.60, 0.00, 0.015], size_m: [0.20, 0.40, 0.03]}
    - {center_W: [1.00, 0.15, 0.025], size_m: [0.25, 0.25, 0.05], yaw_deg: 20}
    - {center_W: [1.40, -0.10, 0.030], size_m: [0.30, 0.30, 0.06], yaw_deg: -15}
ground: {mu: 0.6}
