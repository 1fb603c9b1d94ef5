#!/usr/bin/env bash
# The multi-process simulation on the wall clock: scripts/run_sim.sh without --lockstep, with its default
# priorities (docs/multiprocess.md, "Real time on two cores"): stand up, trot 4 s at up to 0.5 m/s, stand.
# Checks: every process exits cleanly, the robot does not fall, the solver thread kept delivering plans, the
# summary listener kept up with the simulator, and the 1 kHz loop missed under 0.1% of its deadlines, with
# the loop's and the simulator's p99 lateness in the summary.  A miss count over 0.1% is a SKIP rather than
# a FAIL only when the hypervisor measurably took CPU from this machine during the run (host_steal_ms over
# 20 ms): a stalled virtual machine stalls every process, whatever its priority.  A leg board frozen while
# the robot stands puts it in damping after 20 ms.  Then the same stack without the right to SCHED_FIFO (root without CAP_SYS_NICE, through setpriv): a note says so and the run
# still works.  About 35 s; scripts/run_tests.py runs the shell tests one at a time, so no other test of
# `make test` shares the cores with these runs.
set -u
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
BUILD="${BUILD:-build}"
BIN="$ROOT/$BUILD/bin"
for exe in cheetah-ctrl cheetah-sim cheetah-legboard cheetah-operator; do
    if [[ ! -x "$BIN/$exe" || ! -d "$ROOT/$BUILD/lcmtypes/python/cheetah" ]]; then
        echo "SKIP realtime: needs $BUILD/bin/$exe and the Python types (make BUILD=$BUILD)"; exit 0
    fi
done
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
PORT=$((20000 + RANDOM % 20000))
URL="udpm://239.255.76.67:$PORT?ttl=0"
CANBASE=$((30000 + RANDOM % 20000))
check() { if eval "$2"; then echo "PASS $1"; else echo "FAIL $1"; echo "    condition: $2"; [[ -n "${3:-}" ]] && sed 's/^/    /' "$3" | tail -n 15; fi; }
json() { python3 -c "import json,sys; d=json.load(open('$1')); print(d$2)" 2>/dev/null; }
nothing_left() { ! pgrep -f -- "239.255.76.67:$PORT" > /dev/null; }
run() {  # run NAME [PREFIX...] -- run_sim.sh ARGS...
    local name="$1"; shift
    local prefix=()
    while [[ "$1" != "--" ]]; do prefix+=("$1"); shift; done
    shift
    "${prefix[@]}" bash scripts/run_sim.sh --build "$BUILD" --lcm-url "$URL" --run-dir "$TMP/run_$name" --json \
        --can "udp:rt0@$CANBASE" "$@" > "$TMP/$name.json" 2> "$TMP/$name.err"
    echo $? > "$TMP/$name.rc"
}
cat > "$TMP/trot.yaml" <<'YAML'
duration: 9.0
timeline:
  - {t: 0.0, mode: stand_up}
  - {t: 2.0, mode: stand}
  - {t: 2.5, mode: locomotion, gait: trot}
  - {t: 3.0, vx: 0.5, ramp: 0.5}
  - {t: 6.5, vx: 0.0, ramp: 0.5}
  - {t: 8.0, mode: stand, gait: stand}
YAML

# 1. With the default priorities.
run trot -- --script "$TMP/trot.yaml"
J="$TMP/trot.json"
CTRL_LOG="$TMP/run_trot/cheetah-ctrl.log"
check rt_processes_ok 'json $J "[\"processes_ok\"]" | grep -qx True' "$TMP/trot.err"
# A check of the robot's outcome that fails while the hypervisor took over 5 % of the run's CPU time
# (host_steal_ms > 500 in a 10 s run: stalls of every process, whatever its priority) is a SKIP that says so,
# as the deadline check below is for 20 ms.
check_unless_stolen() {  # NAME CONDITION LOG RUN_JSON
    local steal; steal="$(json "$4" '["host_steal_ms"]')"
    if ! eval "$2" && [[ -n "$steal" ]] && (( steal > 500 )); then
        echo "SKIP $1: failed while the hypervisor took $steal ms of CPU during the run (fell: $(json "$4" '["fell"]') $(json "$4" '["fall_reason"]'), RPC median $(json "$4" '["rpc_rate_hz_median"]') Hz)"
    else
        check "$1" "$2" "$3"
    fi
}
check_unless_stolen rt_did_not_fall 'json $J "[\"fell\"]" | grep -qx False' "$CTRL_LOG" "$J"
check_unless_stolen rt_plans_flowed 'awk -v r="$(json $J "[\"rpc_rate_hz_median\"]")" "BEGIN{exit !(r >= 20)}"' "$CTRL_LOG" "$J"
# The listener (at the tools' priority) saw nearly every SIM_TRUTH sample (100 Hz of simulator time).
check rt_summary_kept_up 'awk -v n="$(json $J "[\"counts\"][\"SIM_TRUTH\"]")" -v s="$(json $J "[\"sim_time_s\"]")" "BEGIN{exit !(n >= 0.9 * 100 * s)}"' "$J"
check rt_timing_reported 'for k in ticks lateness_us_p50 lateness_us_p99 lateness_us_max sim_lateness_us_p99 host_steal_ms; do json $J "[\"$k\"]" | grep -qE "^[0-9.]+$" || exit 1; done' "$J"
ticks="$(json $J '["ticks"]')"; misses="$(json $J '["deadline_misses"]')"; steal="$(json $J '["host_steal_ms"]')"
timing="$misses misses of $ticks ticks, loop lateness p99 $(json $J '["lateness_us_p99"]') us max $(json $J '["lateness_us_max"]') us, simulator p99 $(json $J '["sim_lateness_us_p99"]') us, host steal $steal ms"
if ! grep -q "control loop: SCHED_FIFO priority" "$CTRL_LOG"; then
    echo "SKIP rt_deadline_misses_below_0.1pct: no SCHED_FIFO on this machine ($timing)"
elif [[ -n "$ticks" && -n "$misses" ]] && (( misses * 1000 < ticks )); then
    echo "PASS rt_deadline_misses_below_0.1pct ($timing)"
elif [[ -n "$steal" ]] && (( steal > 20 )); then
    echo "SKIP rt_deadline_misses_below_0.1pct: the hypervisor took $steal ms of CPU during the run ($timing)"
else
    echo "FAIL rt_deadline_misses_below_0.1pct ($timing)"; grep -v "^READY" "$CTRL_LOG" | tail -n 8 | sed 's/^/    /'
fi
check rt_nothing_left nothing_left

# 2. A leg board frozen (SIGSTOP) while the loop runs on time: damping after 20 ms of the loop's running time,
#    the silence timeouts' clock (a stall of the controller's own host does not count on it; a board's does).
cat > "$TMP/balance.yaml" <<'YAML'
duration: 6.0
timeline:
  - {t: 0.0, mode: stand_up}
  - {t: 2.0, mode: stand}
YAML
wait_for() { local i; for (( i = 0; i < $3 * 10; i++ )); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done; return 1; }
( wait_for "$TMP/run_frozen/cheetah-ctrl.log" "mode stand$" 60 && sleep 0.5 &&
  b="$(pgrep -f -- "cheetah-legboard --leg all --can udp:rt0@$CANBASE" | head -1)" && kill -STOP "$b" && sleep 1 && kill -CONT "$b" ) &
run frozen -- --script "$TMP/balance.yaml"
wait
silent_ms="$(sed -n 's/.*leg [A-Z]* silent for \([0-9]*\) ms: damping.*/\1/p' "$TMP/run_frozen/cheetah-ctrl.log" | head -1)"
FROZEN_LOG="$TMP/run_frozen/cheetah-ctrl.log"; [[ -f "$FROZEN_LOG" ]] || FROZEN_LOG="$TMP/frozen.err"  # did not start: why
check frozen_board_damping_after_20ms '[[ -n "$silent_ms" ]] && (( silent_ms >= 20 && silent_ms <= 30 ))' "$FROZEN_LOG"
check frozen_nothing_left nothing_left

# 3. Without the right to SCHED_FIFO: a note, then the same stack at normal priority (standing only: on a
#    loaded machine a trot at normal priority is not expected to hold).
if [[ $(id -u) == 0 ]] && command -v setpriv > /dev/null && setpriv --bounding-set=-sys_nice true 2>/dev/null; then
    cat > "$TMP/stand.yaml" <<'YAML'
duration: 3.0
timeline:
  - {t: 0.0, mode: stand_up}
  - {t: 2.0, mode: stand}
YAML
    run nofifo setpriv --inh-caps=-sys_nice --bounding-set=-sys_nice -- --script "$TMP/stand.yaml"
    check nofifo_note 'grep -q "SCHED_FIFO not permitted here" $TMP/nofifo.err && grep -q "control loop: SCHED_FIFO not asked for" $TMP/run_nofifo/cheetah-ctrl.log' "$TMP/nofifo.err"
    check_unless_stolen nofifo_runs_anyway '[[ $(cat $TMP/nofifo.rc) == 0 ]] && json $TMP/nofifo.json "[\"processes_ok\"]" | grep -qx True && json $TMP/nofifo.json "[\"fell\"]" | grep -qx False' "$TMP/nofifo.err" "$TMP/nofifo.json"
    check nofifo_nothing_left nothing_left
else
    echo "SKIP nofifo: needs root and setpriv to take CAP_SYS_NICE away"
fi
