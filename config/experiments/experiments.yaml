# The thesis experiments (Bledt 2020, chapters 5 and 6) as cheetah-run runs: `make experiments` runs them all
# (scripts/experiments.py on the sweep engine, two at a time, each row over 5 seeds) and writes docs/results.md
# and docs/plots/.  Format (docs/experiments.md):
#   name      unique id (names the row's runs and traces in the results store)
#   title     what the row of docs/results.md says
#   group     section of docs/results.md (one of `groups`)
#   args      cheetah-run flags (without --json, --trace, --plan-trace, --seed: the harness adds them)
#   pass      physical pass criteria: expressions over the metrics of `cheetah-run --json` and the ones the
#             harness derives from the trace (settled_s, ...); all must hold.  Empty: an INFO row (no verdict).
#   show      metrics printed in the "ours" column
#   thesis    the thesis' own number or statement for this row
#   requires  optional: a cheetah-run flag this run needs; the run is SKIPped while --help does not list it
#   azimuths  optional, push rows: the one --push T:NS:AZ of args is run at each of these azimuths (x seeds)
#   measured  optional, true: the run's plans arrive after their measured solve time (CPU time of the solving
#             thread) instead of the file's solve_model; such rows depend on the host's load
# solve_model: every row without a forced --rpc-latency-ms and not `measured` runs with
#   --rpc-solve-model BASE:PER_ITER (a solve takes base_ms + iterations x per_iteration_ms), so that runs side
#   by side do not change each other's results (DESIGN 3); calibrated on this machine (docs/rpc.md).
solve_model: {base_ms: 1.9, per_iteration_ms: 0.8}
groups:
  basic: Basic capabilities (thesis 5.6, Figs. 5-8 to 5-11)
  gaits: Gaits of Table 6.1 at 0.5 m/s, one set of gains (thesis 6.2)
  gaits_fast: "Gaits at speed: the trot at 1.5 m/s (thesis 6.3.4, Fig. 6-10; 6.2 gives no speed for the other gaits)"
  push: Push recovery and drops (thesis 6.3.3, 6.3.4)
  hits: Mallet hits on the legs (thesis 6.3.3, Fig. 6-8)
  terrain: Terrain (thesis 6.3.1, 6.3.4)
  model: Model inaccuracy (thesis 6.3.2)
  rate: Stability against forced solve rate (thesis 5.6) and solve time (thesis 6.4)
  estimator: State estimation error against simulator truth
  cheetah3: "Cheetah 3, its own parameter files, no code change; ideal actuators (bypasses the leg boards)"
  limits: "Validation ranges of the commands (thesis 4.17-4.19, the extraction's targets) and high-speed turning"

experiments:
  # --- basic -------------------------------------------------------------------------------------------------
  - name: stand_10s
    title: Stand 10 s
    group: basic
    args: --gait stand --duration 10
    pass: ["not fell", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 2", "distance_m <= 0.05"]
    show: [max_abs_roll_deg, max_abs_pitch_deg, distance_m, rpc_rate_hz_median, solve_ms_median]
    thesis: "stands; solve 5.5 ms mean, ~180 Hz (Fig. 6-13a)"
  - name: trot_in_place
    title: Trot in place 10 s
    group: basic
    args: --gait trot --duration 10
    pass: ["not fell", "distance_m <= 0.5", "vx_rmse <= 0.1", "vy_rmse <= 0.1"]
    show: [distance_m, vx_rmse, vy_rmse, max_abs_roll_deg, max_abs_pitch_deg, fallback_fraction]
    thesis: "each diagonal pair stabilises the robot; GRFs Fig. 5-8"
  - name: velocity_steps
    title: Forward velocity steps 0 - 0.5 - 1.0 - 1.4 - 0.5 - 0 - -0.5 - 0 m/s
    group: basic
    args: >-
      --gait trot --duration 16
      --timeline 0:0.5:0:0,2:1.0:0:0,4:1.4:0:0,7:0.5:0:0,9:0:0:0,10.5:-0.5:0:0,12.5:0:0:0
    pass: ["not fell", "max_abs_roll_deg <= 5", "max_abs_pitch_deg <= 5", "vx_rmse <= 0.2"]
    show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg, rpc_rate_hz_median, solve_ms_p99]
    thesis: "up to 1.4 m/s forwards and backwards, |roll|, |pitch| never over 5 deg (Fig. 5-10)"
  - name: turn_2rad
    title: Turn in place 1 then 2 rad/s
    group: basic
    args: --gait trot --duration 12 --timeline 0:0:0:1,3:0:0:2,8:0:0:0
    pass: ["not fell", "mean_abs_roll_deg < 1", "mean_abs_pitch_deg < 1", "yaw_rate_rmse <= 0.3"]
    show: [mean_abs_roll_deg, mean_abs_pitch_deg, yaw_rate_rmse, max_abs_roll_deg]
    thesis: "2 rad/s, mean |roll| 0.47 deg, mean |pitch| 0.48 deg (Fig. 5-11)"
  - name: lateral_1mps
    title: Lateral trot 1 m/s
    group: basic
    args: --gait trot --vy 1.0 --duration 10
    pass: ["not fell", "vy_rmse <= 0.2"]
    show: [vy_rmse, vx_rmse, max_abs_roll_deg, max_abs_pitch_deg]
    thesis: "-"

  # --- gaits (Table 6.1) ---------------------------------------------------------------------------------------
  - name: gait_stand
    title: "Stand (T_P inf), at rest"
    group: gaits
    args: --gait stand --duration 10
    pass: ["not fell"]
    show: [max_abs_roll_deg, max_abs_pitch_deg, distance_m]
    thesis: "upright, same gains (6.2)"
  - {name: gait_amble, title: "Amble (0.75 s, 0.625)", group: gaits, args: --gait amble --vx 0.5 --duration 10,
     pass: ["not fell", "vx_rmse <= 0.25"], show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "upright (Fig. 6-3a)"}
  - {name: gait_walking_trot, title: "Walking trot (0.6 s, 0.6)", group: gaits,
     args: --gait walking_trot --vx 0.5 --duration 10,
     pass: ["not fell", "vx_rmse <= 0.25"], show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "upright (6.2)"}
  - {name: gait_trot, title: "Trot (0.5 s, 0.5)", group: gaits, args: --gait trot --vx 0.5 --duration 10,
     pass: ["not fell", "vx_rmse <= 0.25"], show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "nominal gait (5.6)"}
  - {name: gait_running_trot, title: "Running trot (0.5 s, 0.2)", group: gaits,
     args: --gait running_trot --vx 0.5 --duration 10,
     pass: ["not fell", "vx_rmse <= 0.25"], show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "upright, flight phases (Fig. 6-3d)"}
  - {name: gait_pace, title: "Pace (0.4 s, 0.5)", group: gaits, args: --gait pace --vx 0.5 --duration 10,
     pass: ["not fell", "vx_rmse <= 0.25"], show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "upright, side-to-side sway (Fig. 6-3b)"}
  # Started from standing, the pace's first stance on one side's pair leaves the CoM 0.11 m off the support
  # line and falls (row above); entered at speed from a trot (online gait switch, thesis 6.2) it runs.
  - {name: gait_pace_from_trot, title: "Pace (0.4 s, 0.5) entered from a trot: 2 s of trot, then 10 s of pace", group: gaits,
     args: --gait trot --gait-at 2:pace --vx 0.5 --duration 12, requires: --gait-at,
     pass: ["not fell", "vx_rmse <= 0.25"], show: [vx_rmse, vy_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "upright, side-to-side sway (Fig. 6-3b)"}
  - {name: gait_bound, title: "Bound (0.4 s, 0.4)", group: gaits, args: --gait bound --vx 0.5 --duration 10,
     pass: ["not fell", "vx_rmse <= 0.25"], show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "upright, large periodic pitch (Fig. 6-3c)"}
  - {name: gait_rotary_gallop, title: "Rotary gallop (0.4 s, 0.2)", group: gaits,
     args: --gait rotary_gallop --vx 0.5 --duration 10,
     pass: ["not fell", "vx_rmse <= 0.25"], show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "upright (Table 6.1)"}
  - {name: gait_pronk, title: "Pronk (0.4 s, 0.3)", group: gaits, args: --gait pronk --vx 0.5 --duration 10,
     pass: ["not fell", "vx_rmse <= 0.25"], show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "upright (Table 6.1)"}

  # --- gaits at speed -----------------------------------------------------------------------------------------
  # The thesis trots at 1.5 m/s over the slippery ramp (6.3.4) and at 2 m/s in the high-speed turns (6.1, row
  # high_speed_turn); 6.2 shows the other gaits of Table 6.1 (Fig. 6-3) without a speed, so only the trot is
  # run at speed here.  Criteria as the 0.5 m/s gait rows.
  - {name: gait_trot_1.5mps, title: "Trot (0.5 s, 0.5) at 1.5 m/s, flat ground", group: gaits_fast,
     args: --gait trot --vx 1.5 --duration 10,
     pass: ["not fell", "vx_rmse <= 0.25"], show: [vx_rmse, vy_rmse, max_abs_roll_deg, max_abs_pitch_deg, distance_m],
     thesis: "trots at 1.5 m/s (the slippery ramp, 6.3.4, Fig. 6-10); up to 1.4 m/s with |roll|, |pitch| <= 5 deg (Fig. 5-10)"}

  # --- pushes and drops ------------------------------------------------------------------------------------
  # 5 gait cycles of the thesis' trot (T_P 0.5 s) = 2.5 s (our recovery trot, gait_switch.recovery_period 0.3 s: 1.5 s).
  - name: push_13.5_hip_lateral
    title: "13.5 N s lateral push at the FR hip, standing"
    group: push
    args: --gait stand --duration 8 --scenario config/experiments/scenarios/push_hip_lateral.yaml
    pass: ["not fell", "recovered", "recovery_time_s <= 2.5"]
    show: [recovery_time_s, max_abs_roll_deg, max_abs_pitch_deg, distance_m]
    thesis: "13.5 N s (~1.5 m/s), max roll 18.5 deg, control regained within 5 gait cycles (6.3.3)"
  # The same push at the CoM in eight directions (azimuths: the --push azimuth replaced by each; every
  # direction over every seed, docs/experiments.md).
  - {name: push_13.5_azimuths, title: "13.5 N s push at the CoM, 8 directions (az 0 from behind, 90 left, ...), standing",
     group: push, args: "--gait stand --duration 8 --push 2:13.5:0", azimuths: [0, 45, 90, 135, 180, 225, 270, 315],
     pass: ["not fell", "recovered", "recovery_time_s <= 2.5"],
     show: [recovery_time_s, max_abs_roll_deg, max_abs_pitch_deg, distance_m],
     thesis: "13.5 N s (~1.5 m/s) recovered; push from behind recovered (Fig. 6-13c)"}
  - name: push_three
    title: "Three 10 N s pushes (side, behind, FR hip), standing"
    group: push
    args: --gait stand --duration 11 --scenario config/experiments/scenarios/push_three.yaml
    pass: ["not fell", "recovered"]
    show: [recovery_time_s, max_abs_roll_deg, solve_ms_median, solve_ms_p99, rpc_rate_hz_median]
    thesis: "recovered each time; worst solve ~16 ms, sustained (Fig. 6-13c)"
  # The same pushes with every plan applied 10 ms after its request (--rpc-latency-ms 10): the thesis' robot
  # replanned within ~16 ms during pushes; ours takes 30-45 ms for the first solves after one (docs/controller.md).
  - {name: push_13.5_hip_lateral_10ms, title: "13.5 N s lateral push at the FR hip, forced 10 ms replanning", group: push,
     args: "--gait stand --duration 8 --scenario config/experiments/scenarios/push_hip_lateral.yaml --rpc-latency-ms 10",
     pass: ["not fell", "recovered", "recovery_time_s <= 2.5"],
     show: [recovery_time_s, max_abs_roll_deg, max_abs_pitch_deg, distance_m],
     thesis: "max roll 18.5 deg, within 5 gait cycles; worst solve ~16 ms (6.3.3, Fig. 6-13c)"}
  - {name: push_13.5_azimuths_10ms, title: "13.5 N s push at the CoM, 8 directions, forced 10 ms replanning",
     group: push, args: "--gait stand --duration 8 --push 2:13.5:0 --rpc-latency-ms 10",
     azimuths: [0, 45, 90, 135, 180, 225, 270, 315],
     pass: ["not fell", "recovered", "recovery_time_s <= 2.5"],
     show: [recovery_time_s, max_abs_roll_deg, max_abs_pitch_deg, distance_m], thesis: "as above"}
  - {name: push_three_10ms, title: "Three 10 N s pushes (side, behind, FR hip), forced 10 ms replanning", group: push,
     args: "--gait stand --duration 11 --scenario config/experiments/scenarios/push_three.yaml --rpc-latency-ms 10",
     pass: ["not fell", "recovered"],
     show: [recovery_time_s, max_abs_roll_deg, max_abs_pitch_deg, distance_m], thesis: "recovered each time"}
  # Pushes while trotting 0.5 m/s (thesis 6.3.3: "an infinite number of possibilities for ways to push a robot
  # in 3D with a constantly progressing gait"; it gives no impulse for a push while trotting).  10 N s, the size
  # of the thesis' three pushes of Fig. 6-13c (push_three), at 4.125 s: mid-stance of the FR-BL pair (stance
  # 4.0-4.25 s), 2.6 s into the trot.  Recovered: back within 0.25 m/s of the 0.5 m/s command, tilt < 10 deg.
  - {name: push_10_trot_azimuths, title: "10 N s push at the CoM while trotting 0.5 m/s, 4 directions (az 0 from behind, 90 left, ...)",
     group: push, args: "--gait trot --vx 0.5 --duration 10 --push 4.125:10:0", azimuths: [0, 90, 180, 270],
     pass: ["not fell", "recovered", "recovery_time_s <= 2.5"],
     show: [recovery_time_s, max_abs_roll_deg, max_abs_pitch_deg, vx_rmse, vy_rmse],
     thesis: "pushes with a progressing gait: steady locomotion again within a small number of gait cycles (6.3.3, Fig. 6-6); 5 cycles for the standing 13.5 N s push"}
  - {name: push_10_trot_azimuths_10ms, title: "10 N s push at the CoM while trotting 0.5 m/s, 4 directions, forced 10 ms replanning",
     group: push, args: "--gait trot --vx 0.5 --duration 10 --push 4.125:10:0 --rpc-latency-ms 10",
     azimuths: [0, 90, 180, 270],
     pass: ["not fell", "recovered", "recovery_time_s <= 2.5"],
     show: [recovery_time_s, max_abs_roll_deg, max_abs_pitch_deg, vx_rmse, vy_rmse], thesis: "as above"}
  # A yaw push: the same 10 N s, lateral, at the front end of the trunk instead of the CoM (angular impulse
  # 1.9 N m s about z).  max_abs_yaw_rate (from the trace) shows the spin.  Its states and forces: the figure
  # push_states (thesis Fig. 6-7 draws them for the standing 13.5 N s hip push).
  - name: push_yaw_trot
    title: "Yaw push: 10 N s lateral (towards +y) at the trunk's front end while trotting 0.5 m/s"
    group: push
    args: --gait trot --vx 0.5 --duration 10 --scenario config/experiments/scenarios/push_front_lateral_trot.yaml
    pass: ["not fell", "recovered", "recovery_time_s <= 2.5"]
    show: [recovery_time_s, max_abs_yaw_rate, max_abs_roll_deg, max_abs_pitch_deg, vy_rmse]
    thesis: "the 13.5 N s hip push turned the body over 40 deg in yaw, control regained within 5 gait cycles (6.3.3, Fig. 6-7); a hip push 'causing a large rotation' recovered (Fig. 6-13c)"
  # The CoM starts 0.29 + 0.71 = 1.0 m above the ground.  settled_s: from the release on, the first time from
  # which the robot stays upright, at rest and at a constant height for 1 s (derived from the trace).
  - name: drop_1m
    title: "Drop from 1 m CoM height, standing"
    group: push
    args: --gait stand --duration 5 --drop 0.71
    pass: ["not fell", "settled_s <= 2.0"]
    show: [settled_s, touchdown_s, max_abs_roll_deg, max_abs_pitch_deg]
    thesis: "CoM slightly above 1 m, ~4.5 m/s at impact, standing again within 2 steps (Fig. 6-12)"
  # The thesis' impact speed: the feet fall h = v^2 / 2g = 4.5^2 / (2 x 9.81) = 1.032 m (drop_1m's 0.71 m of
  # fall reach 3.7 m/s); the CoM starts 0.29 + 1.032 = 1.32 m above the ground.
  - name: drop_4.5mps
    title: "Drop to a 4.5 m/s impact: 1.032 m of free fall (CoM from 1.32 m), standing"
    group: push
    args: --gait stand --duration 5 --drop 1.032
    pass: ["not fell", "settled_s <= 2.0"]
    show: [settled_s, touchdown_s, max_abs_roll_deg, max_abs_pitch_deg]
    thesis: "~4.5 m/s at impact, standing again within 2 steps (6.3.4, Fig. 6-12)"

  # --- mallet hits on the legs --------------------------------------------------------------------------------
  # Thesis 6.3.3, Fig. 6-8: trotting in place, a rubber mallet hits the BR leg in stance (it slips), then the BL
  # leg in swing (knocked laterally); "within one gait cycle" (0.5 s) it trots in place as before.  The thesis
  # gives no impulse: 1.5 N s, the hit a user reported to fell the robot trotting in place.  --hit: horizontal,
  # at the shank's centre of mass, azimuth in the body frame; each leg is hit from its own side (BR towards +y,
  # 90; BL towards -y, 270).  Trotting in place BL swings 4.25-4.5 s and BR stands 4.25-4.5 s (the schedule
  # from 1.5 s on); the hits come mid-phase.  Recovered as for pushes; the bound is the thesis' one gait cycle.
  - {name: hit_stance_standing, title: "Mallet hit 1.5 N s on the BR shank (in stance) from its side, standing",
     group: hits, args: "--gait stand --duration 8 --hit 2:BR:1.5:90",
     pass: ["not fell", "recovered", "recovery_time_s <= 0.5"],
     show: [recovery_time_s, max_abs_roll_deg, max_abs_pitch_deg, distance_m],
     thesis: "a stance leg hit (it slips) is handled; recovered within one gait cycle (6.3.3, Fig. 6-8, trotting in place)"}
  - {name: hit_swing_trot_in_place, title: "Mallet hit 1.5 N s on the BL shank mid-swing from its side, trotting in place",
     group: hits, args: "--gait trot --duration 8 --hit 4.375:BL:1.5:270",
     pass: ["not fell", "recovered", "recovery_time_s <= 0.5"],
     show: [recovery_time_s, max_abs_roll_deg, max_abs_pitch_deg, distance_m],
     thesis: "a swing leg knocked laterally off its trajectory; within one gait cycle trotting in place as before (6.3.3, Fig. 6-8)"}
  - {name: hit_stance_then_swing_trot_in_place,
     title: "Fig. 6-8's sequence trotting in place: 1.5 N s on the BR shank in stance (4.375 s), then on the BL shank in swing (4.875 s)",
     group: hits, args: "--gait trot --duration 8 --hit 4.375:BR:1.5:90 --hit 4.875:BL:1.5:270",
     pass: ["not fell", "recovered", "recovery_time_s <= 0.5"],
     show: [recovery_time_s, max_abs_roll_deg, max_abs_pitch_deg, distance_m],
     thesis: "stance hit (slip), then swing hit; within one gait cycle trotting in place as before (6.3.3, Fig. 6-8)"}

  # --- terrain ------------------------------------------------------------------------------------------------
  - name: rough_6cm
    title: "Rough terrain, random heights +-3 cm (6 cm range), trot 0.5 m/s"
    group: terrain
    args: --gait trot --vx 0.5 --duration 10 --scenario config/experiments/scenarios/rough_6cm.yaml
    pass: ["not fell", "distance_m >= 2.5"]
    show: [distance_m, vx_rmse, max_abs_roll_deg, max_abs_pitch_deg]
    thesis: "obstacles, soft mats, unstable footholds traversed blind (Fig. 6-4)"
  - name: rough_3cm
    title: "Rough terrain, random heights +-1.5 cm (config/scenarios/rough), trot 0.5 m/s"
    group: terrain
    args: --gait trot --vx 0.5 --duration 10 --terrain rough
    pass: ["not fell", "distance_m >= 2.5"]
    show: [distance_m, vx_rmse, max_abs_roll_deg, max_abs_pitch_deg]
    thesis: "as above"
  # The drop is at x = 3.2 m: distance_m >= 4 means the robot went off it and trotted on.
  - name: slippery_ramp
    title: "Slippery ramp mu 0.3 at 1.5 m/s ending in a 0.12 m drop"
    group: terrain
    args: --gait trot --vx 1.5 --duration 7 --scenario config/experiments/scenarios/slippery_ramp_drop.yaml
    pass: ["not fell", "distance_m >= 4.0"]
    show: [distance_m, vx_rmse, max_abs_roll_deg, max_abs_pitch_deg]
    thesis: "1.5 m/s over a mu < 0.5 ramp on foam, 0.12 m drop, trajectory completed (Fig. 6-10)"
  # The same course with every plan applied 5, 10 and 20 ms after its request.
  - {name: slippery_ramp_5ms, title: "Slippery ramp mu 0.3 at 1.5 m/s ending in a 0.12 m drop, forced 5 ms replanning",
     group: terrain,
     args: "--gait trot --vx 1.5 --duration 7 --scenario config/experiments/scenarios/slippery_ramp_drop.yaml --rpc-latency-ms 5",
     pass: ["not fell", "distance_m >= 4.0"], show: [distance_m, vx_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "as above"}
  - {name: slippery_ramp_10ms, title: "Slippery ramp mu 0.3 at 1.5 m/s ending in a 0.12 m drop, forced 10 ms replanning",
     group: terrain,
     args: "--gait trot --vx 1.5 --duration 7 --scenario config/experiments/scenarios/slippery_ramp_drop.yaml --rpc-latency-ms 10",
     pass: ["not fell", "distance_m >= 4.0"], show: [distance_m, vx_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "as above"}
  - {name: slippery_ramp_20ms, title: "Slippery ramp mu 0.3 at 1.5 m/s ending in a 0.12 m drop, forced 20 ms replanning",
     group: terrain,
     args: "--gait trot --vx 1.5 --duration 7 --scenario config/experiments/scenarios/slippery_ramp_drop.yaml --rpc-latency-ms 20",
     pass: ["not fell", "distance_m >= 4.0"], show: [distance_m, vx_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "as above"}
  - name: compliant_patch
    title: "Soft then bouncy patch (config/scenarios/compliant), trot 0.5 m/s"
    group: terrain
    args: --gait trot --vx 0.5 --duration 8 --terrain compliant
    pass: ["not fell", "distance_m >= 2.0"]
    show: [distance_m, vx_rmse, max_abs_roll_deg, max_abs_pitch_deg]
    thesis: "soft bouncy mats (Fig. 6-4)"
  - name: shaking_platform
    title: "Shaking platform (config/scenarios/shaking), standing 10 s"
    group: terrain
    args: --gait stand --duration 10 --terrain shaking
    pass: ["not fell", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 10"]
    show: [max_abs_roll_deg, max_abs_pitch_deg, distance_m]
    thesis: "steps to reposition, returns to standing (Fig. 6-11)"
  # Stairs, slopes and blocks, trotted blind (the controller assumes flat ground); criteria as the rough rows.
  # Stairs: the landing starts at x = 1.7 m, so distance_m >= 2.5 has all four feet on it.  On stairs and
  # blocks the first 5-seed run (4c2efb2) "fell" by the one fall criterion when a front shank touched the edge
  # of the first riser (2.3 s) or of a block (3.7 s) while the trunk stayed level (|roll|, |pitch| < 6 deg in the
  # 0.5 s traced after); downhill, the robot pitched over in the stand-up before the trot began (0.93 s; the
  # same stand on this slope held at yaw 0, 20, 45, 135, 160-175 deg and fell at 178-180 and +-90 deg).
  - name: stairs_5cm
    title: "Stairs up: 5 steps of 5 cm (30 cm deep) onto a landing 0.25 m high, trot 0.5 m/s, blind"
    group: terrain
    args: --gait trot --vx 0.5 --duration 10 --scenario config/experiments/scenarios/stairs_landing.yaml
    pass: ["not fell", "distance_m >= 2.5"]
    show: [distance_m, vx_rmse, max_abs_roll_deg, max_abs_pitch_deg]
    thesis: "moving over and stepping down from large objects, blind, without planning (6.3.1, Fig. 6-4); stairs: Fig. 1-1 (Cheetah 3)"
  - name: slope_up_10deg
    title: "10 deg slope (config/scenarios/slope), trot 0.5 m/s uphill, blind"
    group: terrain
    args: --gait trot --vx 0.5 --duration 10 --terrain slope
    pass: ["not fell", "distance_m >= 2.5"]
    show: [distance_m, vx_rmse, max_abs_roll_deg, max_abs_pitch_deg]
    thesis: "highly unstructured terrain traversed blind (6.3.1); no slope in the thesis"
  - name: slope_down_10deg
    title: "10 deg slope, trot 0.5 m/s downhill (robot facing -x), blind"
    group: terrain
    args: --gait trot --vx 0.5 --duration 10 --scenario config/experiments/scenarios/slope_down_10deg.yaml
    pass: ["not fell", "distance_m >= 2.5"]
    show: [distance_m, vx_rmse, max_abs_roll_deg, max_abs_pitch_deg]
    thesis: "as above"
  - name: blocks
    title: "Blocks 3-6 cm high, two yawed (config/scenarios/blocks), trot 0.5 m/s, blind"
    group: terrain
    args: --gait trot --vx 0.5 --duration 10 --terrain blocks
    pass: ["not fell", "distance_m >= 2.5"]
    show: [distance_m, vx_rmse, max_abs_roll_deg, max_abs_pitch_deg]
    thesis: "varying height objects traversed blind (6.3.1, Fig. 6-4)"

  # --- model inaccuracy ---------------------------------------------------------------------------------------
  - {name: model_scale_2, title: "Controller model 2x the body length and width, trot 0.5 m/s", group: model,
     args: --gait trot --vx 0.5 --duration 10 --model-scale 2.0, pass: ["not fell"],
     show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg], thesis: "stabilises and steps (Fig. 6-5a)"}
  - {name: model_scale_0.1, title: "Controller model 0.1x the body length and width, trot 0.5 m/s", group: model,
     args: --gait trot --vx 0.5 --duration 10 --model-scale 0.1, pass: ["not fell"],
     show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg], thesis: "stabilises and steps (Fig. 6-5b)"}

  # --- solve rate ---------------------------------------------------------------------------------------------
  # Thesis 5.6: good stability over 40 Hz, decent 20-40 Hz, unstable under 20 Hz, solve time limited to 50 ms.
  # As on the thesis' robot, each plan applies one period after its request (--rpc-latency-ms 1000/rate; the
  # delay compensation predicts by that much).  Under 20 Hz that latency is over the 50 ms limit, which would
  # drop every plan (the heuristics alone, 90% of the ticks): those rows lift it (--rpc-max-solve-ms) so that
  # they measure the plans at that rate, and carry no verdict (INFO).  The _notrack rows are the same runs
  # without our 1 kHz plan tracker (docs/controller.md), the thesis' controller: INFO, they show what it does.
  - {name: rate_10hz, title: "10 Hz, plan 100 ms after its request, trot 0.5 m/s", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 10 --rpc-latency-ms 100 --rpc-max-solve-ms 100,
     pass: [], show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "unstable (< 20 Hz)", rate_hz: 10}
  - {name: rate_15hz, title: "15 Hz, plan 66.7 ms after its request, trot 0.5 m/s", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 15 --rpc-latency-ms 66.667 --rpc-max-solve-ms 66.667,
     pass: [], show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "unstable (< 20 Hz)", rate_hz: 15}
  - {name: rate_20hz, title: "20 Hz, plan 50 ms after its request, trot 0.5 m/s", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 20 --rpc-latency-ms 50,
     pass: ["not fell", "vx_rmse <= 0.15", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 30"],
     show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "decent (20-40 Hz); 50 ms is the thesis' solve-time limit", rate_hz: 20}
  - {name: rate_25hz, title: "25 Hz, plan 40 ms after its request, trot 0.5 m/s", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 25 --rpc-latency-ms 40,
     pass: ["not fell", "vx_rmse <= 0.15", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 30"],
     show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "decent (20-40 Hz)", rate_hz: 25}
  - {name: rate_30hz, title: "30 Hz, plan 33.333 ms after its request, trot 0.5 m/s", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 30 --rpc-latency-ms 33.333,
     pass: ["not fell", "vx_rmse <= 0.15", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 30"],
     show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "decent (20-40 Hz)", rate_hz: 30}
  - {name: rate_40hz, title: "40 Hz, plan 25 ms after its request, trot 0.5 m/s", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 40 --rpc-latency-ms 25,
     pass: ["not fell", "vx_rmse <= 0.15", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 30"],
     show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "good (> 40 Hz)", rate_hz: 40}
  - {name: rate_60hz, title: "60 Hz, plan 16.667 ms after its request, trot 0.5 m/s", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 60 --rpc-latency-ms 16.667,
     pass: ["not fell", "vx_rmse <= 0.15", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 30"],
     show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "good (> 40 Hz)", rate_hz: 60}
  - {name: rate_80hz, title: "80 Hz, plan 12.5 ms after its request, trot 0.5 m/s", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 80 --rpc-latency-ms 12.5,
     pass: ["not fell", "vx_rmse <= 0.15", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 30"],
     show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "good (> 40 Hz); 60-80 Hz typical on the robot", rate_hz: 80}
  - {name: rate_10hz_notrack, title: "10 Hz, plan 100 ms after its request, no plan tracker", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 10 --rpc-latency-ms 100 --rpc-max-solve-ms 100 --no-plan-tracking,
     pass: [], show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "unstable (< 20 Hz)", rate_hz: 10}
  - {name: rate_15hz_notrack, title: "15 Hz, plan 66.667 ms after its request, no plan tracker", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 15 --rpc-latency-ms 66.667 --rpc-max-solve-ms 66.667 --no-plan-tracking,
     pass: [], show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "unstable (< 20 Hz)", rate_hz: 15}
  - {name: rate_20hz_notrack, title: "20 Hz, plan 50 ms after its request, no plan tracker", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 20 --rpc-latency-ms 50 --no-plan-tracking,
     pass: [], show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "decent (20-40 Hz)", rate_hz: 20}
  - {name: rate_25hz_notrack, title: "25 Hz, plan 40 ms after its request, no plan tracker", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 25 --rpc-latency-ms 40 --no-plan-tracking,
     pass: [], show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "decent (20-40 Hz)", rate_hz: 25}
  - {name: rate_30hz_notrack, title: "30 Hz, plan 33.333 ms after its request, no plan tracker", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 30 --rpc-latency-ms 33.333 --no-plan-tracking,
     pass: [], show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "decent (20-40 Hz)", rate_hz: 30}
  - {name: rate_40hz_notrack, title: "40 Hz, plan 25 ms after its request, no plan tracker", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 40 --rpc-latency-ms 25 --no-plan-tracking,
     pass: [], show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "good (> 40 Hz)", rate_hz: 40}
  - {name: rate_60hz_notrack, title: "60 Hz, plan 16.667 ms after its request, no plan tracker", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 60 --rpc-latency-ms 16.667 --no-plan-tracking,
     pass: [], show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "good (> 40 Hz)", rate_hz: 60}
  - {name: rate_80hz_notrack, title: "80 Hz, plan 12.5 ms after its request, no plan tracker", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 80 --rpc-latency-ms 12.5 --no-plan-tracking,
     pass: [], show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "good (> 40 Hz)", rate_hz: 80}
  # Solve-time spikes (thesis 6.4: ~120 Hz trotting at speed, transient spikes to 20 ms): 120 Hz with every
  # tenth plan 20 ms after its request instead of 8.3 ms (the prediction does not know which).
  - {name: rate_spikes, title: "120 Hz with every 10th solve spiking to 20 ms, trot 0.5 m/s", group: rate,
     args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 120 --rpc-latency-ms 8.333 --rpc-spike-ms 20:10,
     pass: ["not fell", "vx_rmse <= 0.15", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 30"],
     show: [fell, vx_rmse, fallback_fraction, max_abs_roll_deg, max_abs_pitch_deg, rpc_rate_hz_median],
     thesis: "~120 Hz at speed, spikes to 20 ms (6.4, Fig. 6-13b)", rate_hz: 120}
  - {name: rate_free, title: "Free-running solves (simulated latency = measured solve time), trot 0.5 m/s",
     group: rate, measured: true, args: --gait trot --vx 0.5 --duration 10 --rpc-rate-hz 0, pass: ["not fell", "rpc_rate_hz_median >= 40"],
     show: [fell, rpc_rate_hz_median, solve_ms_median, solve_ms_p99, fallback_fraction],
     thesis: "~120 Hz trotting at speed, spikes to 20 ms (6.4); 60-80 Hz (5.6)", rate_hz: free}

  # --- estimator ----------------------------------------------------------------------------------------------
  # est_pos_err_m is the largest horizontal position error of the run: at most 5 % of the distance walked.
  - name: estimator_1mps
    title: "Estimator during a 1 m/s trot, ideal sensors"
    group: estimator
    args: --gait trot --vx 1.0 --duration 10 --scenario config/experiments/scenarios/ideal_sensors.yaml
    pass: ["not fell", "est_vel_rmse <= 0.1", "est_pos_err_m <= 0.05 * distance_m"]
    show: [est_vel_rmse, est_pos_err_m, distance_m]
    thesis: "-"
  - name: estimator_1mps_noisy
    title: "Estimator during a 1 m/s trot, 2.5-5x the default sensor noise, IMU biases"
    group: estimator
    args: --gait trot --vx 1.0 --duration 10 --scenario config/experiments/scenarios/noisy_sensors.yaml
    pass: ["not fell", "est_vel_rmse <= 0.15", "est_pos_err_m <= 0.05 * distance_m"]
    show: [est_vel_rmse, est_pos_err_m, distance_m]
    thesis: "-"

  # --- Cheetah 3 ------------------------------------------------------------------------------------------------
  # These rows bypass the leg boards: cheetah-run switches Cheetah 3 to ideal actuators (torques applied as
  # commanded, apps/run/experiment.cpp) because the Mini Cheetah motor protocol's torque field (18 N m at the
  # motor, times the joint's output ratio) cannot carry its 230 N m joints (hw::motor_protocol_carries); it has
  # no option to run Cheetah 3 through the leg boards.
  - {name: cheetah3_stand, title: "Cheetah 3 stands 10 s (ideal actuators: bypasses the leg boards)", group: cheetah3,
     args: --robot cheetah3 --gait stand --duration 10,
     pass: ["not fell", "max(max_abs_roll_deg, max_abs_pitch_deg) <= 2", "distance_m <= 0.05"],
     show: [max_abs_roll_deg, max_abs_pitch_deg, distance_m], thesis: "RPC runs on Cheetah 3 (5.6)"}
  - {name: cheetah3_trot_1mps, title: "Cheetah 3 trots 1 m/s (ideal actuators: bypasses the leg boards)", group: cheetah3,
     args: --robot cheetah3 --gait trot --vx 1.0 --duration 10, pass: ["not fell", "vx_rmse <= 0.2"],
     show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg], thesis: "RPC runs on Cheetah 3 (5.6)"}

  # --- validation ranges (thesis 4.17-4.19) ---------------------------------------------------------------------
  # The thesis validates its extracted heuristics over vx, vy in [-3.5, 3.5] m/s and yaw rate in [-4.5, 4.5]
  # rad/s, judged only by "trots with the given commands for several steps without falling" (4.3).  Commands
  # step up through the range (the controller ramps them at 1 m/s^2, 4 rad/s^2).
  - {name: range_vx_3p5, title: "Trot forwards, command up to 3.5 m/s", group: limits,
     args: "--gait trot --duration 9 --timeline 0:1:0:0,1.5:2:0:0,3:2.5:0:0,4.5:3:0:0,6:3.5:0:0",
     pass: ["not fell"], show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg, distance_m],
     thesis: "viable up to 3.5 m/s (4.17, Fig. 4-13)"}
  - {name: range_vx_back_3p5, title: "Trot backwards, command down to -3.5 m/s", group: limits,
     args: "--gait trot --duration 9 --timeline 0:-1:0:0,1.5:-2:0:0,3:-2.5:0:0,4.5:-3:0:0,6:-3.5:0:0",
     pass: ["not fell"], show: [vx_rmse, max_abs_roll_deg, max_abs_pitch_deg, distance_m],
     thesis: "viable down to -3.5 m/s (4.17)"}
  - {name: range_vy_3p5, title: "Trot sideways, command up to 3.5 m/s", group: limits,
     args: "--gait trot --duration 9 --timeline 0:0:1:0,1.5:0:1.5:0,3:0:2:0,4.5:0:2.5:0,6:0:3.5:0",
     pass: ["not fell"], show: [vy_rmse, max_abs_roll_deg, max_abs_pitch_deg, distance_m],
     thesis: "validated over [-3.5, 3.5] m/s (4.18)"}
  - {name: range_yaw_4p5, title: "Turn in place, command up to 4.5 rad/s", group: limits,
     args: "--gait trot --duration 8 --timeline 0:0:0:2,2:0:0:3,4:0:0:4.5",
     pass: ["not fell"], show: [yaw_rate_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "validated over [-4.5, 4.5] rad/s (4.19)"}
  - {name: high_speed_turn, title: "High-speed turning: 2 m/s, yaw rate switched from -2 to +2 rad/s", group: limits,
     args: "--gait trot --duration 10 --timeline 0:1:0:0,1.5:2:0:0,3.5:2:0:-2,6:2:0:2,8.5:2:0:0",
     pass: ["not fell", "yaw_rate_rmse <= 0.5"], show: [vx_rmse, yaw_rate_rmse, max_abs_roll_deg, max_abs_pitch_deg],
     thesis: "high-speed turning heuristic (4.2, Fig. 4-9); the robot turns at speed"}

# Figures (docs/plots/*.png) and the runs they are drawn from.
plots:
  grf: {experiment: trot_in_place, from_s: 5.0, cycles: 3, period_s: 0.5}        # Fig. 5-8
  footsteps: {experiment: velocity_steps, at_vx: 1.4}                             # Fig. 5-9 (needs --plan-trace)
  velocity: {experiment: velocity_steps}                                          # Fig. 5-10
  turn_rate: {experiment: turn_2rad}                                              # Fig. 5-11
  solve_time: {standing: stand_10s, trotting: velocity_steps, disturbances: push_three}   # Fig. 6-13
  solve_rate: {group: rate}                                                       # stability vs rate
  push_states: {experiment: push_yaw_trot, before_s: 0.5, after_s: 2.5}           # cf. Fig. 6-7, while trotting
