#!/usr/bin/env bash
# The SocketCAN tests, run inside the test guest (chrooted into the host root, so
# the host's built programs, can-utils and python3 run unchanged; vcan0..vcan3 up).
# Prints `PASS name`, `FAIL name: why`, `SKIP name: why` lines (also appended to
# $VCAN_OUT/results.txt) and exits with the number of failures.
#   VCAN_BUILD  absolute build folder with bin/ (programs that are not built are skipped)
#   VCAN_OUT    the writable results share (default /dev/shm/vcan-out)
#   VCAN_PYTHON the python3 to run (default python3 on PATH)
set -uo pipefail
out=${VCAN_OUT:-/dev/shm/vcan-out}
build=${VCAN_BUILD:-$PWD/build}
py=${VCAN_PYTHON:-python3}   # the host's python3 with the project's packages (cantools, python-can)
[[ -x $py ]] || py=python3
work=$(mktemp -d "${TMPDIR:-/tmp}/vcan-work.XXXXXX")
fails=0
pids=()

uptime_s() { local up rest; read -r up rest < /proc/uptime; echo "$up"; }
report() {  # report PASS|FAIL|SKIP name [why]
  local line="$1 $2"
  [[ $# -gt 2 && -n $3 ]] && line+=": $3"
  local up rest; read -r up rest < /proc/uptime
  echo "$line" >> "$out/results.txt"
  echo "$line   (guest uptime $up s)"
  [[ $1 == FAIL ]] && fails=$((fails + 1))
  return 0
}
check() {  # check name why-if-failed command...: PASS when the command succeeds
  local name=$1 why=$2; shift 2
  if "$@"; then report PASS "$name"; else report FAIL "$name" "$why"; fi
}
cleanup() {
  local p
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  wait 2>/dev/null
}
trap cleanup EXIT

# dump_until <bus> <log> <candump-filter> <seconds> <command...>: starts candump -L
# for one frame matching the filter, re-runs the command until that frame is seen
# (candump may not be bound yet the first time), returns 0 when it was seen.
dump_until() {
  local bus=$1 log=$2 filt=$3 secs=$4; shift 4
  candump -L -n 1 "$bus,$filt" > "$log" 2>&1 &
  local dpid=$! t=0
  while kill -0 "$dpid" 2>/dev/null; do
    if (( t >= secs * 5 )); then kill "$dpid" 2>/dev/null; wait "$dpid" 2>/dev/null; return 1; fi
    "$@" >/dev/null 2>&1
    sleep 0.2; t=$((t + 1))
  done
  wait "$dpid" 2>/dev/null
  [[ -s $log ]]
}

# --- the kernel side: buses up -------------------------------------------------
echo "vcan-guest: tests start at uptime $(uptime_s) s"
buses_ok=1
for n in 0 1 2 3; do
  f=/sys/class/net/vcan$n type=0 flags=0
  [[ -r $f/type ]] && read -r type < "$f/type" && read -r flags < "$f/flags"
  (( type == 280 && (flags & 1) == 1 )) || buses_ok=0   # ARPHRD_CAN, IFF_UP
done
check vcan_buses_up "vcan0..vcan3 not all present, ARPHRD_CAN and up" test $buses_ok = 1

# --- independent peers: can-utils and Python's AF_CAN --------------------------
if dump_until vcan0 "$work/peer.log" 123:7FF 10 cansend vcan0 123#DEADBEEF &&
   grep -Eq '^\([0-9.]+\) vcan0 123#DEADBEEF$' "$work/peer.log"; then
  report PASS cansend_seen_by_candump
else
  report FAIL cansend_seen_by_candump "candump saw: $(head -c 200 "$work/peer.log")"
fi
# relay <log> <tag> [prefix]: reports the PASS/FAIL lines of a program's output (names get the prefix),
# echoes the other lines with the tag; sets relayed to the number of result lines.
relay() {
  local log=$1 tag=$2 prefix=${3:-} line name
  relayed=0
  while IFS= read -r line; do
    line=${line%$'\r'}
    case $line in
      "PASS "*) report PASS "$prefix${line#PASS }"; relayed=$((relayed + 1)) ;;
      "FAIL "*) name=${line#FAIL }; report FAIL "$prefix${name%%:*}" "${name#*: }"; relayed=$((relayed + 1)) ;;
      "SKIP "*) name=${line#SKIP }; report SKIP "$prefix${name%%:*}" "${name#*: }"; relayed=$((relayed + 1)) ;;
      *) echo "  $tag| $line" ;;
    esac
  done < "$log"
}
timeout 120 python3 scripts/vcan/can_raw_check.py vcan1 vcan2 > "$work/af_can.log" 2>&1
rc=$?
relay "$work/af_can.log" af_can
(( relayed > 0 )) || report FAIL python_af_can "can_raw_check.py exited $rc with no result lines"

# --- the project's programs ----------------------------------------------------
. scripts/vcan/project-tests.sh

echo "vcan-guest: $fails failed"
exit "$fails"
