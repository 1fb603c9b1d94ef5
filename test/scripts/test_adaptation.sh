#!/usr/bin/env bash
# The adaptation laws (thesis 4.33-4.34, docs/adaptation.md) in closed loop through cheetah-run: a robot whose
# trunk CoM is 5 cm forward of where the controller's model has it (config/experiments/robots/
# mini_cheetah_com_forward.yaml) trots at 1 m/s nose-down; with --adapt pitch the learned pitch compensation
# cancels most of that bias.  Same seed and a solve-time model (--rpc-solve-model 1.5:0.7), so both runs are
# deterministic.  Also: --adapt refuses a bad list (exit 2), the JSON fields exist without --adapt, and
# adapting a heuristic that is off is an error.
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
BUILD_DIR="${CHEETAH_BUILD:-$ROOT/${BUILD:-build}}"
RUN="$BUILD_DIR/bin/cheetah-run"
if [[ ! -x "$RUN" ]]; then
    echo "SKIP adaptation: needs $RUN (make)"
    exit 0
fi
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
ROBOT=config/experiments/robots/mini_cheetah_com_forward.yaml
ARGS=(--robot "$ROBOT" --gait trot --vx 1.0 --duration 8 --rpc-solve-model 1.5:0.7 --seed 1 --json)

"$RUN" "${ARGS[@]}" > "$WORK/off.json" 2> "$WORK/off.err"; rc_off=$?
"$RUN" "${ARGS[@]}" --adapt pitch > "$WORK/on.json" 2> "$WORK/on.err"; rc_on=$?
if [[ $rc_off == 0 && $rc_on == 0 ]] && python3 - "$WORK/off.json" "$WORK/on.json" <<'PY'
import json, sys
off, on = (json.load(open(p)) for p in sys.argv[1:3])
for k in ("adapted", "pitch_error_mean_rad", "pitch_error_std_rad", "step_error_mean_m"):
    assert k in off and k in on, k
assert off["adaptation"] == [] and on["adaptation"] == ["pitch"], (off["adaptation"], on["adaptation"])
assert off["adapted"]["pitch_a1"] == 0.02, off["adapted"]          # the heuristics file's value, untouched
assert on["adapted"]["cycles"] >= 8, on["adapted"]
assert on["adapted"]["pitch_a1"] < 0.0, on["adapted"]               # less nose-up compensation ... the bias
e_off, e_on = abs(off["pitch_error_mean_rad"]), abs(on["pitch_error_mean_rad"])
print(f"    pitch error mean: {off['pitch_error_mean_rad']:.4f} rad without, {on['pitch_error_mean_rad']:.4f} "
      f"with adaptation (a1 {on['adapted']['pitch_a1']:.4f} rad s/m)")
assert e_off > 0.03, e_off                                          # the bias is there ...
assert e_on < 0.5 * e_off, (e_on, e_off)                            # ... and adaptation removes most of it
PY
then
    echo "PASS adaptation_pitch_cancels_com_offset_bias"
else
    echo "FAIL adaptation_pitch_cancels_com_offset_bias (rc $rc_off / $rc_on)"
    sed 's/^/    /' "$WORK/off.err" "$WORK/on.err" | head -5
fi

for bad in "pich" "pitch,pitch" "pitch,"; do
    "$RUN" --adapt "$bad" --duration 0.1 --json > /dev/null 2> "$WORK/bad.err"; rc=$?
    name="cheetah_run_adapt_refuses_$(tr -c 'a-z0-9' _ <<<"$bad")"
    if [[ $rc == 2 ]] && head -1 "$WORK/bad.err" | grep -q -- '--adapt'; then
        echo "PASS $name"
    else
        echo "FAIL $name (rc $rc)"; sed 's/^/    /' "$WORK/bad.err" | head -3
    fi
done

"$RUN" --adapt pitch --heuristics none --duration 0.1 --json > "$WORK/off_h.json" 2> "$WORK/off_h.err"; rc=$?
if [[ $rc == 1 ]] && grep -q "orientation_compensation, which is off" "$WORK/off_h.err"; then
    echo "PASS cheetah_run_adapt_needs_its_heuristic"
else
    echo "FAIL cheetah_run_adapt_needs_its_heuristic (rc $rc)"; sed 's/^/    /' "$WORK/off_h.err" | head -3
fi
