# The project's CAN programs on vcan (sourced by guest-tests.sh, which provides
# report/check/dump_until, $build, $work and pids).  A program that is not built
# gives SKIP lines naming it.
legboard=$build/bin/cheetah-legboard
can_check=$build/bin/cheetah-can-check
decoder=scripts/can_decode.py
lcm_url='udpm://239.255.76.67:7667?ttl=0'

if [[ ! -x $legboard ]]; then
  for t in legboard_enter_motor_mode legboard_replies_all_motors legboard_ignores_other_ids \
           python_can_enter_motor_mode python_can_dbc_command python_can_one_reply_each can_decode_live_socketcan \
           candump_log_decodes legboard_all_legs_four_buses; do
    report SKIP "$t" "${legboard#$PWD/} is not built"
  done
else
  "$legboard" --leg FR --can socketcan:vcan0 --lcm-url "$lcm_url" > "$work/legboard.log" 2>&1 &
  lb_pid=$!; pids+=("$lb_pid")
  # It prints READY once its boards are on the bus (the frames below are re-sent
  # until answered anyway).
  for ((i = 0; i < 100; i++)); do
    grep -q '^READY' "$work/legboard.log" 2>/dev/null && break
    kill -0 "$lb_pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -0 "$lb_pid" 2>/dev/null ||
    echo "vcan-guest: cheetah-legboard ended: $(tail -n 3 "$work/legboard.log" | tr '\n' ' ')"
  candump -L vcan0 > "$work/run.log" 2>&1 &
  pids+=($!)
  # Enter motor mode on motor 1: the board answers to the master id 0 with a
  # reply whose first byte is the motor id.
  if dump_until vcan0 "$work/enter.log" 000:7FF 20 cansend vcan0 001#FFFFFFFFFFFFFFFC &&
     grep -Eq '^\([0-9.]+\) vcan0 000#01[0-9A-F]{12}$' "$work/enter.log"; then
    report PASS legboard_enter_motor_mode
  else
    report FAIL legboard_enter_motor_mode \
      "no 7-byte reply (the v2 firmware's) to id 0 with first byte 01 (candump: $(head -c 120 "$work/enter.log"); legboard: $(tail -n 3 "$work/legboard.log" | tr '\n' ' '))"
  fi
  ok=1
  for m in 2 3; do
    if ! dump_until vcan0 "$work/enter$m.log" "000:7FF" 10 cansend vcan0 00$m#FFFFFFFFFFFFFFFC ||
       ! grep -Eq "^\([0-9.]+\) vcan0 000#0$m[0-9A-F]{12}\$" "$work/enter$m.log"; then ok=0; fi
  done
  check legboard_replies_all_motors "motor 2 or 3 gave no reply" test $ok = 1
  # A frame for an id the board does not own gets no reply.
  before=$(grep -c ' vcan0 000#' "$work/run.log")
  cansend vcan0 009#FFFFFFFFFFFFFFFC; sleep 1
  after=$(grep -c ' vcan0 000#' "$work/run.log")
  check legboard_ignores_other_ids "a frame to id 9 got $((after - before)) replies" test "$after" = "$before"
fi

if [[ ! -x $can_check ]]; then
  report SKIP can_check "${can_check#$PWD/} is not built"
elif [[ ! -x $legboard ]]; then
  report SKIP can_check "${legboard#$PWD/} is not built (the driver self-test talks to it)"
else
  # Reply timeouts with slack for software emulation (the default is 200 ms).
  timeout 120 "$can_check" --can socketcan:vcan0 --timeout-ms 2000 > "$work/can_check.log" 2>&1
  rc=$?
  relay "$work/can_check.log" can_check can_check/
  check can_check_exit "exit status $rc, $relayed result lines" test "$rc" = 0 -a "$relayed" -gt 0
fi

# python-can and cantools as an independent peer of the board (DBC-encoded command, DBC-decoded replies),
# can_decode.py --live reading the same bus through python-can, then the candump log of the whole run
# decoded by can_decode.py and compared field by field with cantools, all in one python process (under
# emulation a python start with cantools costs seconds to a minute).
if [[ -x $legboard ]]; then
  cansend vcan0 001#FFFFFFFFFFFFFFFD   # an exit-motor-mode frame in the log too
  if [[ ! -f $decoder ]]; then
    report SKIP candump_log_decodes "$decoder is not written yet"
  else
    timeout 240 "$py" scripts/vcan/dbc_peer.py vcan0 docs/mini_cheetah_motor.dbc --motor 2 --decode-log "$work/run.log" \
      > "$work/dbc_peer.log" 2>&1
    rc=$?
    cp "$work/run.log" "$out/candump-run.log" 2>/dev/null
    relay "$work/dbc_peer.log" dbc_peer
    (( relayed > 0 )) || report FAIL candump_log_decodes "dbc_peer.py exited $rc with no result lines: $(tail -n 2 "$work/dbc_peer.log" | tr '\n' ' ')"
  fi
  kill "$lb_pid" 2>/dev/null; wait "$lb_pid" 2>/dev/null

  # All four legs in one process: `--can socketcan:vcan0` expands to vcan0..vcan3,
  # one board per bus; each answers on its own bus only.
  "$legboard" --leg all --can socketcan:vcan0 --lcm-url "$lcm_url" > "$work/legboard_all.log" 2>&1 &
  all_pid=$!; pids+=("$all_pid")
  # One candump per bus, all at once; frames are re-sent to the buses not yet answered.
  declare -A dpid=()
  for n in 0 1 2 3; do
    candump -L -n 1 "vcan$n,000:7FF" > "$work/all$n.log" 2>&1 &
    dpid[$n]=$!; pids+=($!)
  done
  for ((t = 0; t < 75; t++)); do
    left=0
    for n in 0 1 2 3; do
      if kill -0 "${dpid[$n]}" 2>/dev/null; then
        left=1; cansend "vcan$n" 001#FFFFFFFFFFFFFFFC
      fi
    done
    (( left )) || break
    sleep 0.2
  done
  ok=1 why=""
  for n in 0 1 2 3; do
    kill "${dpid[$n]}" 2>/dev/null
    grep -Eq "^\([0-9.]+\) vcan$n 000#01[0-9A-F]{12}\$" "$work/all$n.log" || { ok=0 why+="no reply on vcan$n; "; }
  done
  kill -0 "$all_pid" 2>/dev/null || why+="cheetah-legboard ended: $(tail -n 2 "$work/legboard_all.log" | tr '\n' ' ')"
  check legboard_all_legs_four_buses "$why" test $ok = 1
  kill "$all_pid" 2>/dev/null; wait "$all_pid" 2>/dev/null
fi
