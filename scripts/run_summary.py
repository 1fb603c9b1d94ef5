#!/usr/bin/env python3
"""Summary of a multi-process run, from the simulator truth, the operator command and the controller status.

  run_summary.py listen [--lcm-url URL] --out metrics.json     # during the run, until SIGINT/SIGTERM
  run_summary.py log FILE --out metrics.json                   # from an lcm-logger log, afterwards
  run_summary.py report metrics.json [--process name=rc ...] [--json]

Metrics (keys of the JSON):
  fell                 trunk tilt above --max-tilt (rad), or the CoM below --fall-height after it had been
                       above --stand-height while CONTROLLER_STATUS said stand-up, stand or locomotion (so starting on
                       the ground, or sinking before the controller runs, is not a fall); null without
                       SIM_TRUTH
  distance_m           horizontal path length of the CoM; displacement_m: start to end, straight
  vx_rmse              RMS of (forward body velocity - commanded vx) over samples in locomotion mode, each
                       truth sample paired with the last operator command received before it;
                       vx_rmse_steady: only where the commanded vx had not changed for --settle-s seconds
  yaw_rate_rmse        the same for the yaw rate
  rpc_rate_hz          applied plans per second: RPC_PLAN messages (one per plan the controller applied) while
                       CONTROLLER_STATUS said locomotion (all plans if never), over the span of their request
                       times on the controller's clock (simulator time in lockstep); rpc_plans_applied: all
                       RPC_PLAN messages; null with fewer than two
  rpc_rate_hz_median   median of CONTROLLER_STATUS rpc_rate_hz while in locomotion (all reports if never): the
                       controller's own 10 Hz report per wall-clock interval, which reads 0 in a lockstep run
                       slower than about 0.1x real time (most intervals hold no plan); rpc_rate_hz does not
  solve_ms_median      median RPC_PLAN solve_time_ms
  deadline_misses      the controller's total (from its CONTROLLER_STATUS; with --stats, from its STATS line)
  (report --stats cheetah-ctrl=LOG --stats cheetah-sim=LOG: the STATS line each process prints at exit)
  ticks                control-loop ticks; ticks_skipped: ticks lost whole to stalls of a period or more;
                       deadline_miss_fraction: deadline_misses / ticks (in lockstep: ticks over one period
                       of wall time); lateness_us_p50/_p99/_max: each tick's wake-up after its deadline
                       (null in lockstep, where ticks follow the simulator)
  sim_steps, sim_behind  the simulator's steps and those over 5 ms late; sim_lateness_us_p50/_p99/_max:
                       each step's start after its time on the wall-clock grid (null in lockstep)
  host_steal_ms        (report --host-steal-ms) CPU time the hypervisor took from this machine during the
                       run, all CPUs; a virtual machine stalled that way stalls every process at once
  nan_messages         messages with a NaN or infinite field; bad_messages: bytes that did not decode
  operator_seq_gaps    missing operator sequence numbers in the log (or what the listener received); counts:
                       messages per channel
  operator_seq_gaps_robot  the same as the controller counted it over the logged span (CONTROLLER_STATUS
                       operator_seq_gaps, last minus first; null without it): the robot's loss
  log_loss             what the log itself lost, not the robot: sim_truth_missing (SIM_TRUTH steps missing
                       from the simulator's regular stride), operator_seq_missing (log gaps the controller did
                       receive: the log's count minus the robot's; without the controller's count, the gaps
                       inside drop windows), drop_windows (times where two or more channels from different
                       processes have a gap at once: the logger fell behind), lossy (any of these)
  stood_up             the CoM was above --stand-height while the controller was balancing; false when the
                       operator asked for stand-up (or stand, locomotion) 1.5 s of simulator time or more before
                       the end and it never was; null when not judged (never asked, a shorter run, no SIM_TRUTH
                       or CONTROLLER_STATUS)
  legs_never_answered  legs (FR FL BR BL) that CONTROLLER_STATUS never reported answering (leg_ok), null
                       without CONTROLLER_STATUS
  sim_stall_s          the longest wall-clock time, from the controller's first CONTROLLER_STATUS on, in which
                       SIM_TRUTH's step did not advance (up to the last message of any channel too, so a
                       simulator stuck at step 0 counts); null without SIM_TRUTH
  processes_ok         (report) every process exited with status 0
  failures             (report) why the run failed, one reason each: a process not ok, the robot fell, never
                       stood up, legs never answered, the simulator stalled for --stall-s or more, no SIM_TRUTH
                       with cheetah-sim in the run, no CONTROLLER_STATUS with cheetah-ctrl in the run
  ok                   (report) no failures; the report exits 1 otherwise
"""
import argparse
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cheetah_lcm  # noqa: E402

SUMMARY_CHANNELS = ("SIM_TRUTH", "OPERATOR_CMD", "CONTROLLER_STATUS", "RPC_PLAN")
MODE_LOCOMOTION = 3
BALANCING_MODES = (1, 2, 3)  # operator_command_t MODE_STAND_UP, MODE_STAND, MODE_LOCOMOTION
LEG_NAMES = ("FR", "FL", "BR", "BL")
DEFAULT_STALL_S = 5.0
STAND_GRACE_S = 1.5  # simulator seconds from the operator's stand-up to judge "never stood up" (stand-up: 1 s)


def yaw_of(q):
    w, x, y, z = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def tilt_of(q):
    """Angle between the body z axis and the world z axis [rad]."""
    w, x, y, z = q
    n = math.sqrt(w * w + x * x + y * y + z * z) or 1.0
    w, x, y, z = w / n, x / n, y / n, z / n
    zz = 1.0 - 2.0 * (x * x + y * y)
    return math.acos(max(-1.0, min(1.0, zz)))


class RunCollector:
    def __init__(self, fall_height=0.12, stand_height=0.2, max_tilt=1.0, settle_s=1.0):
        self.fall_height, self.stand_height, self.max_tilt, self.settle_s = fall_height, stand_height, max_tilt, settle_s
        self.counts, self.bad, self.nan = {}, 0, 0
        self.nan_channels = set()
        self.cmd, self.cmd_vx_since = None, None
        self.last_seq, self.seq_gaps, self.seq_restarts = None, 0, 0
        self.last_seq_t = None
        # Gaps seen in the log, as (channel, t_before, t_after, missing): the material to tell the log's loss
        # from the robot's.
        self.gap_windows = []
        self.last_step, self.last_step_t, self.step_diffs = None, None, []
        self.first_status = None
        self.was_up, self.fell, self.fall_reason = False, False, ""
        self.first_p, self.last_p, self.path = None, None, 0.0
        self.truth_t0, self.truth_t1, self.rtf = None, None, []
        self.ex, self.ex_steady, self.eyaw = [], [], []
        self.rpc_rate_loco, self.rpc_rate_all, self.solve_ms = [], [], []
        self.status = None
        self.deadline_misses = 0
        self.legs_answered = [False] * 4
        self.plan_utimes_loco, self.plan_utimes_all = [], []
        self.last_t = None            # receive time of the last message of any channel
        self.last_advance_t = None    # receive time of the last SIM_TRUTH whose step advanced
        self.max_stall = 0.0
        self.first_status_t = None    # stalls count from the controller's first report (start-up waits do not)
        self.stand_asked = False      # the operator asked for stand-up, stand or locomotion
        self.stand_asked_utime = None # the simulator time then (the next SIM_TRUTH's)

    def feed(self, channel, data, t_s):
        msg = cheetah_lcm.decode(channel, data)
        if msg is None:
            if channel in cheetah_lcm.channel_types():
                self.bad += 1
            return
        self.counts[channel] = self.counts.get(channel, 0) + 1
        self.last_t = t_s if self.last_t is None else max(self.last_t, t_s)
        if cheetah_lcm.non_finite(msg):
            self.nan += 1
            self.nan_channels.add(channel)
            return
        handler = getattr(self, "_on_" + channel.lower(), None)
        if handler:
            handler(msg, t_s)

    def _on_operator_cmd(self, m, t_s):
        if self.last_seq is not None:
            if m.seq > self.last_seq + 1:
                self.seq_gaps += m.seq - self.last_seq - 1
                self.gap_windows.append(("OPERATOR_CMD", self.last_seq_t, t_s, m.seq - self.last_seq - 1))
            elif m.seq <= self.last_seq:
                self.seq_restarts += 1
        self.last_seq, self.last_seq_t = m.seq, t_s
        if m.mode in BALANCING_MODES and not m.estop:
            self.stand_asked = True
        if self.cmd is None or abs(self.cmd.v_des_B[0] - m.v_des_B[0]) > 1e-9 or self.cmd.mode != m.mode:
            self.cmd_vx_since = t_s
        self.cmd = m

    def _on_sim_truth(self, m, t_s):
        if self.last_step is not None and m.step > self.last_step:
            self.step_diffs.append((self.last_step_t, t_s, m.step - self.last_step))
        if self.last_step is None or m.step > self.last_step:
            if self.last_advance_t is not None and self.first_status_t is not None:
                self.max_stall = max(self.max_stall, t_s - max(self.last_advance_t, self.first_status_t))
            self.last_advance_t = t_s
        self.last_step, self.last_step_t = m.step, t_s
        p, q = m.p_W, m.quat_WB
        if self.first_p is None:
            self.first_p, self.truth_t0 = p, m.utime
        if self.last_p is not None:
            self.path += math.hypot(p[0] - self.last_p[0], p[1] - self.last_p[1])
        self.last_p, self.truth_t1 = p, m.utime
        if self.stand_asked and self.stand_asked_utime is None:
            self.stand_asked_utime = m.utime
        self.rtf.append(m.real_time_factor)
        # "Up" counts once the controller stands the robot: a robot that sinks while nobody controls it yet
        # (the simulator starts before the controller) has not fallen.
        if p[2] >= self.stand_height and self.status is not None and self.status.mode in BALANCING_MODES:
            self.was_up = True
        tilt = tilt_of(q)
        if not self.fell and tilt > self.max_tilt:
            self.fell, self.fall_reason = True, "tilt %.2f rad at sim %.2f s" % (tilt, m.utime * 1e-6)
        if not self.fell and self.was_up and p[2] < self.fall_height:
            self.fell, self.fall_reason = True, "CoM at %.3f m at sim %.2f s" % (p[2], m.utime * 1e-6)
        c = self.cmd
        if c is not None and c.mode == MODE_LOCOMOTION and not c.estop:
            yaw = yaw_of(q)
            v_fwd = math.cos(yaw) * m.v_W[0] + math.sin(yaw) * m.v_W[1]
            e = v_fwd - c.v_des_B[0]
            self.ex.append(e)
            if t_s - self.cmd_vx_since >= self.settle_s:
                self.ex_steady.append(e)
            self.eyaw.append(m.omega_B[2] - c.yaw_rate_des)

    def _on_controller_status(self, m, t_s):
        if self.first_status is None:
            self.first_status, self.first_status_t = m, t_s
        self.status = m
        for leg in range(4):
            if m.leg_ok[leg]:
                self.legs_answered[leg] = True
        self.rpc_rate_all.append(m.rpc_rate_hz)
        if m.mode == MODE_LOCOMOTION:
            self.rpc_rate_loco.append(m.rpc_rate_hz)
        self.deadline_misses = max(self.deadline_misses, m.deadline_misses)

    def _on_rpc_plan(self, m, t_s):
        self.solve_ms.append(m.solve_time_ms)
        self.plan_utimes_all.append(m.utime)
        if self.status is not None and self.status.mode == MODE_LOCOMOTION:
            self.plan_utimes_loco.append(m.utime)

    def applied_plan_rate(self):
        """Applied plans per second of the controller's clock (see the module doc, rpc_rate_hz), or None."""
        u = self.plan_utimes_loco if len(self.plan_utimes_loco) >= 2 else self.plan_utimes_all
        if len(u) < 2 or max(u) <= min(u):
            return None
        return (len(u) - 1) / ((max(u) - min(u)) * 1e-6)

    def stood_up(self):
        """True once up; False when the operator asked to stand STAND_GRACE_S of simulator time before the end
        and the robot never got up; None when not to be judged (never asked, too short, no truth or status)."""
        if self.was_up:
            return True
        if self.first_status is None or self.stand_asked_utime is None:
            return None
        return False if (self.truth_t1 - self.stand_asked_utime) * 1e-6 >= STAND_GRACE_S else None

    def sim_stall_s(self):
        if self.last_advance_t is None:
            return None
        if self.first_status_t is None:
            return self.max_stall
        return max(self.max_stall, self.last_t - max(self.last_advance_t, self.first_status_t))

    def truth_gap_windows(self):
        """SIM_TRUTH gaps: step differences over the simulator's stride (the most common difference)."""
        if not self.step_diffs:
            return []
        diffs = [d for _, _, d in self.step_diffs]
        stride = max(set(diffs), key=lambda d: (diffs.count(d), -d))
        return [("SIM_TRUTH", t0, t1, d // stride - 1) for t0, t1, d in self.step_diffs if d >= 2 * stride]

    def log_loss(self):
        """What the log lost, told apart from what the robot lost (see the module doc, log_loss)."""
        truth = self.truth_gap_windows()
        operator = [w for w in self.gap_windows if w[0] == "OPERATOR_CMD"]
        overlaps = lambda a, b: a[1] <= b[2] and b[1] <= a[2]  # noqa: E731
        in_drop = [o for o in operator if any(overlaps(o, t) for t in truth)]
        drop_windows = len(in_drop)  # two publishers of different processes missing at the same moment
        robot = self.robot_operator_gaps()
        if robot is not None:
            operator_missing = max(0, self.seq_gaps - robot)
        else:
            operator_missing = sum(o[3] for o in in_drop)
        truth_missing = sum(t[3] for t in truth)
        return {
            "sim_truth_missing": truth_missing,
            "operator_seq_missing": operator_missing,
            "drop_windows": drop_windows,
            "lossy": bool(truth_missing or operator_missing or drop_windows),
        }

    def robot_operator_gaps(self):
        """Operator sequence gaps the controller itself counted over the logged span, or None."""
        first, last = self.first_status, self.status
        if first is None or not hasattr(last, "operator_seq_gaps") or last is first:
            return None
        return max(0, last.operator_seq_gaps - first.operator_seq_gaps)

    def metrics(self):
        rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v)) if v else None  # noqa: E731
        med = lambda v: statistics.median(v) if v else None  # noqa: E731
        have_truth = self.first_p is not None
        s = self.status
        return {
            "fell": self.fell if have_truth else None,
            "fall_reason": self.fall_reason,
            "distance_m": self.path if have_truth else None,
            "displacement_m": math.hypot(self.last_p[0] - self.first_p[0], self.last_p[1] - self.first_p[1])
            if have_truth else None,
            "sim_time_s": (self.truth_t1 - self.truth_t0) * 1e-6 if have_truth else None,
            "real_time_factor_median": med(self.rtf),
            "vx_rmse": rms(self.ex),
            "vx_rmse_steady": rms(self.ex_steady),
            "yaw_rate_rmse": rms(self.eyaw),
            "tracking_samples": len(self.ex),
            "rpc_rate_hz": self.applied_plan_rate(),
            "rpc_plans_applied": len(self.plan_utimes_all),
            "rpc_rate_hz_median": med(self.rpc_rate_loco or self.rpc_rate_all),
            "stood_up": self.stood_up(),
            "legs_never_answered": [LEG_NAMES[l] for l in range(4) if not self.legs_answered[l]]
            if s is not None else None,
            "sim_stall_s": self.sim_stall_s(),
            "solve_ms_median": med(self.solve_ms),
            "deadline_misses": self.deadline_misses if s is not None else None,
            "fallback_fraction_last": s.fallback_fraction if s is not None else None,
            "can_timeouts": s.can_timeouts if s is not None else None,
            "controller_bad_messages": s.bad_messages if s is not None else None,
            "controller_message": s.message if s is not None else None,
            "nan_messages": self.nan,
            "nan_channels": sorted(self.nan_channels),
            "bad_messages": self.bad,
            "operator_seq_gaps": self.seq_gaps,
            "operator_seq_gaps_robot": self.robot_operator_gaps(),
            "log_loss": self.log_loss(),
            "operator_seq_restarts": self.seq_restarts,
            "counts": dict(sorted(self.counts.items())),
        }


def add_collector_args(ap):
    ap.add_argument("--fall-height", type=float, default=0.12)
    ap.add_argument("--stand-height", type=float, default=0.2)
    ap.add_argument("--max-tilt", type=float, default=1.0)
    ap.add_argument("--settle-s", type=float, default=1.0)
    ap.add_argument("--out", required=True)
    ap.add_argument("--build", help="build folder with lcmtypes/python")


def make_collector(a):
    for name in ("fall_height", "stand_height", "max_tilt", "settle_s"):
        if not math.isfinite(getattr(a, name)):
            sys.exit("run_summary: --%s must be finite" % name.replace("_", "-"))
    return RunCollector(a.fall_height, a.stand_height, a.max_tilt, a.settle_s)


def write_json(path, obj):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(obj, f, indent=1)
    os.replace(tmp, path)


def fmt(v, spec):
    return "n/a" if v is None else format(v, spec)


def read_stats_line(path):
    """The JSON of the last `STATS {...}` line of a process log, or None (no file, no line, bad JSON)."""
    try:
        with open(path, errors="replace") as f:
            lines = [l for l in f if l.startswith("STATS {")]
    except OSError:
        return None
    try:
        return json.loads(lines[-1][len("STATS "):]) if lines else None
    except ValueError:
        return None


def timing_from_stats(ctrl, sim):
    """The loop and pacing keys of the summary from the controller's and the simulator's STATS (either None)."""
    out = {}
    if ctrl is not None:
        ticks = ctrl.get("ticks")
        out.update({
            "ticks": ticks,
            "deadline_misses": ctrl.get("deadline_misses"),
            "ticks_skipped": ctrl.get("ticks_skipped"),
            "deadline_miss_fraction": (ctrl.get("deadline_misses") or 0) / ticks if ticks else None,
            "lateness_us_p50": ctrl.get("lateness_us_p50"),
            "lateness_us_p99": ctrl.get("lateness_us_p99"),
            "lateness_us_max": ctrl.get("lateness_us_max"),
        })
    if sim is not None:
        out.update({
            "sim_steps": sim.get("steps"),
            "sim_behind": sim.get("behind"),
            "sim_lateness_us_p50": sim.get("lateness_us_p50"),
            "sim_lateness_us_p99": sim.get("lateness_us_p99"),
            "sim_lateness_us_max": sim.get("lateness_us_max"),
        })
    return out


def operator_gaps_text(out):
    """The operator gaps as the robot saw them, with the log's own loss said apart."""
    log_gaps, robot = out["operator_seq_gaps"], out.get("operator_seq_gaps_robot")
    if robot is None:
        missing = (out.get("log_loss") or {}).get("operator_seq_missing", 0)
        if missing:
            return "operator seq gaps %d in the log (%d of them in log drop windows)" % (log_gaps, missing)
        return "operator seq gaps %d" % log_gaps
    if robot == log_gaps:
        return "operator seq gaps %d (as the controller counted)" % robot
    return "operator seq gaps %d at the controller (the log misses %d: the log's loss)" % (robot, log_gaps - robot) \
        if log_gaps > robot else "operator seq gaps %d at the controller (%d in the log)" % (robot, log_gaps)


def run_failures(out, processes, stall_s=DEFAULT_STALL_S):
    """Why the run failed (one line each; empty: it did not).  Metrics of an older summary without a key
    are not judged on it."""
    why = []
    bad = ["%s=%d" % kv for kv in processes.items() if kv[1] != 0]
    if not processes:
        why.append("no process exit statuses")
    elif bad:
        why.append("process(es) not ok: " + " ".join(bad))
    counts = out.get("counts") or {}
    sim_ran = any(n.startswith("cheetah-sim") for n in processes)
    ctrl_ran = any(n.startswith("cheetah-ctrl") for n in processes)
    if sim_ran and not counts.get("SIM_TRUTH"):
        why.append("no SIM_TRUTH received: the simulator never stepped (or publishes on another LCM URL)")
    if ctrl_ran and not counts.get("CONTROLLER_STATUS"):
        why.append("no CONTROLLER_STATUS received: the controller never reported (or publishes on another LCM URL)")
    if out.get("fell"):
        why.append("the robot fell: " + out.get("fall_reason", ""))
    legs = out.get("legs_never_answered")
    if legs:
        why.append("leg(s) %s never answered (CAN timeouts %s)" % (
            " ".join(legs), fmt(out.get("can_timeouts"), "d")))
    if out.get("stood_up") is False:
        why.append("the robot never stood up (CoM never above the stand height while the controller balanced)")
    stall = out.get("sim_stall_s")
    if stall is not None and stall >= stall_s:
        why.append("the simulator stalled: SIM_TRUTH did not advance for %.1f s of wall time while other "
                   "messages arrived" % stall)
    return why


def report(metrics, processes, as_json, lockstep=False, stats=None, host_steal_ms=None, stall_s=DEFAULT_STALL_S):
    out = dict(metrics)
    stats = stats or {}
    out.update(timing_from_stats(stats.get("cheetah-ctrl"), stats.get("cheetah-sim")))
    if host_steal_ms is not None:
        out["host_steal_ms"] = host_steal_ms
    out["processes"] = processes
    out["processes_ok"] = bool(processes) and all(rc == 0 for rc in processes.values())
    out["failures"] = run_failures(out, processes, stall_s)
    out["ok"] = not out["failures"]
    if as_json:
        print(json.dumps(out, sort_keys=True))
        for reason in out["failures"]:
            print("run_summary: run FAILED: %s" % reason, file=sys.stderr)
        return out
    fell = "n/a (no SIM_TRUTH)" if out["fell"] is None else ("YES: " + out["fall_reason"] if out["fell"] else "no")
    print("run summary")
    print("  fell:               %s" % fell)
    print("  distance:           %s m (displacement %s m) over %s s sim time" % (
        fmt(out["distance_m"], ".2f"), fmt(out["displacement_m"], ".2f"), fmt(out["sim_time_s"], ".1f")))
    print("  vx tracking RMSE:   %s m/s (steady %s m/s, %d samples), yaw rate RMSE %s rad/s" % (
        fmt(out["vx_rmse"], ".3f"), fmt(out["vx_rmse_steady"], ".3f"), out["tracking_samples"],
        fmt(out["yaw_rate_rmse"], ".3f")))
    print("  RPC solve rate:     %s Hz of applied plans (%s plans), solve %s ms median; the controller's "
          "reports %s Hz median" % (
              fmt(out.get("rpc_rate_hz"), ".1f"), fmt(out.get("rpc_plans_applied"), "d"),
              fmt(out["solve_ms_median"], ".1f"), fmt(out["rpc_rate_hz_median"], ".1f")))
    of_ticks = ""
    if out.get("ticks"):
        of_ticks = " of %d ticks (%.3f%%), %s skipped" % (
            out["ticks"], 100.0 * out["deadline_miss_fraction"], fmt(out.get("ticks_skipped"), "d"))
    if lockstep:  # no deadline in lockstep: the count is of ticks that took over one period of wall time
        print("  deadline misses:    %s%s (lockstep: ticks over one period of wall time, not missed deadlines)" %
              (fmt(out["deadline_misses"], "d"), of_ticks))
    else:
        print("  deadline misses:    %s%s" % (fmt(out["deadline_misses"], "d"), of_ticks))
        if out.get("lateness_us_p99") is not None:
            print("  loop lateness:      p50 %s us, p99 %s us, max %s us" % (
                fmt(out["lateness_us_p50"], ".0f"), fmt(out["lateness_us_p99"], ".0f"),
                fmt(out["lateness_us_max"], ".0f")))
        if out.get("host_steal_ms") is not None:
            print("  host steal:         %d ms of CPU taken by the hypervisor during the run" % out["host_steal_ms"])
        if out.get("sim_lateness_us_p99") is not None:
            print("  simulator pacing:   %s steps, %s over 5 ms late; lateness p50 %s us, p99 %s us, max %s us" % (
                fmt(out["sim_steps"], "d"), fmt(out["sim_behind"], "d"), fmt(out["sim_lateness_us_p50"], ".0f"),
                fmt(out["sim_lateness_us_p99"], ".0f"), fmt(out["sim_lateness_us_max"], ".0f")))
    print("  NaN messages:       %d%s, undecodable %d, %s" % (
        out["nan_messages"], " on " + ",".join(out["nan_channels"]) if out["nan_channels"] else "",
        out["bad_messages"], operator_gaps_text(out)))
    loss = out.get("log_loss") or {}
    if loss.get("lossy"):
        print("  log:                LOSSY, the recording dropped messages the robot received: %d SIM_TRUTH, %d "
              "OPERATOR_CMD missing (%d drop windows); rates and gaps from it are the log's, not the robot's" % (
                  loss["sim_truth_missing"], loss["operator_seq_missing"], loss["drop_windows"]))
    print("  processes:          %s -> %s" % (
        " ".join("%s=%d" % kv for kv in processes.items()) or "none", "ok" if out["processes_ok"] else "NOT OK"))
    if out["failures"]:
        print("  result:             FAILED")
        for reason in out["failures"]:
            print("    - %s" % reason)
    else:
        print("  result:             ok")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    li = sub.add_parser("listen")
    li.add_argument("--lcm-url", default=cheetah_lcm.DEFAULT_LCM_URL)
    li.add_argument("--duration", type=float)
    add_collector_args(li)
    lo = sub.add_parser("log")
    lo.add_argument("log")
    add_collector_args(lo)
    re_ = sub.add_parser("report")
    re_.add_argument("metrics")
    re_.add_argument("--process", action="append", default=[], metavar="NAME=RC")
    re_.add_argument("--json", action="store_true")
    re_.add_argument("--lockstep", action="store_true", help="the run was in lockstep (how the loop timing reads)")
    re_.add_argument("--host-steal-ms", type=int, help="hypervisor steal time during the run (run_sim.sh)")
    re_.add_argument("--stats", action="append", default=[], metavar="NAME=LOG",
                     help="a process log whose last STATS line to read (cheetah-ctrl, cheetah-sim)")
    re_.add_argument("--stall-s", type=float, default=DEFAULT_STALL_S,
                     help="wall-clock seconds without a simulator step that fail the run (default %(default)s)")
    a = ap.parse_args()

    if a.cmd == "report":
        try:
            with open(a.metrics) as f:
                metrics = json.load(f)
        except (OSError, ValueError) as e:
            sys.exit("run_summary: cannot read %s: %s" % (a.metrics, e))
        processes = {}
        for item in a.process:
            name, _, rc = item.partition("=")
            try:
                processes[name] = int(rc)
            except ValueError:
                sys.exit("run_summary: --process %s: expected NAME=exit-status" % item)
        stats = {}
        for item in a.stats:
            name, _, path = item.partition("=")
            if not path:
                sys.exit("run_summary: --stats %s: expected NAME=LOG" % item)
            stats[name] = read_stats_line(path)
        if not (a.stall_s > 0 and math.isfinite(a.stall_s)):
            sys.exit("run_summary: --stall-s must be a positive number")
        out = report(metrics, processes, a.json, a.lockstep, stats, a.host_steal_ms, a.stall_s)
        return 0 if out["ok"] else 1

    cheetah_lcm.use_build(a.build)
    collector = make_collector(a)
    if a.cmd == "log":
        if not os.path.isfile(a.log):
            sys.exit("run_summary: no log file %s" % a.log)
        try:
            for channel, data, t_s in cheetah_lcm.read_log(a.log):
                collector.feed(channel, data, t_s)
        except (IOError, ValueError) as e:
            sys.exit("run_summary: %s: %s" % (a.log, e))
    else:
        cheetah_lcm.listen(a.lcm_url, SUMMARY_CHANNELS, collector.feed, duration_s=a.duration,
                           ready_line="READY run_summary listening on %s" % a.lcm_url)
    write_json(a.out, collector.metrics())
    return 0


if __name__ == "__main__":
    sys.exit(main())
