#!/usr/bin/env bash
# cheetah-operator end to end on LCM: a script runs and ends by itself, OPERATOR_CMD arrives at 50 Hz
# (counted over the run, with a tolerance: not a timing test), seq rises by one, values are clamped to the
# limits, the last commands are stop-and-stand, --sim-time follows the simulator clock, bad scripts and
# options are refused with one clear line and a non-zero status.
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
BUILD="${BUILD:-build}"
OP="$ROOT/$BUILD/bin/cheetah-operator"
if [[ ! -x "$OP" || ! -d "$ROOT/$BUILD/lcmtypes/python/cheetah" ]]; then
    echo "SKIP operator: needs $BUILD/bin/cheetah-operator and the Python types (make BUILD=$BUILD)"
    exit 0
fi
export PYTHONPATH="$ROOT/$BUILD/lcmtypes/python${PYTHONPATH:+:$PYTHONPATH}"
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
URL="udpm://239.255.76.67:$((20000 + RANDOM % 20000))?ttl=0"
check() { if eval "$2"; then echo "PASS $1"; else echo "FAIL $1"; echo "    condition: $2"; [[ -n "${3:-}" ]] && sed 's/^/    /' "$3" | tail -n 12; fi; }

cat > "$TMP/run.yaml" <<'YAML'
duration: 3.0
timeline:
  - {t: 0.0, mode: stand_up}
  - {t: 0.5, mode: locomotion, gait: trot}
  - {t: 1.0, vx: 3.0, yaw_rate: -9.0}      # beyond the limits: must arrive clamped (1.5 and -1.5)
  - {t: 2.0, vx: 0.5, ramp: 0.5, yaw_rate: 0.0}
YAML

# The listener: records every OPERATOR_CMD until the operator has exited (it is told by a file).
cat > "$TMP/listen.py" <<'PY'
import json, os, select, sys, time
import lcm
from cheetah import operator_command_t, sim_truth_t
url, out, done_flag, sim_rate = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
lc = lcm.LCM(url)
rows, state = [], {"sim_us": 0}
def on_cmd(_, data):
    m = operator_command_t.decode(data)
    rows.append({"seq": m.seq, "vx": m.v_des_B[0], "yaw": m.yaw_rate_des, "mode": m.mode, "gait": m.gait,
                 "estop": m.estop, "utime": m.utime, "sim_us": state["sim_us"]})
lc.subscribe("OPERATOR_CMD", on_cmd)
print("listening", flush=True)
t_next, t_end = time.monotonic(), None
while True:
    r, _, _ = select.select([lc.fileno()], [], [], 0.005)
    if r:
        lc.handle()
    now = time.monotonic()
    if sim_rate > 0 and now >= t_next:   # a simulator clock running at sim_rate x wall time
        t_next += 0.01
        state["sim_us"] += int(10000 * sim_rate)
        m = sim_truth_t(); m.utime = state["sim_us"]; m.quat_WB = [1.0, 0.0, 0.0, 0.0]
        lc.publish("SIM_TRUTH", m.encode())
    if t_end is None and os.path.exists(done_flag):
        t_end = now + 0.3
    if t_end is not None and now > t_end:
        break
json.dump(rows, open(out, "w"))
PY

py_check() { python3 -c "import json,sys; r=json.load(open('$1')); sys.exit(0 if ($2) else 1)"; }

run_with_listener() {  # NAME SIM_RATE OPERATOR-ARGS...
    local name="$1" rate="$2"; shift 2
    python3 "$TMP/listen.py" "$URL" "$TMP/$name.json" "$TMP/$name.done" "$rate" > "$TMP/$name.listen" 2>&1 &
    local lpid=$!
    for _ in $(seq 50); do grep -q listening "$TMP/$name.listen" 2>/dev/null && break; sleep 0.1; done
    timeout 40 "$OP" --lcm-url "$URL" "$@" > "$TMP/$name.out" 2> "$TMP/$name.err" &
    local opid=$!
    echo $opid > "$TMP/$name.pid"
    wait $opid
    echo $? > "$TMP/$name.rc"
    touch "$TMP/$name.done"
    wait $lpid
}

run_with_listener plain 0 --script "$TMP/run.yaml"
R="$TMP/plain.json"
check script_ends_by_itself_exit_0 '[[ $(cat $TMP/plain.rc) == 0 ]]' "$TMP/plain.err"
check ready_line 'grep -q "^READY cheetah-operator" $TMP/plain.out' "$TMP/plain.out"
# 3 s at 50 Hz = 150 messages plus 10 final ones; +-10% for scheduling on a loaded machine.
check rate_50hz_counted 'py_check $R "145 <= len(r) <= 176"' "$TMP/plain.err"
check seq_increasing_by_one 'py_check $R "len(r) > 0 and all(b[\"seq\"] == a[\"seq\"] + 1 for a, b in zip(r, r[1:])) and r[0][\"seq\"] == 0"'
check vx_clamped_to_1.5 'py_check $R "max(x[\"vx\"] for x in r) == 1.5 and min(x[\"yaw\"] for x in r) == -1.5"'
check ramp_passes_between 'py_check $R "any(0.5 < x[\"vx\"] < 1.5 for x in r)"'
check modes_in_order 'py_check $R "r[0][\"mode\"] == 1 and any(x[\"mode\"] == 3 and x[\"gait\"] == \"trot\" for x in r)"'
check final_stop_and_stand 'py_check $R "all(x[\"mode\"] == 2 and x[\"vx\"] == 0 and x[\"gait\"] == \"stand\" for x in r[-10:])"'
check utime_is_wall_clock 'py_check $R "abs(r[-1][\"utime\"] * 1e-6 - __import__(\"time\").time()) < 60"'

# --sim-time: the script follows a simulator clock running at half speed, so the vx step at script time
# 1.0 s appears only once the published sim clock has passed 1.0 s.
cat > "$TMP/sim.yaml" <<'YAML'
duration: 1.5
timeline:
  - {t: 0.0, mode: locomotion, gait: trot}
  - {t: 1.0, vx: 0.4}
YAML
run_with_listener simtime 0.5 --script "$TMP/sim.yaml" --sim-time
S="$TMP/simtime.json"
check simtime_exit_0 '[[ $(cat $TMP/simtime.rc) == 0 ]]' "$TMP/simtime.err"
check simtime_step_after_sim_1s 'py_check $S "[x for x in r if x[\"vx\"] > 0] and min(x[\"sim_us\"] for x in r if x[\"vx\"] > 0) >= 0.98e6"'
check simtime_longer_than_wall 'py_check $S "len(r) > 1.3 * 1.5 * 50"'

# Refusals: one line naming the problem, non-zero status, nothing published.
printf 'timeline:\n  - {t: 0.0, mode: stand_up}\n  - {t: 1.0, vx: .nan}\n' > "$TMP/nan.yaml"
"$OP" --lcm-url "$URL" --script "$TMP/nan.yaml" > "$TMP/nan.out" 2> "$TMP/nan.err"; rc=$?
check nan_script_refused '[[ $rc == 1 ]] && grep -q "nan.yaml:3: key .vx.: NaN is not allowed" $TMP/nan.err && [[ $(wc -l < $TMP/nan.err) == 1 ]] && ! grep -q READY $TMP/nan.out' "$TMP/nan.err"
printf 'vx: {min: -1, max: .inf}\n' > "$TMP/lim.yaml"
"$OP" --lcm-url "$URL" --script "$TMP/run.yaml" --limits "$TMP/lim.yaml" 2> "$TMP/lim.err" > /dev/null; rc=$?
check bad_limits_refused '[[ $rc == 1 ]] && grep -q "key .vx.max.: infinite" $TMP/lim.err' "$TMP/lim.err"
"$OP" --lcm-url "bogus://x" --script "$TMP/run.yaml" 2> "$TMP/url.err" > /dev/null; rc=$?
check bad_url_refused '[[ $rc == 2 ]] && grep -q "lcm-url" $TMP/url.err' "$TMP/url.err"
"$OP" --lcm-url "$URL" --script "$TMP/run.yaml" --keyboard 2> "$TMP/two.err" > /dev/null; rc=$?
check two_sources_refused '[[ $rc == 2 ]]' "$TMP/two.err"
"$OP" --lcm-url "$URL" --gamepad /dev/input/js_nonexistent 2> "$TMP/pad.err" > /dev/null; rc=$?
check missing_gamepad_refused '[[ $rc == 1 ]] && grep -q "cannot open gamepad /dev/input/js_nonexistent" $TMP/pad.err' "$TMP/pad.err"

# SIGTERM mid-script: clean exit 0 after the final stand.
run_with_listener term 0 --script config/operator/demo.yaml &
for _ in $(seq 50); do grep -q READY "$TMP/term.out" 2>/dev/null && break; sleep 0.1; done
sleep 0.5
kill -TERM "$(pgrep -P "$(cat "$TMP/term.pid")")"   # the operator under `timeout`, by its PID
wait
T="$TMP/term.json"
check sigterm_clean_exit '[[ $(cat $TMP/term.rc) == 0 ]] && grep -q "stopped after" $TMP/term.err' "$TMP/term.err"
check sigterm_final_stand 'py_check $T "len(r) > 10 and all(x[\"mode\"] == 2 for x in r[-10:])"'
