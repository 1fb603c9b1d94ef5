# Short closed-loop tests of `make test` (test/scripts/test_closed_loop.sh): a few seconds of simulation each,
# the criteria of issue 6 (docs/experiments.md).  Same format as experiments.yaml.
# The solver latency is forced to 20 ms (the trot solve's CPU time measured by `make bench` on a loaded core;
# the thesis ran 5.5-8 ms): a forced latency makes each run deterministic, so a test never depends on how busy
# the machine is.  Free-running latency is what `make experiments` measures.
# Push recovery (thesis 6.3.3) is here at a forced 10 ms, the rate at which it recovers; free-running, the
# lateral pushes still fall (docs/results.md, docs/controller.md).
experiments:
  - name: closed_loop_stands
    args: --gait stand --duration 3 --rpc-latency-ms 20
    pass: ["not fell", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 5", "distance_m <= 0.05"]
  - name: closed_loop_trots_in_place
    args: --gait trot --duration 4 --rpc-latency-ms 20
    pass: ["not fell", "distance_m <= 0.3"]
  # Tracking error bound: the ramped command is tracked within 0.15 m/s rms.
  - name: closed_loop_trots_0.5mps
    args: --gait trot --vx 0.5 --duration 6 --rpc-latency-ms 20
    pass: ["not fell", "vx_rmse <= 0.15", "vy_rmse <= 0.15", "distance_m >= 1.0"]
  # Trot -> pace -> trot at 0.5 m/s (the gait switched online, thesis 6.2).
  - name: closed_loop_gait_switch
    args: --gait trot --vx 0.5 --duration 6 --gait-at 1.5:pace --gait-at 3.0:trot --rpc-latency-ms 20
    requires: --gait-at
    pass: ["not fell", "vx_rmse <= 0.25"]
  # Stand -> trot -> stand in place: the stand/trot switch keeps the robot up.
  - name: closed_loop_stand_trot_stand
    args: --gait stand --gait-at 0:trot --gait-at 2:stand --duration 5 --rpc-latency-ms 20
    requires: --gait-at
    pass: ["not fell", "distance_m <= 0.3"]
  # Cheetah 3 with its own files and no code change (ideal actuators: the Mini Cheetah motor protocol cannot
  # carry its 230 N m joints).
  - name: closed_loop_cheetah3_trots
    args: --robot cheetah3 --gait trot --vx 1.0 --duration 5 --rpc-latency-ms 20
    pass: ["not fell", "vx_rmse <= 0.25"]
  # Dropped from 1 m CoM height during the stand-up: lands balancing (thesis 6.3.4), CoM never below 0.12 m.
  - name: closed_loop_drop_1m
    args: --gait stand --duration 3 --drop 0.71 --rpc-latency-ms 20
    pass: ["not fell", "recovered"]
  # 11.5 N s lateral push while standing, replanned every 10 ms: quick recovery steps catch it.  It recovers at
  # every forced latency of 5-20 ms; the thesis' 13.5 N s does not (with the links colliding, a rear thigh
  # reaches the ground at most latencies: that was a single lucky run; make experiments reports 13.5 N s over
  # 8 directions and 5 seeds).
  - name: closed_loop_push_11.5_lateral_10ms
    args: --gait stand --duration 4.5 --push 1.5:11.5:90 --rpc-latency-ms 10
    pass: ["not fell", "recovered", "recovery_time_s <= 2.5"]
  # Slippery ramp (mu 0.3, the controller assumes 0.5) ending in a 0.12 m drop, at 1.5 m/s: the swing feet
  # that meet the ramp's steps early stop there instead of pushing into them (early contact, thesis Fig. 2-9).
  # Up the ramp and over the plateau, to just before the drop (without early contact it rolled over at 3.3 s).
  - name: closed_loop_slippery_ramp_10ms
    args: --gait trot --vx 1.5 --duration 4.2 --scenario config/experiments/scenarios/slippery_ramp_drop.yaml --rpc-latency-ms 10
    pass: ["not fell", "distance_m >= 2.5"]
  # The whole course with its drop is not a test here: at a forced latency it finishes or falls depending on
  # unrelated changes (over forced 5-20 ms, 5 to 7 of 8 latencies finish, which ones moving with every change;
  # docs/controller.md).  make experiments runs it free-running.
  # Standing on the shaking platform (1.6 x 1.2 m, 2 Hz): the robot steps to reposition (thesis Fig. 6-11);
  # the position hold keeps it over the platform (without it, it walked 0.73 m off the side and rolled 18.6 deg;
  # with it 0.38 m and 8.8 deg at this forced 5 ms).
  - name: closed_loop_shaking_platform
    args: --gait stand --duration 10 --terrain shaking --rpc-latency-ms 5
    pass: ["not fell", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 10"]
  # A mallet hit (--hit) on the front-right shank while trotting in place, 1.5 N s sideways: the leg is knocked
  # off its swing or stance and the trot recovers.  The roll bound from below says the hit happened (0.6 deg
  # without it; 13.7 deg with it at this forced 10 ms).
  - name: closed_loop_shank_hit
    args: --gait trot --duration 5 --rpc-latency-ms 10 --hit 2.5:FR:1.5:90
    pass: ["not fell", "recovered", "max_abs_roll_deg >= 3"]
  # The thesis' slowest stable solve rate as on its robot: replanning at 20 Hz, each plan applied 50 ms (one
  # period) after its request.  Before the delay compensation predicted with the inputs applied over the delay
  # (docs/rpc.md) this trot rolled over at 2.2 s.
  - name: closed_loop_trot_20hz_50ms
    args: --gait trot --vx 0.5 --duration 6 --rpc-rate-hz 20 --rpc-latency-ms 50
    pass: ["not fell", "vx_rmse <= 0.15", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 30"]
  # Trot at 2 m/s with every heuristic (the load-independent solve model) and the gait period following (2.27,
  # off in the shipped file: docs/controller.md "Gait period"), the stepping heuristic the stance in force; with
  # the period fixed at 0.5 s this fell in 3 of 3 seeds (a front thigh reaches the ground).  Ramped from 0 at
  # 1 m/s^2, held 2 s.
  - name: closed_loop_trots_2mps_all_heuristics
    args: --gait trot --vx 2.0 --duration 5.5 --rpc-solve-model 1.5:0.7 --heuristics all --gait-period adapt
    pass: ["not fell", "vx_rmse <= 0.2"]
