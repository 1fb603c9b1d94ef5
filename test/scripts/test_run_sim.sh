#!/usr/bin/env bash
# scripts/run_sim.sh orchestration, with stand-ins for the simulator, leg boards and controller
# (test/scripts/standin_process.py) and the real cheetah-operator: start order, READY waits and their
# timeout, missing binaries, a process dying mid-run, Ctrl-C, a process ignoring SIGTERM, the summary JSON,
# --log, four leg-board processes, the loop and simulator timing from their STATS lines, bad priorities and
# CPU lists refused, and that nothing is left running afterwards.
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
BUILD="${BUILD:-build}"
OPERATOR="$ROOT/$BUILD/bin/cheetah-operator"
if [[ ! -x "$OPERATOR" || ! -d "$ROOT/$BUILD/lcmtypes/python/cheetah" ]]; then
    echo "SKIP run_sim: needs $BUILD/bin/cheetah-operator and the Python types (make BUILD=$BUILD)"
    exit 0
fi
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
FAKE="$TMP/build"
mkdir -p "$FAKE/bin"
for p in sim legboard ctrl; do ln -s "$ROOT/test/scripts/standin_process.py" "$FAKE/bin/cheetah-$p"; done
ln -s "$OPERATOR" "$FAKE/bin/cheetah-operator"
ln -s "$ROOT/$BUILD/lcmtypes" "$FAKE/lcmtypes"
PORT=$((20000 + RANDOM % 20000))
URL="udpm://239.255.76.67:$PORT?ttl=0"   # a port of its own: other tests may run
cat > "$TMP/short.yaml" <<'YAML'
duration: 1.6
timeline:
  - {t: 0.0, mode: stand_up}
  - {t: 0.3, mode: locomotion, gait: trot}
  - {t: 0.5, vx: 0.5}
YAML
export RUN_SIM_STOP_TIMEOUT=1
export STANDIN_ARGS_LOG="$TMP/args.log"

check() { if eval "$2"; then echo "PASS $1"; else echo "FAIL $1"; echo "    condition: $2"; [[ -n "${3:-}" ]] && sed 's/^/    /' "$3" | tail -n 15; fi; }
json() { python3 -c "import json,sys; d=json.load(open('$1')); print(d$2)" 2>/dev/null; }
nothing_left() { ! pgrep -f "$FAKE/bin" >/dev/null; }
run() {  # run NAME ARGS...: stdout to $TMP/NAME.out, stderr to $TMP/NAME.err, status in $TMP/NAME.rc
    local name="$1"; shift
    bash scripts/run_sim.sh --build "$FAKE" --lcm-url "$URL" --run-dir "$TMP/run_$name" --ready-timeout 10 "$@" \
        > "$TMP/$name.out" 2> "$TMP/$name.err"
    echo $? > "$TMP/$name.rc"
}

# 1. A normal run: the script ends the run, the summary says what the stand-ins did.
run ok --script "$TMP/short.yaml" --json
check ok_exit_0 '[[ $(cat $TMP/ok.rc) == 0 ]]' "$TMP/ok.err"
check ok_one_json_object 'json $TMP/ok.out "[\"processes_ok\"]" | grep -qx True' "$TMP/ok.out"
check ok_not_fallen 'json $TMP/ok.out "[\"fell\"]" | grep -qx False'
check ok_distance_matches_0.5mps_for_1.1s 'awk -v d=$(json $TMP/ok.out "[\"distance_m\"]") "BEGIN{exit !(d > 0.35 && d < 0.9)}"'
check ok_tracking_and_status 'awk -v r=$(json $TMP/ok.out "[\"vx_rmse_steady\"]") -v h=$(json $TMP/ok.out "[\"rpc_rate_hz_median\"]") "BEGIN{exit !(r < 0.1 && h == 40)}"'
# The loop's and the simulator's timing come from the STATS lines the processes print at exit.
check ok_loop_timing_from_stats '[[ $(json $TMP/ok.out "[\"ticks\"]") == 1000 && $(json $TMP/ok.out "[\"deadline_misses\"]") == 3 && $(json $TMP/ok.out "[\"deadline_miss_fraction\"]") == 0.003 && $(json $TMP/ok.out "[\"lateness_us_p99\"]") == 45.0 ]]' "$TMP/ok.out"
check ok_sim_timing_from_stats '[[ $(json $TMP/ok.out "[\"sim_lateness_us_p99\"]") == 33.0 && $(json $TMP/ok.out "[\"sim_steps\"]") -gt 50 ]]' "$TMP/ok.out"
check ok_host_steal_reported 'json $TMP/ok.out "[\"host_steal_ms\"]" | grep -qE "^[0-9]+$"' "$TMP/ok.out"
check ok_realtime_priorities_passed 'grep -q "^ctrl --can udp:can0 .*--rt-priority 90 --solver-priority 0" $TMP/args.log || ! chrt -f 1 true 2>/dev/null' "$TMP/args.log"
check ok_start_order 'sed -n "s/^run_sim.sh: \([a-z_-]*\) ready.*/\1 ready/p" $TMP/ok.err | tr "\n" " " | grep -q "run_summary ready cheetah-sim ready cheetah-legboard ready cheetah-ctrl ready cheetah-operator ready"' "$TMP/ok.err"
check ok_logs_kept 'for f in cheetah-sim cheetah-legboard cheetah-ctrl cheetah-operator; do grep -q "^READY" $TMP/run_ok/$f.log || exit 1; done'
check ok_operator_sent_final_stand 'grep -q "sent stop-and-stand" $TMP/run_ok/cheetah-operator.log'
check ok_flags_passed 'grep -q "^legboard --leg all --can udp:can0,udp:can1,udp:can2,udp:can3 --lcm-url" $TMP/args.log && grep -q "^ctrl --can udp:can0" $TMP/args.log'
# The motors' link on the bus's port + 1, for the simulator and the boards only.
PLANT="${URL/:$PORT/:$((PORT + 1))}"
check ok_plant_url_own_port 'grep -q -- "^sim .*--plant-url $PLANT" $TMP/args.log && grep -q -- "^legboard .*--plant-url $PLANT" $TMP/args.log && ! grep -q -- "^ctrl .*--plant-url" $TMP/args.log' "$TMP/args.log"
check ok_nothing_left nothing_left

# 2. A missing binary is named before anything starts.
mv "$FAKE/bin/cheetah-ctrl" "$FAKE/bin/cheetah-ctrl.off"
run missing --script "$TMP/short.yaml"
mv "$FAKE/bin/cheetah-ctrl.off" "$FAKE/bin/cheetah-ctrl"
check missing_binary_named '[[ $(cat $TMP/missing.rc) == 1 ]] && grep -q "cheetah-ctrl is missing" $TMP/missing.err' "$TMP/missing.err"
check missing_starts_nothing '[[ ! -e $TMP/run_missing/cheetah-sim.log ]]'

# 3. A process that never says READY: the timeout names it, the ones already started are stopped.
STANDIN_FAULT=legboard:noready run noready --script "$TMP/short.yaml" --ready-timeout 1.5
check noready_named '[[ $(cat $TMP/noready.rc) == 1 ]] && grep -q "cheetah-legboard did not print READY within 1.5 s" $TMP/noready.err' "$TMP/noready.err"
check noready_nothing_left nothing_left

# 4. The controller dies mid-run: the run stops, the summary says processes_ok false.
STANDIN_FAULT=ctrl:crash run crash --script "$TMP/short.yaml" --json --duration 20
check crash_reported '[[ $(cat $TMP/crash.rc) == 3 ]] && grep -q "cheetah-ctrl exited during the run (status 3)" $TMP/crash.err' "$TMP/crash.err"
check crash_processes_not_ok 'json $TMP/crash.out "[\"processes_ok\"]" | grep -qx False'
check crash_nothing_left nothing_left

# 5. Ctrl-C (SIGINT to the script) mid-run stops everything and still summarises.
( exec bash scripts/run_sim.sh --build "$FAKE" --lcm-url "$URL" --run-dir "$TMP/run_int" --duration 60 \
    > "$TMP/int.out" 2> "$TMP/int.err" ) &
sub=$!
for _ in $(seq 100); do grep -q "cheetah-ctrl ready" "$TMP/int.err" 2>/dev/null && break; sleep 0.1; done
sleep 0.5
kill -INT $sub
wait $sub
echo $? > "$TMP/int.rc"
check sigint_stops_and_summarises '[[ $(cat $TMP/int.rc) == 0 ]] && grep -q "run ended: interrupted" $TMP/int.err && grep -q "run summary" $TMP/int.out' "$TMP/int.err"
check sigint_nothing_left nothing_left

# 6. A process that ignores SIGTERM is killed after the stop timeout and counted as not clean.
STANDIN_FAULT=sim:ignoreterm run ignore --script "$TMP/short.yaml" --json
check ignoreterm_killed '[[ $(cat $TMP/ignore.rc) == 3 ]] && grep -q "cheetah-sim did not exit within 1 s of SIGTERM" $TMP/ignore.err' "$TMP/ignore.err"
check ignoreterm_nothing_left nothing_left

# 7. The robot falls: the summary says so and the exit status is 4.
STANDIN_FAULT=sim:fall run fall --script "$TMP/short.yaml" --json
check fall_detected '[[ $(cat $TMP/fall.rc) == 4 ]] && json $TMP/fall.out "[\"fell\"]" | grep -qx True' "$TMP/fall.err"

# 7b. The legs never answer (the boards out of reach): every process exits 0, yet the run is a failure with
#     the reason, never "ok".
STANDIN_FAULT=ctrl:nolegs run nolegs --script "$TMP/short.yaml" --json
check nolegs_fails_with_reason '[[ $(cat $TMP/nolegs.rc) == 3 ]] && json $TMP/nolegs.out "[\"processes_ok\"]" | grep -qx True && json $TMP/nolegs.out "[\"ok\"]" | grep -qx False && grep -q "run FAILED: leg(s) FR FL BR BL never answered" $TMP/nolegs.err' "$TMP/nolegs.err"
check nolegs_nothing_left nothing_left

# 8. Four leg-board processes, lockstep, lcm-logger recording: the summary comes from the log.
: > "$TMP/args.log"
run log --script "$TMP/short.yaml" --json --log --legboards 4 --lockstep --can udp:bus8@17620
check log_run_ok '[[ $(cat $TMP/log.rc) == 0 ]]' "$TMP/log.err"
check log_recorded '[[ -s $TMP/run_log/run.lcmlog ]] && [[ $(json $TMP/log.out "[\"counts\"][\"SIM_TRUTH\"]") -gt 100 ]]' "$TMP/log.out"
check four_legboards 'grep -q "^legboard --leg FR --can udp:bus8@17620 " $TMP/args.log && grep -q "^legboard --leg BL --can udp:bus11@17623 " $TMP/args.log && [[ $(grep -c "^legboard --leg" $TMP/args.log) == 4 ]]' "$TMP/args.log"
check can_address_to_ctrl 'grep -q "^ctrl --can udp:bus8@17620 " $TMP/args.log' "$TMP/args.log"
check lockstep_passed 'grep -q "^sim --lcm-url .* --lockstep" $TMP/args.log' "$TMP/args.log"
check log_nothing_left nothing_left

# 9. Bad usage is refused before anything starts.
run usage --duration abc
check bad_duration_refused '[[ $(cat $TMP/usage.rc) == 2 ]] && grep -q "duration" $TMP/usage.err' "$TMP/usage.err"
run usage2 --script /nonexistent.yaml
check missing_script_refused '[[ $(cat $TMP/usage2.rc) == 2 ]]' "$TMP/usage2.err"
run usage3 --duration 1 --can carrier-pigeon
check bad_can_refused '[[ $(cat $TMP/usage3.rc) == 2 ]] && grep -q "carrier-pigeon" $TMP/usage3.err' "$TMP/usage3.err"
run usage4 --duration 1 --solver-priority 120
check bad_priority_refused '[[ $(cat $TMP/usage4.rc) == 2 ]] && grep -q "solver-priority" $TMP/usage4.err' "$TMP/usage4.err"
run usage5 --duration 1 --sim-cpu one
check bad_cpu_list_refused '[[ $(cat $TMP/usage5.rc) == 2 ]] && grep -q "sim-cpu" $TMP/usage5.err' "$TMP/usage5.err"
