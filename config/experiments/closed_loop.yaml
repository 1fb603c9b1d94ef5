# Short closed-loop tests of `make test` (test/scripts/test_closed_loop.sh): a few seconds of simulation each,
# the criteria of issue 6 (docs/experiments.md).  Same format as experiments.yaml.
experiments:
  - name: closed_loop_stands
    args: --gait stand --duration 3
    pass: ["not fell", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 5", "distance_m <= 0.05"]
  - name: closed_loop_trots_in_place
    args: --gait trot --duration 4
    pass: ["not fell", "distance_m <= 0.3"]
  # Tracking error bound: the ramped command is tracked within 0.15 m/s rms.
  - name: closed_loop_trots_0.5mps
    args: --gait trot --vx 0.5 --duration 6
    pass: ["not fell", "vx_rmse <= 0.15", "vy_rmse <= 0.15", "distance_m >= 1.0"]
  # Thesis 6.3.3: 13.5 N s lateral while standing, recovered within 5 gait cycles (2.5 s).
  - name: closed_loop_push_recovered
    args: --gait stand --duration 5 --push 1.0:13.5:90
    pass: ["not fell", "recovered", "recovery_time_s <= 2.5"]
  # Trot -> pace -> trot at 0.5 m/s (the gait switched online, thesis 6.2).
  - name: closed_loop_gait_switch
    args: --gait trot --vx 0.5 --duration 6 --gait-at 1.5:pace --gait-at 3.0:trot
    requires: --gait-at
    pass: ["not fell", "vx_rmse <= 0.25"]
