#!/usr/bin/env python3
"""Stand-in for cheetah-sim, cheetah-legboard and cheetah-ctrl in the run_sim.sh tests: the same command
line conventions (--lcm-url, READY on stdout, clean exit on SIGTERM), a toy behaviour, and faults chosen by
the environment variable STANDIN_FAULT="<role>:<fault>" with fault one of noready, crash, ignoreterm, fall, nolegs (ctrl: no leg ever answers, a CAN timeout per
motor and tick).

  sim:      SIM_TRUTH at 100 Hz; the trunk moves forward at the commanded vx while in locomotion; at exit
            a STATS line with its step count and lateness
  ctrl:     CONTROLLER_STATUS at 10 Hz echoing the operator's mode, rpc_rate_hz 40, 2 deadline misses; at
            exit a STATS line with 3 deadline misses of 1000 ticks (the summary takes the exit totals)
  legboard: idles
"""
import math
import os
import select
import signal
import sys
import time

import lcm
from cheetah import controller_status_t, operator_command_t, sim_truth_t

role = os.path.basename(sys.argv[0]).replace("cheetah-", "")
args = sys.argv[1:]
url = args[args.index("--lcm-url") + 1] if "--lcm-url" in args else "udpm://239.255.76.67:7667?ttl=0"
fault = ""
spec = os.environ.get("STANDIN_FAULT", "")
if spec.partition(":")[0] == role:
    fault = spec.partition(":")[2]
with open(os.environ.get("STANDIN_ARGS_LOG", os.devnull), "a") as f:
    f.write("%s %s\n" % (role, " ".join(args)))

stop = False


def on_term(*_):
    global stop
    stop = True


signal.signal(signal.SIGTERM, signal.SIG_IGN if fault == "ignoreterm" else on_term)
signal.signal(signal.SIGINT, on_term)

lc = lcm.LCM(url)
cmd = {"vx": 0.0, "mode": 0}


def on_cmd(_, data):
    m = operator_command_t.decode(data)
    cmd["vx"], cmd["mode"] = m.v_des_B[0], m.mode


lc.subscribe("OPERATOR_CMD", on_cmd)
if fault != "noready":
    print("READY cheetah-%s (stand-in)" % role, flush=True)

t0 = time.monotonic()
x, z, step = 0.0, 0.28, 0
next_pub = t0
while not stop:
    r, _, _ = select.select([lc.fileno()], [], [], 0.005)
    if r:
        lc.handle()
    now = time.monotonic()
    if fault == "crash" and now - t0 > 1.0:
        print("stand-in %s: simulated crash" % role, file=sys.stderr, flush=True)
        sys.exit(3)
    if now < next_pub:
        continue
    if role == "sim":
        next_pub += 0.01
        vx = cmd["vx"] if cmd["mode"] == 3 else 0.0
        x += vx * 0.01
        if fault == "fall" and cmd["mode"] == 3:  # falls while walking (a real fall: the controller was balancing)
            z = max(0.05, z - 0.01)
        step += 10
        m = sim_truth_t()
        m.utime, m.step = int((now - t0) * 1e6), step
        m.p_W, m.quat_WB, m.v_W = [x, 0.0, z], [1.0, 0.0, 0.0, 0.0], [vx, 0.0, 0.0]
        m.omega_B, m.real_time_factor = [0.0, 0.0, 0.0], 1.0
        m.q, m.qd, m.p_foot_W, m.f_foot_W = [0.0] * 12, [0.0] * 12, [0.0] * 12, [0.0] * 12
        m.contact = [1, 1, 1, 1]
        lc.publish("SIM_TRUTH", m.encode())
    elif role == "ctrl":
        next_pub += 0.1
        s = controller_status_t()
        s.utime, s.mode, s.gait = int((now - t0) * 1e6), cmd["mode"], "trot"
        s.loop_period_us_mean, s.rpc_rate_hz, s.solve_ms_median = 1000.0, 40.0, 12.0
        s.deadline_misses, s.leg_ok, s.message = 2, [1, 1, 1, 1], "stand-in"
        if fault == "nolegs":
            s.leg_ok, s.can_timeouts = [0, 0, 0, 0], int((now - t0) * 12000)
            s.message = "no reply from the leg boards: waiting for it"
        lc.publish("CONTROLLER_STATUS", s.encode())
    else:
        next_pub += 1.0
if role == "ctrl":
    print('STATS {"mode": "realtime", "ticks": 1000, "deadline_misses": 3, "ticks_skipped": 1, '
          '"lateness_us_p50": 12.0, "lateness_us_p99": 45.0, "lateness_us_max": 2100.0}', flush=True)
elif role == "sim":
    print('STATS {"mode": "realtime", "steps": %d, "behind": 0, "lateness_us_p50": 10.0, '
          '"lateness_us_p99": 33.0, "lateness_us_max": 900.0}' % step, flush=True)
sys.exit(0)
