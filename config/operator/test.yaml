# Short run for the multi-process test: stand up, trot 5 s at 0.5 m/s, stop.
description: stand up, trot 5 s at 0.5 m/s, stop
duration: 10.0
timeline:
  - {t: 0.0, mode: stand_up}
  - {t: 2.0, mode: stand}
  - {t: 2.5, mode: locomotion, gait: trot}
  - {t: 3.0, vx: 0.5, ramp: 0.5}
  - {t: 8.0, vx: 0.0, ramp: 0.5}
  - {t: 9.0, mode: stand, gait: stand}
