#!/usr/bin/env bash
# Short closed-loop runs of the whole stack through cheetah-run (controller, simulator, leg boards, simulated
# solver latency), judged on simulator truth: stands, trots in place, trots 0.5 m/s within a tracking error
# bound, switches gait, stands-trots-stands, Cheetah 3 trots.  The runs and their criteria are in
# config/experiments/closed_loop.yaml; scripts/experiments.py runs them two at a time on the sweep engine, one
# seed each (make experiments runs 5), and prints the lines.
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
BUILD_DIR="${CHEETAH_BUILD:-$ROOT/${BUILD:-build}}"
if [[ ! -x "$BUILD_DIR/bin/cheetah-run" ]]; then
    echo "SKIP closed_loop: needs $BUILD_DIR/bin/cheetah-run (make)"
    exit 0
fi
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
python3 scripts/experiments.py --build "$BUILD_DIR" --config config/experiments/closed_loop.yaml \
    --work "$WORK" --jobs 2 --seeds 1 --pass-lines --no-report

# Bad input: one clear line, exit 1, and a JSON that says so (not zero metrics that read like a good run).
out="$("$BUILD_DIR/bin/cheetah-run" --controller "$WORK/none.yaml" --duration 1 --json 2>"$WORK/bad.err")"; rc=$?
if [[ $rc == 1 ]] && grep -q '^{"error": ".*none.yaml' <<<"$out" && [[ $(wc -l < "$WORK/bad.err") == 1 ]]; then
    echo "PASS cheetah_run_bad_config_reported"
else
    echo "FAIL cheetah_run_bad_config_reported (rc $rc)"; sed 's/^/    /' "$WORK/bad.err"
fi

# --hit refuses an unknown leg and an impulse out of range with one line and exit 2 (bad usage).
for bad in "1:XX:1:0" "1:FR:50:0" "1:FR:1"; do
    "$BUILD_DIR/bin/cheetah-run" --hit "$bad" --duration 0.1 --json > /dev/null 2>"$WORK/hit.err"; rc=$?
    if [[ $rc == 2 ]] && head -1 "$WORK/hit.err" | grep -q -- '--hit'; then
        echo "PASS cheetah_run_hit_refuses_${bad//:/_}"
    else
        echo "FAIL cheetah_run_hit_refuses_${bad//:/_} (rc $rc)"; sed 's/^/    /' "$WORK/hit.err" | head -3
    fi
done

# --rpc-solve-model: bad shapes and values, and together with a forced latency, are refused (exit 2) ...
for bad in "1.9" "-1:0.8" "1.9:x" "1.9:0.8 --rpc-latency-ms 20"; do
    # shellcheck disable=SC2086
    "$BUILD_DIR/bin/cheetah-run" --rpc-solve-model $bad --duration 0.1 --json > /dev/null 2>"$WORK/sm.err"; rc=$?
    name="cheetah_run_solve_model_refuses_$(tr -c 'a-z0-9' _ <<<"$bad")"
    if [[ $rc == 2 ]] && head -1 "$WORK/sm.err" | grep -q -- '--rpc-solve-model'; then
        echo "PASS $name"
    else
        echo "FAIL $name (rc $rc)"; sed 's/^/    /' "$WORK/sm.err" | head -3
    fi
done
# ... and with it every plan's solve time is the model's (base + iterations x per-iteration, none measured), so
# the run does not depend on the host's load: two runs give the same metrics.
a="$("$BUILD_DIR/bin/cheetah-run" --gait trot --vx 0.5 --duration 2.5 --rpc-solve-model 2:1 --seed 3 --json \
      --plan-trace "$WORK/sm.jsonl" 2>/dev/null)"
b="$("$BUILD_DIR/bin/cheetah-run" --gait trot --vx 0.5 --duration 2.5 --rpc-solve-model 2:1 --seed 3 --json 2>/dev/null)"
if python3 - "$a" "$b" "$WORK/sm.jsonl" <<'PY'
import json, sys
a, b = (json.loads(x) for x in sys.argv[1:3])
plans = [json.loads(l) for l in open(sys.argv[3])]
assert plans and all(abs(p["solve_ms"] - (2 + p["iterations"])) < 1e-6 for p in plans), plans[:2]
drop = ("real_time_factor",)
assert {k: v for k, v in a.items() if k not in drop} == {k: v for k, v in b.items() if k not in drop}, (a, b)
assert not a["fell"]
PY
then echo "PASS cheetah_run_solve_model_is_load_independent"; else echo "FAIL cheetah_run_solve_model_is_load_independent"; fi

# --heuristics (thesis Table 4.1 / App. C): a bad list is refused with one line naming the valid names, exit 2 ...
for bad in "bogus" "none,capture_point" "capture_point,capture_point" "translational_stepping,"; do
    "$BUILD_DIR/bin/cheetah-run" --heuristics "$bad" --duration 0.1 --json > "$WORK/h.out" 2>"$WORK/h.err"; rc=$?
    name="cheetah_run_heuristics_refuses_$(tr -c 'a-z0-9' _ <<<"$bad")"
    if [[ $rc == 2 && ! -s "$WORK/h.out" ]] && head -1 "$WORK/h.err" | grep -q -- '^cheetah-run: --heuristics: ' &&
       { [[ $bad == capture_point,capture_point ]] || head -1 "$WORK/h.err" | grep -q -- \
           '(valid: none, all, translational_stepping, in_place_turning, high_speed_turning, capture_point, orientation_compensation, periodic_orientation, height_compensation)$'; }; then
        echo "PASS $name"
    else
        echo "FAIL $name (rc $rc)"; sed 's/^/    /' "$WORK/h.err" | head -3
    fi
done
# ... the JSON says which were on (every heuristic by default, the file's shipped list), `all` is the default
# run bit for bit, and a list is reported in the file's order ...
run_h() { "$BUILD_DIR/bin/cheetah-run" --gait trot --vx 0.5 --duration 2.5 --rpc-latency-ms 20 --seed 2 --json "$@" 2>/dev/null; }
if python3 - "$(run_h)" "$(run_h --heuristics all)" "$(run_h --heuristics height_compensation,capture_point)" <<'PY'
import json, sys
default, every, two = (json.loads(x) for x in sys.argv[1:4])
names = ["translational_stepping", "in_place_turning", "high_speed_turning", "capture_point",
         "orientation_compensation", "periodic_orientation", "height_compensation"]
assert default["heuristics"] == names and every["heuristics"] == names, (default["heuristics"], every["heuristics"])
assert two["heuristics"] == ["capture_point", "height_compensation"], two["heuristics"]
measured = ("real_time_factor", "solve_ms_median", "solve_ms_p99")   # the solves' CPU time, not the outcome
same = lambda a, b: {k: v for k, v in a.items() if k not in measured} == {k: v for k, v in b.items() if k not in measured}
assert same(default, every), (default, every)
assert not same(default, two)   # the switches reach the controller
PY
then echo "PASS cheetah_run_heuristics_reported_in_json"; else echo "FAIL cheetah_run_heuristics_reported_in_json"; fi
# --heuristics-file: the parameters from another file without writing a controller file (the extraction's
# loop, docs/extraction.md).  A copy of the shipped file is the default run bit for bit; a file with other
# values reaches the controller; a missing file, another robot's file and an empty name are refused.
sed 's/^  a1: \[0.125, 0.125, 0.0\].*/  a1: [0.0, 0.0, 0.0]/' config/heuristics/mini_cheetah.yaml > "$WORK/no_step.yaml"
cp config/heuristics/mini_cheetah.yaml "$WORK/copy.yaml"
if python3 - "$(run_h)" "$(run_h --heuristics-file "$WORK/copy.yaml")" "$(run_h --heuristics-file "$WORK/no_step.yaml")" <<'PY'
import json, sys
default, copy, no_step = (json.loads(x) for x in sys.argv[1:4])
measured = ("real_time_factor", "solve_ms_median", "solve_ms_p99")
same = lambda a, b: {k: v for k, v in a.items() if k not in measured} == {k: v for k, v in b.items() if k not in measured}
assert same(default, copy), (default, copy)
assert not same(default, no_step) and no_step["heuristics"] == default["heuristics"], no_step
PY
then echo "PASS cheetah_run_heuristics_file_replaces_the_controller_files"; else echo "FAIL cheetah_run_heuristics_file_replaces_the_controller_files"; fi
for bad in missing other_robot empty; do
    case $bad in
        missing) arg="$WORK/no_such.yaml"; want_rc=1; want="no_such.yaml" ;;
        other_robot) arg=cheetah3; want_rc=1; want="--heuristics-file: .*cheetah3.yaml is for robot 'cheetah3', the run's robot is 'mini_cheetah'" ;;
        empty) arg=""; want_rc=2; want="^cheetah-run: --heuristics-file: expected a file name" ;;
    esac
    "$BUILD_DIR/bin/cheetah-run" --heuristics-file "$arg" --duration 0.1 > "$WORK/hf.out" 2>"$WORK/hf.err"; rc=$?
    if [[ $rc == "$want_rc" ]] && head -1 "$WORK/hf.err" | grep -q -- "$want"; then
        echo "PASS cheetah_run_heuristics_file_refuses_$bad"
    else
        echo "FAIL cheetah_run_heuristics_file_refuses_$bad (rc $rc)"; sed 's/^/    /' "$WORK/hf.err" | head -3
    fi
done
# --weight (the gain tuner's knob, docs/gains.md): the shipped values given explicitly are the default run bit for
# bit; another yaw-rate weight reaches the solver; a bad name, a wrong count or a negative value is bad usage.
# The prediction_* metrics (each plan's knots against the truth at their time) are there and plausible.
if python3 - "$(run_h)" "$(run_h --weight Q_thetadot=100,100,50 --weight R_force=0.03,0.03,0.03)" \
             "$(run_h --weight Q_thetadot=100,100,500)" <<'PY'
import json, sys
default, same_w, other = (json.loads(x) for x in sys.argv[1:4])
measured = ("real_time_factor", "solve_ms_median", "solve_ms_p99")
same = lambda a, b: {k: v for k, v in a.items() if k not in measured} == {k: v for k, v in b.items() if k not in measured}
assert same(default, same_w), (default, same_w)
assert not same(default, other), other
n = default["prediction_samples"]
assert n > 300, n   # plans at up to 100 Hz, their knots due within ~1 s of locomotion after the stand-up
assert 0 < default["prediction_vel_rmse"] < 0.5 and 0 < default["prediction_tilt_rmse_rad"] < 0.1, default
assert 0 < default["prediction_yaw_rate_rmse"] < 1.0 and 0 < default["prediction_height_rmse_m"] < 0.05, default
PY
then echo "PASS cheetah_run_weight_overrides_reach_the_solver"; else echo "FAIL cheetah_run_weight_overrides_reach_the_solver"; fi
for bad in "Q_x=1,2,3:expected one of Q_p" "Q_p=1,2:expected NAME=A,B,C" "Q_p=1,2,-3:finite and in \[0, 1e8\]" "=1,2,3:expected NAME"; do
    arg=${bad%%:*}; want=${bad#*:}
    "$BUILD_DIR/bin/cheetah-run" --weight "$arg" --duration 0.1 > "$WORK/w.out" 2>"$WORK/w.err"; rc=$?
    if [[ $rc == 2 ]] && head -1 "$WORK/w.err" | grep -q -- "--weight: .*$want"; then
        echo "PASS cheetah_run_weight_refuses_${arg//[^A-Za-z0-9]/_}"
    else
        echo "FAIL cheetah_run_weight_refuses_${arg//[^A-Za-z0-9]/_} (rc $rc)"; sed 's/^/    /' "$WORK/w.err" | head -3
    fi
done
# ... and with none (the base case 4.20: feet under the hips, level body, nominal height) the robot still stands
# and trots at 0.5 m/s, 3 seeds each, on the criteria of closed_loop_stands and closed_loop_trots_0.5mps.
for seed in 1 2 3; do
    for what in stand trot; do
        if [[ $what == stand ]]; then args=(--gait stand --duration 3); else args=(--gait trot --vx 0.5 --duration 6); fi
        out="$("$BUILD_DIR/bin/cheetah-run" "${args[@]}" --rpc-latency-ms 20 --seed "$seed" --heuristics none --json \
               2>"$WORK/none.err")"; rc=$?
        if [[ $rc == 0 ]] && python3 - "$what" "$out" <<'PY'
import json, sys
what, m = sys.argv[1], json.loads(sys.argv[2])
assert m["heuristics"] == [] and not m["fell"], m
if what == "stand":
    assert max(m["max_abs_roll_deg"], m["max_abs_pitch_deg"]) <= 5 and m["distance_m"] <= 0.05, m
else:
    assert m["vx_rmse"] <= 0.15 and m["vy_rmse"] <= 0.15 and m["distance_m"] >= 1.0, m
PY
        then echo "PASS cheetah_run_heuristics_none_${what}s_seed_$seed"
        else echo "FAIL cheetah_run_heuristics_none_${what}s_seed_$seed (rc $rc): $out"; sed 's/^/    /' "$WORK/none.err" | head -3
        fi
    done
done
# Standing up on a 10 deg slope facing uphill, across it and downhill (two seeds): the joint-space stand-up
# tipped the robot over its downhill feet across the slope and facing down (4 of 4 fell before the tilt
# handover of stand_up.handover_tilt); the body stays within 15 deg.  (Across the slope it still drifts
# downhill, 0.47 m in 4 s: docs/controller.md, "Stand-up".)
for yaw in 0 90 180; do
    printf 'name: slope_yaw\nterrain: {type: slope, slope_deg: 10.0}\nground: {mu: 0.6}\ninitial: {yaw_deg: %s}\nsensors: {accel_noise_std: 0.03, gyro_noise_std: 0.002, quat_noise_std_rad: 0.001, q_noise_std_rad: 0.0001, qd_noise_std_rad_s: 0.02}\n' "$yaw" \
        > "$WORK/slope_$yaw.yaml"
    for seed in 1 2; do
        out="$("$BUILD_DIR/bin/cheetah-run" --gait stand --duration 4 --rpc-latency-ms 10 --seed "$seed" \
               --scenario "$WORK/slope_$yaw.yaml" --json 2>"$WORK/slope.err")"; rc=$?
        if [[ $rc == 0 ]] && python3 -c "
import json, sys
m = json.loads(sys.argv[1])
assert not m['fell'] and max(m['max_abs_roll_deg'], m['max_abs_pitch_deg']) <= 15, m
" "$out"; then echo "PASS stands_up_on_10deg_slope_yaw_${yaw}_seed_$seed"
        else echo "FAIL stands_up_on_10deg_slope_yaw_${yaw}_seed_$seed (rc $rc): $out"; sed 's/^/    /' "$WORK/slope.err" | head -3
        fi
    done
done
