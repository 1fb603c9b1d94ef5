#!/usr/bin/env bash
# run_sim.sh: the multi-process simulation.  Starts cheetah-sim, the leg boards, cheetah-ctrl and the
# operator in that order, waits for each one's READY line, keeps their logs in a run folder, stops all of
# them by PID at the end, on error or on Ctrl-C, and prints a summary of the run.
#
# usage: scripts/run_sim.sh [options]
#   --script FILE        operator script (YAML timeline); the run ends when the script does
#   --keyboard           drive from this terminal (the operator runs in the foreground; q quits)
#   --duration S         stop after S seconds of wall time (needed without --script/--keyboard)
#   --lockstep           the simulator waits for the leg boards every step, the boards wait for the
#                        controller's commands, the controller ticks on the simulator clock; the script
#                        follows sim time
#   --log                record every channel with lcm-logger into the run folder (run.lcmlog; the
#                        motors' link, when it has its own URL, into plant.lcmlog)
#   --lcm-url URL        default udpm://239.255.76.67:7667?ttl=0 (this host only)
#   --plant-url URL|same the simulator <-> leg board link (SIM_LEG_*, LEG_TORQUE_*, 8 messages per
#                        step): default the --lcm-url's port + 1, so that the controller, the operator and
#                        the tools do not receive it (on the robot these are the motors' wires); same: one
#                        URL for everything, as before
#   --can MODE           the CAN transport between the controller and the leg boards: fallback (default:
#                        UDP loopback buses udp:can0..can3, works on any kernel), socketcan (vcan0..vcan3,
#                        see docs/vcan.md), or a first-bus address such as socketcan:can0 or udp:can4@17610
#                        (legs FR, FL, BR, BL take it and the next three numbers)
#   --legboards N        1: one `cheetah-legboard --leg all` (default); 4: one process per leg
#   --viewer             also start scripts/cheetah-viewer on the bus (the browser view, docs/viewer.md):
#                        http://127.0.0.1:PORT/, robot and scenario taken from --sim-args
#   --viewer-control     the viewer with operator controls (--control) is the operator: excludes --script
#                        and --keyboard; the run goes on until Ctrl-C or --duration
#   --viewer-port P      the viewer's port (default 8765)
#   Real time on the wall clock (without --lockstep; docs/multiprocess.md, "Real time on two cores"), the
#   SCHED_FIFO priority of each process (0: normal priority):
#   --ctrl-priority N    cheetah-ctrl's 1 kHz loop and its LCM receive thread (default 90)
#   --sim-priority N     cheetah-sim (default 85)
#   --legboard-priority N  the leg boards (default 80)
#   --tools-priority N   the operator, the summary listener and lcm-logger (default 2)
#   --solver-priority N  cheetah-ctrl's RPC solver thread (default 0: normal priority; a solver busy all
#                        the time at any SCHED_FIFO priority sets off the kernel's real-time throttling,
#                        which stops every real-time thread for up to 50 ms: see the doc)
#   --sim-cpu LIST, --legboard-cpu LIST, --ctrl-cpu LIST, --solver-cpu LIST
#                        CPU lists (taskset syntax: 1, 0-1, 0,2); default: none pinned (on two cores
#                        pinning did worse: see the doc)
#   --no-rt              no SCHED_FIFO for anything (CPU lists still apply).  Without permission for
#                        SCHED_FIFO (root, CAP_SYS_NICE or an rtprio limit) the run goes on at normal
#                        priority and a note says so.  With --lockstep nothing gets SCHED_FIFO: the run
#                        does not depend on timing, and real-time processes passing each step back and
#                        forth as fast as they can would starve the operator and the logger
#   --json               print one JSON object (the summary: scripts/run_summary.py lists its keys, among them
#                        ticks, deadline_misses and the loop's and the simulator's lateness) on stdout,
#                        messages on stderr
#   --summary            print the human-readable summary (the default without --json)
#   --run-dir DIR        where logs go (default runs/<timestamp>)
#   --build DIR          build folder with bin/ and lcmtypes/ (default: $BUILD or build)
#   --ready-timeout S    how long each process has to print READY (default 30)
#   --sim-args "..."     extra arguments for cheetah-sim (likewise --legboard-args, --ctrl-args,
#                        --operator-args)
# Exit status: 0 all processes exited cleanly and the robot did not fall; 1 start-up failure;
# 2 bad usage; 3 a process failed or exited early, or the summary failed the run (the robot never stood up,
# a leg never answered, the simulator stalled, no SIM_TRUTH or CONTROLLER_STATUS; "result: FAILED" and the
# reasons in the summary); 4 the robot fell.
set -u
set -o pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PROG="run_sim.sh"

BUILD_DIR="${BUILD:-build}"
LCM_URL="udpm://239.255.76.67:7667?ttl=0"
SCRIPT=""
KEYBOARD=0
DURATION=""
LOCKSTEP=0
LOG=0
PLANT_URL=""
CAN="fallback"
LEGBOARDS=1
JSON=0
RT=1
RUN_DIR=""
READY_TIMEOUT=30
STOP_TIMEOUT="${RUN_SIM_STOP_TIMEOUT:-5}"   # seconds a process gets between SIGTERM and SIGKILL
CTRL_PRIO=90 SIM_PRIO=85 BOARD_PRIO=80 TOOLS_PRIO=2 SOLVER_PRIO=0
SIM_CPU="" BOARD_CPU="" CTRL_CPU="" SOLVER_CPU=""
SIM_ARGS=""
LEGBOARD_ARGS=""
CTRL_ARGS=""
OPERATOR_ARGS=""
VIEWER=0
VIEWER_CONTROL=0
VIEWER_PORT=8765
VIEWER_ARGS=""

say() { echo "$PROG: $*" >&2; }
usage_error() { say "$*"; say "see the head of scripts/run_sim.sh for the options"; exit 2; }
is_number() { [[ "$1" =~ ^[0-9]+([.][0-9]+)?$ ]]; }

need_value() { [[ $# -ge 2 && -n "$2" ]] || usage_error "$1 needs a value"; }
while [[ $# -gt 0 ]]; do
    case "$1" in
        --script) need_value "$@"; SCRIPT="$2"; shift 2 ;;
        --keyboard) KEYBOARD=1; shift ;;
        --duration) need_value "$@"; DURATION="$2"; shift 2 ;;
        --lockstep) LOCKSTEP=1; shift ;;
        --log) LOG=1; shift ;;
        --lcm-url) need_value "$@"; LCM_URL="$2"; shift 2 ;;
        --plant-url) need_value "$@"; PLANT_URL="$2"; shift 2 ;;
        --can) need_value "$@"; CAN="$2"; shift 2 ;;
        --legboards) need_value "$@"; LEGBOARDS="$2"; shift 2 ;;
        --viewer) VIEWER=1; shift ;;
        --viewer-control) VIEWER=1; VIEWER_CONTROL=1; shift ;;
        --viewer-port) need_value "$@"; VIEWER_PORT="$2"; shift 2 ;;
        --viewer-args) need_value "$@"; VIEWER_ARGS="$2"; shift 2 ;;
        --json) JSON=1; shift ;;
        --no-rt) RT=0; shift ;;
        --sim-priority) need_value "$@"; SIM_PRIO="$2"; shift 2 ;;
        --legboard-priority) need_value "$@"; BOARD_PRIO="$2"; shift 2 ;;
        --ctrl-priority) need_value "$@"; CTRL_PRIO="$2"; shift 2 ;;
        --solver-priority) need_value "$@"; SOLVER_PRIO="$2"; shift 2 ;;
        --tools-priority) need_value "$@"; TOOLS_PRIO="$2"; shift 2 ;;
        --sim-cpu) need_value "$@"; SIM_CPU="$2"; shift 2 ;;
        --legboard-cpu) need_value "$@"; BOARD_CPU="$2"; shift 2 ;;
        --ctrl-cpu) need_value "$@"; CTRL_CPU="$2"; shift 2 ;;
        --solver-cpu) need_value "$@"; SOLVER_CPU="$2"; shift 2 ;;
        --summary) shift ;;
        --run-dir) need_value "$@"; RUN_DIR="$2"; shift 2 ;;
        --build) need_value "$@"; BUILD_DIR="$2"; shift 2 ;;
        --ready-timeout) need_value "$@"; READY_TIMEOUT="$2"; shift 2 ;;
        --sim-args) need_value "$@"; SIM_ARGS="$2"; shift 2 ;;
        --legboard-args) need_value "$@"; LEGBOARD_ARGS="$2"; shift 2 ;;
        --ctrl-args) need_value "$@"; CTRL_ARGS="$2"; shift 2 ;;
        --operator-args) need_value "$@"; OPERATOR_ARGS="$2"; shift 2 ;;
        -h|--help) sed -n '2,/^set -u/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) usage_error "unknown option '$1'" ;;
    esac
done

[[ -n "$SCRIPT" && $KEYBOARD -eq 1 ]] && usage_error "--script and --keyboard exclude each other"
[[ $VIEWER_CONTROL -eq 1 && ( -n "$SCRIPT" || $KEYBOARD -eq 1 ) ]] && usage_error "--viewer-control excludes --script and --keyboard (one operator at a time)"
[[ -z "$SCRIPT" && $KEYBOARD -eq 0 && -z "$DURATION" && $VIEWER_CONTROL -eq 0 ]] && usage_error "give --script FILE, --keyboard, --viewer-control or --duration S"
[[ "$VIEWER_PORT" =~ ^[0-9]+$ ]] && (( VIEWER_PORT <= 65535 )) || usage_error "--viewer-port: '$VIEWER_PORT' is not a port number"
[[ -n "$SCRIPT" && ! -f "$SCRIPT" ]] && usage_error "--script: no file $SCRIPT"
[[ -n "$DURATION" ]] && { is_number "$DURATION" && [[ "$DURATION" != "0" ]] || usage_error "--duration: '$DURATION' is not a positive number of seconds"; }
is_number "$READY_TIMEOUT" || usage_error "--ready-timeout: '$READY_TIMEOUT' is not a number of seconds"
case "$CAN" in
    fallback) CAN_ADDR="udp:can0" ;;
    socketcan) CAN_ADDR="socketcan:vcan0" ;;
    socketcan:*[0-9]|udp:*[0-9]|udp:*[0-9]@[0-9]*) CAN_ADDR="$CAN" ;;
    *) usage_error "--can: '$CAN' is not fallback, socketcan, socketcan:<if>N or udp:<bus>N" ;;
esac
# The address of leg i (0 FR, 1 FL, 2 BR, 3 BL): the first bus's trailing number plus i.
leg_can_addr() {
    local i="$1" base="$CAN_ADDR" port=""
    if [[ "$base" == *@* ]]; then port="@$(( ${base##*@} + i ))"; base="${base%@*}"; fi
    [[ "$base" =~ ^(.*[^0-9])([0-9]+)$ ]]
    echo "${BASH_REMATCH[1]}$(( BASH_REMATCH[2] + i ))$port"
}
[[ "$LEGBOARDS" == "1" || "$LEGBOARDS" == "4" ]] || usage_error "--legboards: '$LEGBOARDS' is not 1 or 4"
for kv in "sim-priority=$SIM_PRIO" "legboard-priority=$BOARD_PRIO" "ctrl-priority=$CTRL_PRIO" \
          "solver-priority=$SOLVER_PRIO" "tools-priority=$TOOLS_PRIO"; do
    [[ "${kv#*=}" =~ ^[0-9]+$ ]] && (( ${kv#*=} <= 99 )) || usage_error "--${kv%%=*}: '${kv#*=}' is not a priority 0..99"
done
for kv in "sim-cpu=$SIM_CPU" "legboard-cpu=$BOARD_CPU" "ctrl-cpu=$CTRL_CPU" "solver-cpu=$SOLVER_CPU"; do
    [[ -z "${kv#*=}" || "${kv#*=}" =~ ^[0-9]+(-[0-9]+)?(,[0-9]+(-[0-9]+)?)*$ ]] || usage_error "--${kv%%=*}: '${kv#*=}' is not a CPU list (e.g. 1, 0-1, 0,2)"
done
case "$LCM_URL" in udpm://*|memq://*|tcpq://*) ;; *) usage_error "--lcm-url: '$LCM_URL' is not an LCM URL (udpm://...)" ;; esac
# The motors' link: its own UDP port next to the bus's (a multicast socket bound to a port receives every
# group joined on that port, so another group on the same port would not keep the traffic apart).
if [[ -z "$PLANT_URL" ]]; then
    if [[ "$LCM_URL" =~ ^(udpm://[^:/?]+:)([0-9]+)(.*)$ ]] && (( BASH_REMATCH[2] < 65535 )); then
        PLANT_URL="${BASH_REMATCH[1]}$(( BASH_REMATCH[2] + 1 ))${BASH_REMATCH[3]}"
    else
        PLANT_URL="$LCM_URL"
    fi
elif [[ "$PLANT_URL" == "same" ]]; then
    PLANT_URL="$LCM_URL"
fi
case "$PLANT_URL" in udpm://*|memq://*|tcpq://*) ;; *) usage_error "--plant-url: '$PLANT_URL' is not an LCM URL (udpm://...) or same" ;; esac
if [[ $KEYBOARD -eq 1 && ! -t 0 ]]; then usage_error "--keyboard needs a terminal on stdin"; fi

BIN="$BUILD_DIR/bin"
SIM="$BIN/cheetah-sim"
LEGBOARD="$BIN/cheetah-legboard"
CTRL="$BIN/cheetah-ctrl"
OPERATOR="$BIN/cheetah-operator"
missing=0
for exe in "$SIM" "$LEGBOARD" "$CTRL" "$OPERATOR"; do
    if [[ ! -x "$exe" ]]; then
        say "$(basename "$exe") is missing: no executable $exe (build it with: make BUILD=$BUILD_DIR)"
        missing=1
    fi
done
[[ $missing -eq 0 ]] || exit 1
if [[ $LOG -eq 1 ]] && ! command -v lcm-logger >/dev/null; then say "--log needs lcm-logger on PATH"; exit 1; fi

if [[ -z "$RUN_DIR" ]]; then RUN_DIR="runs/$(date +%Y%m%d-%H%M%S)-$$"; fi
mkdir -p "$RUN_DIR" || { say "cannot create the run folder $RUN_DIR"; exit 1; }
RUN_DIR="$(cd "$RUN_DIR" && pwd)"
PYTHON="${PYTHON:-python3}"
export PYTHONPATH="$ROOT/$BUILD_DIR/lcmtypes/python:$ROOT/scripts${PYTHONPATH:+:$PYTHONPATH}"
[[ "$BUILD_DIR" = /* ]] && export PYTHONPATH="$BUILD_DIR/lcmtypes/python:$PYTHONPATH"
echo "$0 $*" > "$RUN_DIR/command.txt"

# --- process table: names in start order, PIDs, exit statuses ----------------------------------------
declare -a NAMES=()
declare -A PID=() RC=() EARLY=()
INTERRUPTED=0
CLEANED=0

running() {  # a child that has not exited (zombies count as exited)
    local pid="$1" state
    [[ -r /proc/$pid/stat ]] || return 1
    state="$(sed -E 's/^[0-9]+ \(.*\) ([A-Za-z]).*/\1/' "/proc/$pid/stat" 2>/dev/null)" || return 1
    [[ "$state" != "Z" && "$state" != "X" ]]
}

reap() {  # collects the exit status of a child that has exited
    local name="$1"
    if [[ -z "${RC[$name]+x}" ]]; then
        wait "${PID[$name]}" 2>/dev/null
        RC[$name]=$?
    fi
}

stop_one() {
    local name="$1" pid="${PID[$1]}" waited=0
    [[ -n "${RC[$name]+x}" ]] && return
    if running "$pid"; then
        # The logger runs in a process group of its own (it may be a wrapper around the real binary).
        if [[ "$name" == lcm-logger* ]]; then kill -TERM -- "-$pid" 2>/dev/null; fi
        kill -TERM "$pid" 2>/dev/null
        while running "$pid" && (( waited < STOP_TIMEOUT * 20 )); do sleep 0.05; waited=$((waited + 1)); done
        if running "$pid"; then
            say "$name did not exit within ${STOP_TIMEOUT} s of SIGTERM; killing it"
            [[ "$name" == lcm-logger* ]] && kill -KILL -- "-$pid" 2>/dev/null
            kill -KILL "$pid" 2>/dev/null
        fi
    fi
    reap "$name"
}

stop_all() {  # reverse start order: the operator first (it sends its final stop), the listeners last
    local i
    for (( i=${#NAMES[@]}-1; i>=0; i-- )); do stop_one "${NAMES[$i]}"; done
}

cleanup() {
    [[ $CLEANED -eq 1 ]] && return
    CLEANED=1
    stop_all
    if [[ ${#NAMES[@]} -gt 0 ]]; then
        for name in "${NAMES[@]}"; do echo "$name ${PID[$name]} ${RC[$name]:-?}"; done > "$RUN_DIR/processes.txt"
    fi
}
trap cleanup EXIT
trap 'INTERRUPTED=1' INT TERM HUP

start() {  # start NAME COMMAND...: in the background, output to the run folder
    local name="$1"; shift
    "$@" > "$RUN_DIR/$name.log" 2>&1 < /dev/null &
    PID[$name]=$!
    NAMES+=("$name")
}

wait_ready() {
    local name="$1" log="$RUN_DIR/$1.log" ticks=0 limit
    limit=$(awk -v t="$READY_TIMEOUT" 'BEGIN { printf "%d", t * 20 }')
    while ! grep -q '^READY' "$log" 2>/dev/null; do
        if ! running "${PID[$name]}"; then
            reap "$name"
            say "$name exited before it was ready (status ${RC[$name]}); the end of $log:"
            tail -n 5 "$log" | sed 's/^/    /' >&2
            exit 1
        fi
        if (( ticks >= limit )); then
            say "$name did not print READY within ${READY_TIMEOUT} s (log: $log)"
            tail -n 5 "$log" | sed 's/^/    /' >&2
            exit 1
        fi
        if [[ $INTERRUPTED -eq 1 ]]; then say "interrupted while starting $name"; exit 1; fi
        sleep 0.05
        ticks=$((ticks + 1))
    done
    say "$name ready (pid ${PID[$name]})"
}

# Real-time priority and CPUs (see the options above).  The simulator and the boards get theirs through chrt
# and taskset (every thread of the process, LCM's receive thread too); the controller asks for its loop's
# and its solver thread's itself.  The operator, the listener and the logger are light (a few % of a core)
# but must not starve behind the solver, which is busy all the time.  Not in lockstep (see --no-rt above).
SIM_RT=() BOARD_RT=() CTRL_RT=() TOOLS_RT=()
if [[ $RT -eq 1 && $LOCKSTEP -eq 0 ]]; then
    if command -v chrt >/dev/null && chrt -f 1 true 2>/dev/null; then
        (( SIM_PRIO > 0 )) && SIM_RT=(chrt -f "$SIM_PRIO")
        (( BOARD_PRIO > 0 )) && BOARD_RT=(chrt -f "$BOARD_PRIO")
        (( TOOLS_PRIO > 0 )) && TOOLS_RT=(chrt -f "$TOOLS_PRIO")
        CTRL_RT=(--rt-priority "$CTRL_PRIO" --solver-priority "$SOLVER_PRIO")
    else
        say "note: SCHED_FIFO not permitted here (needs root, CAP_SYS_NICE or an rtprio limit); every process runs at normal priority, expect late steps and deadline misses on a loaded machine"
        CTRL_RT=(--rt-priority 0 --solver-priority 0)
    fi
elif [[ $LOCKSTEP -eq 0 ]]; then
    CTRL_RT=(--rt-priority 0 --solver-priority 0)
fi
pin() { [[ -n "$1" ]] && echo taskset -c "$1"; }
# shellcheck disable=SC2207
SIM_RT+=($(pin "$SIM_CPU")) BOARD_RT+=($(pin "$BOARD_CPU"))
[[ -n "$CTRL_CPU" ]] && CTRL_RT+=(--cpu "$CTRL_CPU")
[[ -n "$SOLVER_CPU" ]] && CTRL_RT+=(--solver-cpu "$SOLVER_CPU")

# --- start ---------------------------------------------------------------------------------------------
say "run folder $RUN_DIR"
[[ "$PLANT_URL" != "$LCM_URL" ]] && say "bus $LCM_URL, motors' link $PLANT_URL"
if [[ $LOG -eq 1 ]]; then
    start lcm-logger "${TOOLS_RT[@]}" setsid lcm-logger -q -f --lcm-url="$LCM_URL" "$RUN_DIR/run.lcmlog"
    sleep 0.3
    running "${PID[lcm-logger]}" || { reap lcm-logger; say "lcm-logger failed to start (see $RUN_DIR/lcm-logger.log)"; exit 1; }
    if [[ "$PLANT_URL" != "$LCM_URL" ]]; then
        start lcm-logger-plant "${TOOLS_RT[@]}" setsid lcm-logger -q -f --lcm-url="$PLANT_URL" "$RUN_DIR/plant.lcmlog"
        sleep 0.3
        running "${PID[lcm-logger-plant]}" || { reap lcm-logger-plant; say "lcm-logger on the plant link failed to start (see $RUN_DIR/lcm-logger-plant.log)"; exit 1; }
    fi
else
    start run_summary "${TOOLS_RT[@]}" "$PYTHON" "$ROOT/scripts/run_summary.py" listen --lcm-url "$LCM_URL" --build "$BUILD_DIR" \
        --out "$RUN_DIR/metrics.json"
    wait_ready run_summary
fi

LOCKSTEP_ARG=()
[[ $LOCKSTEP -eq 1 ]] && LOCKSTEP_ARG=(--lockstep)
# shellcheck disable=SC2086  # the *_ARGS strings are word-split on purpose
start cheetah-sim "${SIM_RT[@]}" "$SIM" --lcm-url "$LCM_URL" --plant-url "$PLANT_URL" "${LOCKSTEP_ARG[@]}" $SIM_ARGS
wait_ready cheetah-sim
if [[ "$LEGBOARDS" == "1" ]]; then
    # the four buses listed (cheetah-legboard --leg all takes a list; it does not count up "@port" addresses)
    ALL_BUSES="$(leg_can_addr 0),$(leg_can_addr 1),$(leg_can_addr 2),$(leg_can_addr 3)"
    start cheetah-legboard "${BOARD_RT[@]}" "$LEGBOARD" --leg all --can "$ALL_BUSES" --lcm-url "$LCM_URL" --plant-url "$PLANT_URL" "${LOCKSTEP_ARG[@]}" $LEGBOARD_ARGS
    wait_ready cheetah-legboard
else
    i=0
    for leg in FR FL BR BL; do
        start "cheetah-legboard-$leg" "${BOARD_RT[@]}" "$LEGBOARD" --leg "$leg" --can "$(leg_can_addr $i)" --lcm-url "$LCM_URL" --plant-url "$PLANT_URL" "${LOCKSTEP_ARG[@]}" $LEGBOARD_ARGS
        i=$((i + 1))
    done
    for leg in FR FL BR BL; do wait_ready "cheetah-legboard-$leg"; done
fi
start cheetah-ctrl "$CTRL" --can "$CAN_ADDR" --lcm-url "$LCM_URL" "${LOCKSTEP_ARG[@]}" "${CTRL_RT[@]}" $CTRL_ARGS
wait_ready cheetah-ctrl

if [[ $VIEWER -eq 1 ]]; then
    # The viewer draws the simulator's robot and terrain: the same files as cheetah-sim's.
    VIEWER_WORLD=()
    read -r -a sim_words <<< "$SIM_ARGS"
    for (( i=0; i<${#sim_words[@]}; i++ )); do
        case "${sim_words[$i]}" in --robot|--scenario) VIEWER_WORLD+=("${sim_words[$i]}" "${sim_words[$((i + 1))]:-}") ;; esac
    done
    VIEWER_CONTROL_ARG=()
    [[ $VIEWER_CONTROL -eq 1 ]] && VIEWER_CONTROL_ARG=(--control)
    # shellcheck disable=SC2086
    VIEWER_BUILD="$BUILD_DIR"; [[ "$VIEWER_BUILD" = /* ]] || VIEWER_BUILD="$ROOT/$VIEWER_BUILD"
    start cheetah-viewer "${TOOLS_RT[@]}" env CHEETAH_BUILD="$VIEWER_BUILD" "$ROOT/scripts/cheetah-viewer" --lcm-url "$LCM_URL" \
        --port "$VIEWER_PORT" "${VIEWER_WORLD[@]}" "${VIEWER_CONTROL_ARG[@]}" $VIEWER_ARGS
    wait_ready cheetah-viewer
    say "viewer: http://127.0.0.1:$VIEWER_PORT/"
    [[ $VIEWER_CONTROL -eq 1 ]] && OPERATOR_NAME=cheetah-viewer
fi

# CPU time the hypervisor took from this machine (steal, all CPUs) during the run: a stalled virtual machine
# stalls every process at once, whatever their priorities, and the summary says how much of it there was.
steal_ticks() { awk '/^cpu /{ print $9 + 0; exit }' /proc/stat 2>/dev/null || echo 0; }
STEAL0=$(steal_ticks)
T_START=$(date +%s.%N)
elapsed_over() {  # true once the wall time since start exceeds $1 seconds
    awk -v a="$T_START" -v b="$(date +%s.%N)" -v d="$1" 'BEGIN { exit !((b - a) >= d) }'
}

[[ $VIEWER_CONTROL -eq 1 ]] || OPERATOR_NAME=""
if [[ -n "$SCRIPT" ]]; then
    SIM_TIME_ARG=()
    [[ $LOCKSTEP -eq 1 ]] && SIM_TIME_ARG=(--sim-time)
    OPERATOR_NAME=cheetah-operator
    start cheetah-operator "${TOOLS_RT[@]}" "$OPERATOR" --script "$SCRIPT" --lcm-url "$LCM_URL" "${SIM_TIME_ARG[@]}" $OPERATOR_ARGS
    wait_ready cheetah-operator
fi

# --- run -----------------------------------------------------------------------------------------------
check_others() {  # any process other than the operator gone early ends the run
    local name
    for name in "${NAMES[@]}"; do
        [[ "$name" == "$OPERATOR_NAME" || -n "${RC[$name]+x}" ]] && continue
        if ! running "${PID[$name]}"; then
            reap "$name"
            EARLY[$name]=1
            say "$name exited during the run (status ${RC[$name]}); stopping the others. The end of its log:"
            tail -n 5 "$RUN_DIR/$name.log" | sed 's/^/    /' >&2
            return 1
        fi
    done
    return 0
}

if [[ $KEYBOARD -eq 1 ]]; then
    say "keyboard operator in this terminal; q quits (logs in $RUN_DIR)"
    # shellcheck disable=SC2086
    "${TOOLS_RT[@]}" "$OPERATOR" --keyboard --lcm-url "$LCM_URL" $OPERATOR_ARGS 2> "$RUN_DIR/cheetah-operator.log"
    RC[cheetah-operator]=$?
    check_others
else
    END_REASON=""
    while [[ -z "$END_REASON" ]]; do
        if [[ $INTERRUPTED -eq 1 ]]; then END_REASON="interrupted"; break; fi
        check_others || { END_REASON="process failure"; break; }
        if [[ -n "$OPERATOR_NAME" ]] && ! running "${PID[$OPERATOR_NAME]}"; then
            reap "$OPERATOR_NAME"
            END_REASON="end of script"
            break
        fi
        if [[ -n "$DURATION" ]] && elapsed_over "$DURATION"; then END_REASON="duration reached"; break; fi
        sleep 0.1
    done
    say "run ended: $END_REASON"
fi

# --- stop and summarise --------------------------------------------------------------------------------
STEAL_MS=$(( ($(steal_ticks) - STEAL0) * 1000 / $(getconf CLK_TCK 2>/dev/null || echo 100) ))
cleanup
METRICS="$RUN_DIR/metrics.json"
if [[ $LOG -eq 1 ]]; then
    "$PYTHON" "$ROOT/scripts/run_summary.py" log "$RUN_DIR/run.lcmlog" --build "$BUILD_DIR" --out "$METRICS" \
        || { say "could not summarise $RUN_DIR/run.lcmlog"; exit 1; }
fi
[[ -f "$METRICS" ]] || { say "no metrics were written ($METRICS); see $RUN_DIR/run_summary.log"; exit 1; }

REPORT_ARGS=()
for name in "${NAMES[@]}"; do
    [[ "$name" == "run_summary" || "$name" == lcm-logger* ]] && continue
    rc="${RC[$name]:-255}"
    # A process that left early failed the run even if it said 0.
    [[ -n "${EARLY[$name]+x}" && "$rc" == "0" ]] && rc=254
    REPORT_ARGS+=(--process "$name=$rc")
done
[[ $KEYBOARD -eq 1 ]] && REPORT_ARGS+=(--process "cheetah-operator=${RC[cheetah-operator]}")
JSON_ARG=()
[[ $JSON -eq 1 ]] && JSON_ARG=(--json)
[[ $LOCKSTEP -eq 1 ]] && REPORT_ARGS+=(--lockstep)
for name in cheetah-ctrl cheetah-sim; do REPORT_ARGS+=(--stats "$name=$RUN_DIR/$name.log"); done
REPORT_ARGS+=(--host-steal-ms "$STEAL_MS")
"$PYTHON" "$ROOT/scripts/run_summary.py" report "$METRICS" "${REPORT_ARGS[@]}" "${JSON_ARG[@]}" | tee "$RUN_DIR/summary.txt"
report_rc=${PIPESTATUS[0]}
say "logs in $RUN_DIR"
if grep -q '"fell": true' "$METRICS"; then exit 4; fi
# The report fails a run with its reasons: a process not ok, never stood up, legs never answered, the
# simulator stalled, no simulator or controller messages at all.
if [[ $report_rc -ne 0 ]]; then exit 3; fi
exit 0
