# The demo: stand up, trot forward ramping to 1 m/s, turn, trot back, stop.  About 30 s.
description: stand up, trot to 1 m/s, turn around, trot back, stop
duration: 30.0
timeline:
  - {t: 0.0,  mode: stand_up}
  - {t: 2.5,  mode: stand}
  - {t: 3.5,  mode: locomotion, gait: trot}
  - {t: 4.5,  vx: 1.0, ramp: 3.0}          # 0 -> 1 m/s over 3 s
  - {t: 11.0, vx: 0.5, ramp: 1.0}          # slow down for the turn
  - {t: 12.0, yaw_rate: 0.8, ramp: 0.5}    # about 180 degrees in 4 s
  - {t: 16.0, yaw_rate: 0.0, ramp: 0.5}
  - {t: 16.5, vx: 1.0, ramp: 1.5}          # trot back
  - {t: 24.0, vx: 0.0, ramp: 2.0}
  - {t: 26.5, mode: stand, gait: stand}
