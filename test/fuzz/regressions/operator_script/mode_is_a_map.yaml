# The demo: stand up, trot forward ramping to 1 m/s, turn, trot back, stop.  About 30 s.
description: stand up, trot to 1 m/s, turn around, trot back, stop
duration: 30.0
timeline:
  - {t: 0.0,  mode: : 0.0, ramp: 0.5}
  - {t: 16.5, vx: 1.0, ramp: 1.5}          # trot back
  - {t: 24.0, vx: 0.0, ramp: 2.0}
  - {t: 26.5, mode: stand, gait: stand}
