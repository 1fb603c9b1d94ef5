"""A cheetah-run run (its --trace CSV and --plan-trace JSONL, apps/run/run_main.cpp and experiment.cpp) as the
events of a log, so the same Player replays it and the page draws it as it draws a simulation's log.

Each trace row becomes, at its time t (minus the first row's):
  SIM_TRUTH       p_W, v_W, quat_WB (from roll, pitch, yaw), the foot centres foot_x/y/z, the contact forces
                  fx/fy/fz_true, contact; q from the feet through the library's inverse kinematics
                  (cheetahrpc.Model.inverse_kinematics, lib/src/model/kinematics.cpp), so the server adds
                  legs_B as for a log;
  STATE_ESTIMATE  x_est.. yaw_est (p_W, v_W, rpy and its quat_WB);
  OPERATOR_CMD    the command the controller was following (vx_cmd, vy_cmd, yaw_rate_cmd) and the mode;
and every 0.1 s of trace a CONTROLLER_STATUS (mode, gait, plans per second, median solve time, fallback share
over the interval).  Each plan line becomes an RPC_PLAN at its arrival time t.  What the trace does not have
is zero: omega_B, qd, the estimate's feet, the plan's status and cost; CONTACT_ESTIMATE is not made (the trace
has no contact probability)."""
import csv
import json
import math
from collections import Counter

import numpy as np
from cheetah import controller_status_t, operator_command_t, rpc_plan_t, sim_truth_t, state_estimate_t

from .replay import LogEvents

LEGS = range(4)
COLUMNS = (["t", "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "vx_cmd", "vy_cmd", "yaw_rate_cmd",
            "mode", "fallback", "solve_ms", "x_est", "y_est", "z_est", "vx_est", "vy_est", "vz_est", "roll_est",
            "pitch_est", "yaw_est"]
           + [f"{c}{i}" for i in LEGS for c in ("contact", "foot_x", "foot_y", "foot_z", "fx_true", "fy_true",
                                                 "fz_true")])
PLAN_FIELDS = ("t", "t_request", "solve_ms", "iterations", "gait", "com_W", "theta", "v_W", "thetadot", "segments")
FLAGS = ["mode", "fallback"] + [f"contact{i}" for i in LEGS]   # whole numbers (the message's integers)
STATUS_PERIOD_S = 0.1   # CONTROLLER_STATUS's 10 Hz


class TraceError(ValueError):
    """A trace or plan trace that cannot be replayed; the message names the file and what is wrong."""


def rotation_rpy(roll, pitch, yaw):
    """World <- body for Z-Y-X roll, pitch, yaw (as experiment.cpp's rpy_of reads them back)."""
    cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def quat_rpy(roll, pitch, yaw):
    """(w, x, y, z) of rotation_rpy."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy]


def read_trace(path):
    """The rows as {column: float}; TraceError for a missing column, a short or non-numeric row, or no rows."""
    try:
        f = open(path, newline="")
    except OSError as e:
        raise TraceError(f"--trace {path}: {e.strerror}") from None
    with f:
        reader = csv.reader(f)
        header = next(reader, None)
        if not header:
            raise TraceError(f"--trace {path}: empty file (no header line; not a cheetah-run --trace CSV)")
        header = [h.strip() for h in header]
        missing = [c for c in COLUMNS if c not in header]
        if missing:
            raise TraceError(f"--trace {path}: missing column{'s' * (len(missing) > 1)} {', '.join(missing)} "
                             f"(not a cheetah-run --trace CSV, or an older one)")
        rows = []
        for line_no, fields in enumerate(reader, start=2):
            if not fields:
                continue
            if len(fields) != len(header):
                raise TraceError(f"--trace {path}: line {line_no} has {len(fields)} fields, the header {len(header)}")
            try:
                rows.append({name: float(v) for name, v in zip(header, fields)})
            except ValueError:
                bad = next(v for v in fields if not _is_float(v))
                raise TraceError(f"--trace {path}: line {line_no}: {bad!r} is not a number") from None
    if not rows:
        raise TraceError(f"--trace {path}: no rows (the run wrote only the header)")
    for line_no, r in enumerate(rows, start=2):
        bad = [c for c in FLAGS if not r[c].is_integer()]
        if bad:
            raise TraceError(f"--trace {path}: line {line_no}: {', '.join(bad)} not a whole number")
    if any(not math.isfinite(r["t"]) for r in rows) or any(b["t"] < a["t"] for a, b in zip(rows, rows[1:])):
        raise TraceError(f"--trace {path}: the times t are not finite and increasing")
    return rows


def _is_float(v):
    try:
        float(v)
        return True
    except ValueError:
        return False


def read_plan_trace(path):
    """The plans, one dict a line (blank lines skipped); TraceError for a line that is not a JSON plan."""
    try:
        f = open(path)
    except OSError as e:
        raise TraceError(f"--plan-trace {path}: {e.strerror}") from None
    plans = []
    with f:
        for line_no, line in enumerate(f, start=1):
            if not line.strip():
                continue
            try:
                plan = json.loads(line)
            except ValueError as e:
                raise TraceError(f"--plan-trace {path}: line {line_no} is not JSON ({e})") from None
            missing = [k for k in PLAN_FIELDS if not isinstance(plan, dict) or k not in plan]
            if missing:
                raise TraceError(f"--plan-trace {path}: line {line_no} is not a cheetah-run plan "
                                 f"(no {', '.join(missing)})")
            try:
                plan["msg"] = plan_message(plan)
            except (TypeError, ValueError, IndexError, KeyError) as e:
                raise TraceError(f"--plan-trace {path}: line {line_no}: a malformed plan ({e!r})") from None
            plans.append(plan)
    return plans


def plan_message(p):
    """A plan line as the controller publishes it (apps/controller/messages.cpp fill_rpc_plan): knots 0..n-1
    of x = [p, Theta, pdot, Thetadot], per segment dt, contact, r_W and f_W by leg."""
    segments = p["segments"]
    m = rpc_plan_t()
    m.utime = int(round(float(p["t_request"]) * 1e6))
    m.n = len(segments)
    m.dt = [float(s["dt"]) for s in segments]
    m.x = [[float(v) for key in ("com_W", "theta", "v_W", "thetadot") for v in _vec3(p[key][k])]
           for k in range(m.n)]
    m.contact = [[int(s["contact"][leg]) for leg in LEGS] for s in segments]
    m.r_W = [[float(v) for leg in LEGS for v in _vec3(s["r_W"][leg])] for s in segments]
    m.f_W = [[float(v) for leg in LEGS for v in _vec3(s["f_W"][leg])] for s in segments]
    m.solve_time_ms = float(p["solve_ms"])
    m.iterations = int(p["iterations"])
    m.status = 0       # not in the plan trace
    m.cost = 0.0
    return m


def _vec3(v):
    if len(v) != 3:
        raise ValueError(f"{v!r} is not 3 numbers")
    return v


class JointAngles:
    """q (12) for feet in the world, by the library's inverse kinematics of the robot file (knee-backward)."""

    def __init__(self, robot):
        try:
            import cheetahrpc
            self.model = cheetahrpc.Model(robot.path)
        except (ImportError, OSError) as e:
            raise RuntimeError(f"--trace needs the cheetahrpc library for the legs' joint angles ({e}); "
                               f"build it (make) or set CHEETAHRPC_LIB") from None
        self.hip_B = robot.hip_B
        self.unreachable = 0

    def q(self, p_W, R_WB, feet_W):
        q = []
        for leg in LEGS:
            p_hip = R_WB.T @ (feet_W[leg] - p_W) - self.hip_B[leg]
            if not np.all(np.isfinite(p_hip)):
                q += [math.nan] * 3
                continue
            q_leg, reachable = self.model.inverse_kinematics(leg, p_hip)
            self.unreachable += not reachable
            q += q_leg.tolist()
        return q


def _row_messages(r, t0, index, joints, gait):
    utime = int(round(r["t"] * 1e6))
    truth = sim_truth_t()
    truth.utime, truth.step = utime, index
    truth.p_W = [r["x"], r["y"], r["z"]]
    truth.v_W = [r["vx"], r["vy"], r["vz"]]
    rpy = (r["roll"], r["pitch"], r["yaw"])
    truth.quat_WB = quat_rpy(*rpy)
    feet = [np.array([r[f"foot_x{i}"], r[f"foot_y{i}"], r[f"foot_z{i}"]]) for i in LEGS]
    truth.p_foot_W = [float(v) for foot in feet for v in foot]
    truth.f_foot_W = [r[f"{c}_true{i}"] for i in LEGS for c in ("fx", "fy", "fz")]
    truth.contact = [int(r[f"contact{i}"]) for i in LEGS]
    truth.q = joints.q(np.array(truth.p_W), rotation_rpy(*rpy), feet)
    est = state_estimate_t()
    est.utime = utime
    est.p_W = [r["x_est"], r["y_est"], r["z_est"]]
    est.v_W = [r["vx_est"], r["vy_est"], r["vz_est"]]
    est.rpy = [r["roll_est"], r["pitch_est"], r["yaw_est"]]
    est.quat_WB = quat_rpy(*est.rpy)
    cmd = operator_command_t()
    cmd.utime, cmd.seq = utime, index
    cmd.v_des_B = [r["vx_cmd"], r["vy_cmd"]]
    cmd.yaw_rate_des = r["yaw_rate_cmd"]
    cmd.mode = int(r["mode"])
    cmd.gait = gait
    t = r["t"] - t0
    return [(t, "SIM_TRUTH", truth.encode()), (t, "STATE_ESTIMATE", est.encode()), (t, "OPERATOR_CMD", cmd.encode())]


def _status(rows, t, gait):
    """CONTROLLER_STATUS over the trace rows of one interval, as the controller's StatusAccumulator sums it."""
    m = controller_status_t()
    m.utime = int(round(rows[-1]["t"] * 1e6))
    m.mode = int(rows[-1]["mode"])
    m.gait = gait
    solves = [r["solve_ms"] for r in rows if r["solve_ms"] > 0]
    span = max(rows[-1]["t"] - rows[0]["t"], STATUS_PERIOD_S)
    m.rpc_rate_hz = len(solves) / span
    m.solve_ms_median = float(np.median(solves)) if solves else 0.0
    balancing = [r for r in rows if int(r["mode"]) in (2, 3)]
    m.fallback_fraction = sum(r["fallback"] > 0 for r in balancing) / len(balancing) if balancing else 0.0
    m.message = "cheetah-run trace"
    return (t, "CONTROLLER_STATUS", m.encode())


def run_events(trace_path, plan_path, robot):
    """The run as LogEvents (times from the trace's first row); TraceError for a bad file."""
    rows = read_trace(trace_path)
    plans = read_plan_trace(plan_path) if plan_path else []
    t0, t_end = rows[0]["t"], rows[-1]["t"]
    if plans and not any(t0 <= float(p["t"]) <= t_end for p in plans):
        raise TraceError(f"--plan-trace {plan_path}: no plan arrives within the trace's {t0:g}-{t_end:g} s "
                         f"(not the same run?)")
    joints = JointAngles(robot)
    events, skipped = [], Counter()
    for p in plans:
        if t0 <= float(p["t"]) <= t_end:
            events.append((float(p["t"]) - t0, "RPC_PLAN", p["msg"].encode()))
        else:
            skipped["RPC_PLAN (outside the trace)"] += 1
    plan_times = [float(p["t"]) for p in plans]
    interval, next_status, gait, k = [], t0 + STATUS_PERIOD_S, "", 0
    for index, r in enumerate(rows):
        while k < len(plans) and plan_times[k] <= r["t"]:
            gait, k = str(plans[k]["gait"]), k + 1
        events += _row_messages(r, t0, index, joints, gait)
        interval.append(r)
        if r["t"] >= next_status or index == len(rows) - 1:
            events.append(_status(interval, r["t"] - t0, gait))
            interval, next_status = [], r["t"] + STATUS_PERIOD_S
    log = LogEvents(events, skipped, trace_path + (f" + {plan_path}" if plan_path else ""))
    log.unreachable_feet = joints.unreachable
    log.rows = len(rows)
    standing = [r["z"] for r in rows if int(r["mode"]) in (2, 3)]   # stand, locomotion
    log.height_ratio = float(np.median(standing)) / robot.nominal_height if standing else None
    return log


def robot_mismatch(log, robot):
    """A note when the trace does not look like `robot`'s run (neither file names the robot), else None."""
    why = []
    if log.unreachable_feet:
        why.append(f"{log.unreachable_feet} of {4 * log.rows} feet are out of its legs' reach (drawn stretched "
                   f"towards them)")
    if log.height_ratio is not None and not 0.7 <= log.height_ratio <= 1.3:
        why.append(f"the trunk stands at {log.height_ratio:.2f} times its nominal height")
    if not why:
        return None
    return f"the trace does not look like {robot.name}'s: {'; '.join(why)}. Is --robot the run's robot?"
