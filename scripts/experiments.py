#!/usr/bin/env python3
"""The thesis experiments in simulation: runs every experiment of config/experiments/experiments.yaml through
cheetah-run on the sweep engine (cheetahrpc.sweep: a local Dask cluster of --jobs threads, or --scheduler),
each over --seeds K seeds (cheetah-run --seed 1..K, default 5) and, for push rows with `azimuths`, over every
push direction; checks each run against the row's physical pass criteria and writes docs/results.md (per row
the runs passed k/K, each metric's median and worst run, our numbers beside the thesis' own; PASS only when
every run passes) and the plots of docs/plots/ (from each row's first run, seed 1).

  experiments.py [--build DIR] [--jobs N] [--seeds K] [--scheduler tcp://HOST:PORT] [--only PATTERN ...]
                 [--report-only] [--strict]
  experiments.py --config FILE --seeds 1 --pass-lines --no-report     # PASS/FAIL/SKIP lines (test/scripts)

The runs are stored by the engine in DIR/experiments/ (jobs/<key>.json, results.csv with provenance), keyed
by their arguments and the build: a rerun takes the finished runs from there and runs the rest (resume).
index.json says which runs make up each row, traces/ holds the traces.  --report-only rebuilds the report.
Exit status: 0 when the runs were carried out and the report written (even if rows FAIL; --strict: 1 then),
1 when the sweep could not run or was interrupted, 2 on a bad configuration or missing binary.
Format of the experiment file and the criteria: docs/experiments.md.
"""
import argparse
import ast
import csv
import datetime
import fnmatch
import json
import math
import os
import shlex
import statistics
import subprocess
import socket
import sys
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "python"))
from cheetahrpc import gains, sweep  # noqa: E402

DEFAULT_SEEDS = 5
INDEX_NAME = "index.json"
DEFAULT_CONFIG = os.path.join("config", "experiments", "experiments.yaml")
LEGS = ("FR", "FL", "BR", "BL")

# Metrics of `cheetah-run --json` (apps/run/run_metrics.cpp) and those derived here from the trace:
# name -> (label in the report, format).
METRICS = {
    "fell": ("fell", None),
    "time_to_fall_s": ("fell at", "{:.2f} s"),
    "vx_rmse": ("vx rmse", "{:.3f} m/s"),
    "vy_rmse": ("vy rmse", "{:.3f} m/s"),
    "yaw_rate_rmse": ("yaw-rate rmse", "{:.3f} rad/s"),
    "max_abs_roll_deg": ("max roll", "{:.2f} deg"),
    "max_abs_pitch_deg": ("max pitch", "{:.2f} deg"),
    "mean_abs_roll_deg": ("mean roll", "{:.2f} deg"),
    "mean_abs_pitch_deg": ("mean pitch", "{:.2f} deg"),
    "recovered": ("recovered", None),
    "recovery_time_s": ("recovery", "{:.2f} s"),
    "rpc_solves": ("solves", "{:d}"),
    "rpc_failures": ("failed solves", "{:d}"),
    "rpc_rate_hz_median": ("solve rate", "{:.0f} Hz"),
    "solve_ms_median": ("solve median", "{:.1f} ms"),
    "solve_ms_p99": ("solve p99", "{:.1f} ms"),
    "fallback_fraction": ("on heuristics", "{:.0%}"),
    "est_pos_err_m": ("est. pos. err.", "{:.3f} m"),
    "est_vel_rmse": ("est. vel. rmse", "{:.3f} m/s"),
    "real_time_factor": ("real-time factor", "{:.2f}"),
    "distance_m": ("distance", "{:.2f} m"),
    "duration_s": ("duration", "{:.1f} s"),
    "settled_s": ("standing again at", "{:.2f} s"),
    "touchdown_s": ("touchdown", "{:.2f} s"),
    "max_abs_yaw_rate": ("max yaw rate", "{:.2f} rad/s"),
}
DERIVED = ("settled_s", "touchdown_s", "max_abs_yaw_rate")
CRITERION_FUNCS = {"abs": abs, "max": max, "min": min}
EXPERIMENT_KEYS = {"name", "title", "group", "args", "pass", "show", "thesis", "requires", "rate_hz", "settle_from_s",
                   "measured",
                   "azimuths"}
PLOT_KEYS = {"grf", "footsteps", "velocity", "turn_rate", "solve_time", "solve_rate", "push_states"}
# Settled (derived from the trace): velocity error, vertical speed, tilt and height change bounds held for 1 s.
SETTLE = {"vel_err": 0.25, "vz": 0.15, "tilt_deg": 10.0, "dz": 0.03, "window_s": 1.0}


class ConfigError(Exception):
    """A bad experiment file; the message names the file and the key."""


# ------------------------------------------------------------------------------------------------ criteria
class Criterion:
    """One pass criterion: a small expression over metric names (comparisons, and/or/not, + - * /, abs, max,
    min).  Parsed once; anything else is refused at load time."""

    _ALLOWED = (ast.Expression, ast.BoolOp, ast.And, ast.Or, ast.UnaryOp, ast.Not, ast.USub, ast.Compare,
                ast.Lt, ast.LtE, ast.Gt, ast.GtE, ast.Eq, ast.NotEq, ast.BinOp, ast.Add, ast.Sub, ast.Mult,
                ast.Div, ast.Name, ast.Load, ast.Constant, ast.Call)

    def __init__(self, text, where):
        self.text = text
        try:
            self.tree = ast.parse(text, mode="eval")
        except SyntaxError:
            raise ConfigError(f"{where}: expected an expression, got '{text}'")
        self.names = set()
        for node in ast.walk(self.tree):
            if not isinstance(node, self._ALLOWED):
                raise ConfigError(f"{where}: '{text}': {type(node).__name__} is not allowed in a criterion")
            if isinstance(node, ast.Call):
                if not isinstance(node.func, ast.Name) or node.func.id not in CRITERION_FUNCS or node.keywords:
                    raise ConfigError(f"{where}: '{text}': only abs(), max() and min() may be called")
            elif isinstance(node, ast.Name) and node.id not in CRITERION_FUNCS:
                if node.id not in METRICS and node.id not in ("True", "False"):
                    raise ConfigError(f"{where}: '{text}': unknown metric '{node.id}'")
                self.names.add(node.id)
            elif isinstance(node, ast.Constant) and not isinstance(node.value, (int, float, bool)):
                raise ConfigError(f"{where}: '{text}': only numbers and true/false are allowed as constants")

    def evaluate(self, metrics):
        """(holds, why): why names the values when it does not hold."""
        missing = sorted(n for n in self.names if metrics.get(n) is None)
        if missing:
            return False, f"{self.text}: {', '.join(missing)} not measured"
        try:
            ok = bool(self._eval(self.tree.body, metrics))
        except (TypeError, ZeroDivisionError, ValueError) as e:
            return False, f"{self.text}: {e}"
        if ok:
            return True, ""
        values = ", ".join((format_value(n, metrics[n], metrics) if n == "fell" else
                            f"{n} = {format_value(n, metrics[n])}") for n in sorted(self.names))
        return False, f"{self.text} ({values})"

    def _eval(self, node, m):
        if isinstance(node, ast.BoolOp):
            vals = (self._eval(v, m) for v in node.values)
            return all(vals) if isinstance(node.op, ast.And) else any(vals)
        if isinstance(node, ast.UnaryOp):
            v = self._eval(node.operand, m)
            return (not v) if isinstance(node.op, ast.Not) else -v
        if isinstance(node, ast.Compare):
            left = self._eval(node.left, m)
            for op, right_node in zip(node.ops, node.comparators):
                right = self._eval(right_node, m)
                ok = {ast.Lt: left < right, ast.LtE: left <= right, ast.Gt: left > right, ast.GtE: left >= right,
                      ast.Eq: left == right, ast.NotEq: left != right}[type(op)]
                if not ok:
                    return False
                left = right
            return True
        if isinstance(node, ast.BinOp):
            a, b = self._eval(node.left, m), self._eval(node.right, m)
            if isinstance(node.op, ast.Div):
                return a / b
            return {ast.Add: a + b, ast.Sub: a - b, ast.Mult: a * b}[type(node.op)]
        if isinstance(node, ast.Call):
            return CRITERION_FUNCS[node.func.id](*(self._eval(a, m) for a in node.args))
        if isinstance(node, ast.Name):
            return {"True": True, "False": False}[node.id] if node.id in ("True", "False") else m[node.id]
        return node.value


# ------------------------------------------------------------------------------------------------- config
class Experiment:
    """One run of the experiment file; `key(sub)` names a key of it in error messages."""

    def __init__(self, d, key):
        self.name = d["name"]
        self.title = str(d.get("title", self.name))
        self.group = d.get("group", "")
        self.args = shlex.split(str(d.get("args", "")))
        self.criteria = [Criterion(str(c), key(f"pass[{i}]")) for i, c in enumerate(d.get("pass") or [])]
        self.show = list(d.get("show") or [])
        self.thesis = str(d.get("thesis", "-"))
        self.requires = d.get("requires")
        self.rate_hz = d.get("rate_hz")
        self.measured = d.get("measured", False)
        if not isinstance(self.measured, bool):
            raise ConfigError(f"{key('measured')}: expected true or false")
        if self.rate_hz is not None and self.rate_hz != "free" and (
                isinstance(self.rate_hz, bool) or not isinstance(self.rate_hz, (int, float)) or self.rate_hz <= 0):
            raise ConfigError(f"{key('rate_hz')}: expected a positive rate in Hz or free")
        self.settle_from_s = d.get("settle_from_s", 0.0)
        if isinstance(self.settle_from_s, bool) or not isinstance(self.settle_from_s, (int, float)):
            raise ConfigError(f"{key('settle_from_s')}: expected a time in seconds")
        for flag in ("--json", "--trace", "--plan-trace", "--seed"):
            if flag in self.args:
                raise ConfigError(f"{key('args')}: {flag} is added by the harness")
        self.azimuths = d.get("azimuths")
        if self.azimuths is not None:
            if not isinstance(self.azimuths, list) or not self.azimuths or any(
                    isinstance(a, bool) or not isinstance(a, (int, float)) for a in self.azimuths):
                raise ConfigError(f"{key('azimuths')}: expected a list of push directions in degrees")
            pushes = [i for i, a in enumerate(self.args) if a == "--push"]
            if len(pushes) != 1 or pushes[0] + 1 >= len(self.args) or len(self.args[pushes[0] + 1].split(":")) != 3:
                raise ConfigError(f"{key('azimuths')}: needs exactly one --push T:NS:AZ in args")
        for i, k in enumerate(self.show):
            if k not in METRICS:
                raise ConfigError(f"{key(f'show[{i}]')}: unknown metric '{k}'")


class Config:
    def __init__(self, path, shown_as=None):
        """Loads `path`; messages name the file as `shown_as` (default: the path)."""
        self.path = shown_as or path
        file, path = path, self.path
        try:
            with open(file) as f:
                data = yaml.safe_load(f)
        except OSError as e:
            raise ConfigError(f"{path}: cannot read: {e.strerror}")
        except yaml.YAMLError as e:
            raise ConfigError(f"{path}: not valid YAML: {e}")
        if not isinstance(data, dict):
            raise ConfigError(f"{path}: key '(top level)': expected a mapping")
        for k in data:
            if k not in ("groups", "experiments", "plots", "solve_model"):
                raise ConfigError(f"{path}: key '{k}': expected one of groups, experiments, plots, solve_model")
        # The load-independent solve time of every row that neither forces a latency nor measures its solves
        # (cheetah-run --rpc-solve-model BASE_MS:PER_ITER_MS; calibrated in docs/rpc.md).
        self.solve_model = data.get("solve_model")
        if self.solve_model is not None:
            sm = self.solve_model
            if not isinstance(sm, dict) or set(sm) != {"base_ms", "per_iteration_ms"} or any(
                    isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0 for v in sm.values()):
                raise ConfigError(f"{path}: key 'solve_model': expected {{base_ms: X, per_iteration_ms: Y}}, "
                                  "both >= 0")
        self.groups = data.get("groups") or {}
        if not isinstance(self.groups, dict):
            raise ConfigError(f"{path}: key 'groups': expected a mapping of group name to title")
        exps = data.get("experiments")
        if not isinstance(exps, list) or not exps:
            raise ConfigError(f"{path}: key 'experiments': expected a non-empty list")
        self.experiments, seen = [], set()
        for i, d in enumerate(exps):
            def key(sub, i=i):
                return f"{path}: key 'experiments[{i}]{'.' + sub if sub else ''}'"
            if not isinstance(d, dict):
                raise ConfigError(f"{key('')}: expected a mapping")
            for k in d:
                if k not in EXPERIMENT_KEYS:
                    raise ConfigError(f"{key(k)}: expected one of {', '.join(sorted(EXPERIMENT_KEYS))}")
            if not isinstance(d.get("name"), str) or not d["name"]:
                raise ConfigError(f"{key('name')}: expected a name")
            if d["name"] in seen:
                raise ConfigError(f"{key('name')}: '{d['name']}' is used twice")
            seen.add(d["name"])
            if self.groups and d.get("group") not in self.groups:
                raise ConfigError(f"{key('group')}: expected one of {', '.join(self.groups)}")
            for k in ("pass", "show"):
                if d.get(k) is not None and not isinstance(d[k], list):
                    raise ConfigError(f"{key(k)}: expected a list")
            self.experiments.append(Experiment(d, key))
        self.plots = data.get("plots") or {}
        if not isinstance(self.plots, dict):
            raise ConfigError(f"{path}: key 'plots': expected a mapping")
        for k, v in self.plots.items():
            if k not in PLOT_KEYS:
                raise ConfigError(f"{path}: key 'plots.{k}': expected one of {', '.join(sorted(PLOT_KEYS))}")
            if not isinstance(v, dict):
                raise ConfigError(f"{path}: key 'plots.{k}': expected a mapping")
            for role, ref in v.items():
                if (role in ("experiment", "standing", "trotting", "disturbances") and ref not in seen) or (
                        role == "group" and ref not in self.groups):
                    raise ConfigError(f"{path}: key 'plots.{k}.{role}': no experiment or group '{ref}'")

    def get(self, name):
        return next((e for e in self.experiments if e.name == name), None)


# ------------------------------------------------------------------------------------------------- traces
def read_trace(path):
    """The CSV of `cheetah-run --trace` as {column: [float]}; None when absent or empty."""
    if not path or not os.path.exists(path):
        return None
    cols = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            for k, v in row.items():
                try:
                    cols.setdefault(k, []).append(float(v))
                except (TypeError, ValueError):
                    cols.setdefault(k, []).append(float("nan"))
    return cols if cols.get("t") else None


def derive_metrics(trace, settle_from_s=0.0, fell_at=None):
    """Metrics cheetah-run does not print, from its trace: settled_s (the first time from settle_from_s on
    from which the trunk stays upright, at the commanded velocity, without vertical motion and at a constant
    height for SETTLE['window_s']), touchdown_s (end of a free fall, when there was one) and max_abs_yaw_rate
    (the largest |yaw rate| of the trunk, truth, up to the fall when the run fell: cheetah-run traces 0.5 s
    beyond it)."""
    out = {k: None for k in DERIVED}
    if trace and trace.get("yaw_rate"):
        rates = [abs(w) for t, w in zip(trace["t"], trace["yaw_rate"])
                 if (fell_at is None or t <= fell_at) and not math.isnan(w)]
        out["max_abs_yaw_rate"] = max(rates) if rates else None
    if not trace or any(c not in trace for c in ("t", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "vx_cmd",
                                                  "vy_cmd")):
        return out
    t = trace["t"]
    n = len(t)

    def ok(i):
        c, s = math.cos(trace["yaw"][i]), math.sin(trace["yaw"][i])
        vbx = c * trace["vx"][i] + s * trace["vy"][i] - trace["vx_cmd"][i]
        vby = -s * trace["vx"][i] + c * trace["vy"][i] - trace["vy_cmd"][i]
        tilt = math.degrees(max(abs(trace["roll"][i]), abs(trace["pitch"][i])))
        return (math.hypot(vbx, vby) < SETTLE["vel_err"] and abs(trace["vz"][i]) < SETTLE["vz"]
                and tilt < SETTLE["tilt_deg"])

    start = None
    for i in range(n):
        if t[i] < settle_from_s:
            continue
        if not ok(i):
            start = None
            continue
        if start is None:
            start = i
        elif abs(trace["z"][i] - trace["z"][start]) > SETTLE["dz"]:
            start = i
        if t[i] - t[start] >= SETTLE["window_s"]:
            out["settled_s"] = t[start] - settle_from_s
            break
    falling = False
    for i in range(n):
        if trace["vz"][i] < -1.0:
            falling = True
        elif falling and trace["vz"][i] > -0.5:
            out["touchdown_s"] = t[i]
            break
    return out


# ---------------------------------------------------------------------------------------------------- runs
def cheetah_run_usage(binary):
    try:
        p = subprocess.run([binary, "--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=30)
        return p.stdout.decode(errors="replace")
    except (OSError, subprocess.TimeoutExpired):
        return ""


def push_at_azimuth(args, az):
    """args with the azimuth of its one --push T:NS:AZ replaced by az."""
    i = args.index("--push")
    t, ns, _ = args[i + 1].split(":")
    return args[:i + 1] + [f"{t}:{ns}:{az:g}"] + args[i + 2:]


def run_label(run):
    """How the report names one run of a row: its seed, and its push azimuth when the row has azimuths."""
    return f"seed {run['seed']}" + (f" az {run['azimuth']:g}" if run.get("azimuth") is not None else "")


def plotted(cfg):
    """The experiments the figures draw from their traces (the solve-rate figure reads metrics only)."""
    return {ref for v in cfg.plots.values() for role, ref in v.items()
            if role in ("experiment", "standing", "trotting", "disturbances")}


def _rel(path):
    return os.path.relpath(path, ROOT) if os.path.abspath(path).startswith(ROOT + os.sep) else os.path.abspath(path)


def solve_time_text(cfg, load):
    """How the report's runs got their solve times (the provenance of every latency)."""
    sm = cfg.solve_model

    def measured(who):
        return (f"{who} apply each plan its measured solve time after its request (the solver thread's CPU time "
                "on this machine; the thesis ran on the robot's 2nd-gen Core i7); they ran side by side with "
                f"other runs (1-minute load average {load} at the runs' starts; the RPC column gives each such "
                "row's range).")
    if sm is None:
        return ("Solver latency is simulated: rows without a forced `--rpc-latency-ms` apply each plan its "
                "measured solve time after its request. " + measured("They"))
    return (f"Solver latency is simulated and does not depend on the load: a plan is applied after its modelled "
            f"solve time, {sm['base_ms']:g} ms + {sm['per_iteration_ms']:g} ms per IPOPT iteration "
            "(`--rpc-solve-model`, calibrated on this machine, docs/rpc.md), or after a row's forced "
            "`--rpc-latency-ms`; every run is then deterministic for its seed. "
            + measured("Rows marked *measured* (`rate_free`)"))


def uses_solve_model(cfg, e):
    """True when the row's plans arrive after the file's modelled solve time (not forced, not measured)."""
    return cfg.solve_model is not None and not e.measured and "--rpc-latency-ms" not in e.args


def solve_model_args(cfg, e):
    if not uses_solve_model(cfg, e):
        return []
    return ["--rpc-solve-model", f"{cfg.solve_model['base_ms']:g}:{cfg.solve_model['per_iteration_ms']:g}"]


def robot_of(args):
    try:
        return args[args.index("--robot") + 1]
    except (ValueError, IndexError):
        return "mini_cheetah"   # cheetah-run's default


def plan_runs(cfg, exps, work, seeds, usage, weights=None):
    """{name: {"skipped": why} or {"runs": [{seed, azimuth, args, trace, plan_trace}]}}: every experiment over
    seeds 1..seeds (cheetah-run --seed, the sensor-noise and contact-solver seed) and, when it has azimuths,
    over them too.  The first run (seed 1, the first azimuth) is the representative one the figures are drawn
    from; it writes a trace when a figure uses the row, every run does when a criterion or the "ours" column
    needs a metric derived from the trace.  weights ({block: [3 values]}, e.g. a tuned set of scripts/gains.py):
    every Mini Cheetah run gets them as cheetah-run --weight (the other robots keep their own RPC file's)."""
    figs = plotted(cfg)
    plan_for = cfg.plots.get("footsteps", {}).get("experiment") if "--plan-trace" in usage else None
    out = {}
    for e in exps:
        if e.requires and e.requires not in usage:
            out[e.name] = {"skipped": f"needs cheetah-run {e.requires}"}
            continue
        needs_trace = any(n in DERIVED for n in e.show) or any(n in DERIVED for c in e.criteria for n in c.names)
        runs = []
        for az in (e.azimuths or [None]):
            for seed in range(1, seeds + 1):
                args = (push_at_azimuth(e.args, az) if az is not None else list(e.args)) + ["--seed", str(seed)]
                args += solve_model_args(cfg, e)
                if weights and robot_of(args) == "mini_cheetah":
                    args += gains.weight_args(weights)
                tag = f"{e.name}.s{seed}" + (f".az{az:g}" if az is not None else "")
                first = not runs
                trace = _rel(os.path.join(work, "traces", tag + ".csv")) if needs_trace or (
                    first and e.name in figs) else None
                plans = _rel(os.path.join(work, "traces", tag + ".plans.jsonl")) if first and e.name == plan_for \
                    else None
                args += (["--trace", trace] if trace else []) + (["--plan-trace", plans] if plans else [])
                runs.append({"seed": seed, "azimuth": az, "args": sweep.job_args(args), "trace": trace,
                             "plan_trace": plans})
        out[e.name] = {"runs": runs}
    return out


def duration_of(args):
    try:
        return float(args[args.index("--duration") + 1])
    except (ValueError, IndexError):
        return 5.0   # cheetah-run's default


def run_plan(plan, binary, work, jobs=2, scheduler=None, quiet=False):
    """Runs the planned runs through the sweep engine (cheetahrpc.sweep: resumable, keyed, retried once) into
    the store `work`; each run's key is recorded in work/index.json first, so that the rows of an interrupted
    sweep show their missing runs.  Returns the engine's summary."""
    os.makedirs(os.path.join(work, "traces"), exist_ok=True)
    version = sweep.build_version(binary, ROOT)
    runs = [r for p in plan.values() for r in p.get("runs", [])]
    for r in runs:
        r["key"] = sweep.job_key(r["args"], version, ROOT)
    index = load_index(work)
    index.update(plan)
    sweep.write_json(os.path.join(work, INDEX_NAME), index)
    log = (lambda msg: print(msg, file=sys.stderr, flush=True)) if quiet else None
    summary = {"jobs": 0, "skipped": 0, "executed": 0, "done": 0, "failed": 0}
    if runs:
        timeout = max(60 + 20 * duration_of(r["args"]) for r in runs)
        client = sweep.connect(scheduler, jobs, log)
        try:
            summary = sweep.run_sweep([r["args"] for r in runs], work, binary, client, root=ROOT, timeout=timeout,
                                      progress=not quiet, **({"log": log} if log else {}))
        finally:
            sweep.close_client(client)
    return summary


def load_index(work):
    try:
        with open(os.path.join(work, INDEX_NAME)) as f:
            d = json.load(f)
        return d if isinstance(d, dict) else {}
    except (OSError, ValueError):
        return {}


def load_runs(work, index, name):
    """A row's runs as records for evaluate (None for a run not in the store), or {"skipped": why}, or None
    when the row was never run."""
    entry = index.get(name)
    if entry is None or entry.get("skipped"):
        return entry
    store = sweep.ResultStore(work)
    out = []
    for r in entry["runs"]:
        stored = store.load(r["key"])
        if stored is None or stored.get("status") not in ("done", "failed"):
            out.append(None)
            continue
        last = (stored.get("attempts") or [{}])[-1]
        out.append({"seed": r["seed"], "azimuth": r.get("azimuth"), "status": stored["status"],
                    "error": stored.get("error"), "rc": last.get("rc"), "metrics": stored.get("metrics"),
                    "stderr": last.get("stderr_tail") or [], "wall_s": last.get("wall_s"),
                    "load_1m_start": last.get("load_1m_start"), "host": last.get("host"),
                    "trace": r.get("trace") if r.get("trace") and os.path.exists(os.path.join(ROOT, r["trace"]))
                    else None,
                    "plan_trace": r.get("plan_trace") if r.get("plan_trace") and os.path.exists(
                        os.path.join(ROOT, r["plan_trace"])) else None})
    return {"runs": out, "planned": entry["runs"]}


def evaluate(exp, rec, trace=None):
    """One run's (status, reasons, metrics): status PASS, FAIL, INFO (no criteria), SKIP or NOT RUN."""
    if rec is None:
        return "NOT RUN", [], {}
    if rec.get("skipped"):
        return "SKIP", [rec["skipped"]], {}
    m = dict(rec.get("metrics") or {})
    # rc 0: upright, 3: fell (a result, judged by the criteria); anything else: the run was not carried out.
    # The sweep engine's "failed" (after its retry) carries the error: a bad exit status, no JSON, a timeout.
    if rec.get("status") == "failed" or rec.get("rc") not in (0, 3) or not rec.get("metrics"):
        why = rec.get("error") or "; ".join(rec.get("stderr") or []) or f"exit status {rec.get('rc')}"
        return "FAIL", [f"run error: {why}"], m
    if m.get("fell") is False:
        m["time_to_fall_s"] = None
    if m.get("recovered") is False:   # cheetah-run prints -1
        m["recovery_time_s"] = None
    if trace is None and rec.get("trace"):
        trace = read_trace(os.path.join(ROOT, rec["trace"]))
    m.update(derive_metrics(trace, exp.settle_from_s, m.get("time_to_fall_s") if m.get("fell") else None))
    if not exp.criteria:
        return "INFO", [], m
    reasons = [why for ok, why in (c.evaluate(m) for c in exp.criteria) if not ok]
    return ("FAIL" if reasons else "PASS"), reasons, m


def format_value(name, v, metrics=None):
    """The value of a metric as the report prints it; `metrics` gives the fall time to a `fell` value."""
    if v is None:
        return "none"
    if name == "fell":
        t = (metrics or {}).get("time_to_fall_s")
        return ("fell" + (f" at {t:.2f} s" if t is not None and t >= 0 else "")) if v else "upright"
    if isinstance(v, bool):
        return "yes" if v else "no"
    fmt = METRICS.get(name, (name, "{:.3g}"))[1] or "{}"
    try:
        return fmt.format(int(v) if fmt == "{:d}" else v)
    except (ValueError, TypeError):
        return str(v)


def one_run_cell(exp, metrics):
    """The "ours" column of one run: the shown metrics' values."""
    parts = []
    for k in exp.show:
        v = metrics.get(k)
        if k == "time_to_fall_s":   # said by the leading "fell at" of a run that fell
            continue
        parts.append(format_value(k, v, metrics) if k == "fell" else f"{METRICS[k][0]} {format_value(k, v)}")
    if metrics.get("fell") and "fell" not in exp.show:
        parts.insert(0, format_value("fell", True, metrics))
    return ", ".join(parts)


def ours_cell(exp, metrics_list):
    """The "ours" column over a row's carried-out runs: one run's values, or for several each shown metric's
    median and worst run (worse_direction), and how many of the runs fell or recovered."""
    if len(metrics_list) == 1:
        return one_run_cell(exp, metrics_list[0])
    n = len(metrics_list)
    judged = set(exp.show) | {k for c in exp.criteria for k in c.names}   # solve times vary even then
    if all(m.get(k) == metrics_list[0].get(k) for m in metrics_list for k in judged):   # e.g. forced latency,
        # no sensor noise: every seed gives the same run
        return one_run_cell(exp, metrics_list[0]) + f" (the same in all {n} runs)"
    fell = [m for m in metrics_list if m.get("fell")]

    def fell_part():
        if not fell:
            return f"upright {n}/{n}"
        first = min((m["time_to_fall_s"] for m in fell if (m.get("time_to_fall_s") or -1) >= 0), default=None)
        return f"fell {len(fell)}/{n}" + (f" (first at {first:.2f} s)" if first is not None else "")

    parts = []
    for k in exp.show:
        if k == "time_to_fall_s":
            continue
        if k == "fell":
            parts.append(fell_part())
        elif k == "recovered":
            parts.append(f"recovered {sum(1 for m in metrics_list if m.get('recovered'))}/{n}")
        else:
            med, worst = median_and_worst(exp, k, [m.get(k) for m in metrics_list])
            w = "never" if worst is None and k in NONE_IS_WORST else format_value(k, worst)
            parts.append(f"{METRICS[k][0]} {format_value(k, med)} (worst {w})")
    if fell and "fell" not in exp.show:
        parts.insert(0, fell_part())
    return ", ".join(parts)


def rpc_cell(metrics):
    """Solve rate, solve median and share of ticks on heuristics: the context of every row (they depend on
    the load)."""
    if not metrics or "rpc_solves" not in metrics:
        return ""
    if not metrics["rpc_solves"]:
        return f"no solve arrived, {format_value('fallback_fraction', metrics.get('fallback_fraction', 0))} heuristics"
    failed = f", {metrics['rpc_failures']} failed" if metrics.get("rpc_failures") else ""
    median = (f"{format_value('solve_ms_median', metrics['solve_ms_median'])} median solve, "
              if metrics.get("solve_ms_median") is not None else "")
    return (f"{format_value('rpc_rate_hz_median', metrics.get('rpc_rate_hz_median'))}, {median}"
            f"{format_value('fallback_fraction', metrics.get('fallback_fraction', 0))} heuristics{failed}")


# ---------------------------------------------------------------------------------------------- statistics
# Which way a metric gets worse where no criterion of its row says: +1 higher is worse, -1 lower is worse.
# Every metric not named here is an error, a tilt, a time or a share that is worse when higher.
WORSE_LOWER = {"rpc_rate_hz_median", "rpc_solves", "real_time_factor", "distance_m", "time_to_fall_s", "duration_s"}
# None in these means "never": not recovered, never standing again; the worst value then.
NONE_IS_WORST = {"recovery_time_s", "settled_s"}
MOVES = ("--vx", "--vy", "--yaw-rate", "--timeline", "--gait-at")


def _worse(node, sign, out):
    """Collects {metric: {signs}} from a numeric expression: +1 when the metric growing makes it grow."""
    if isinstance(node, ast.Name) and node.id in METRICS:
        out.setdefault(node.id, set()).add(sign)
    elif isinstance(node, ast.Call) and node.func.id in ("max", "min"):   # both increase with each argument
        for a in node.args:
            _worse(a, sign, out)
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        _worse(node.operand, -sign, out)
    elif isinstance(node, ast.BinOp):
        left_pos = isinstance(node.left, ast.Constant) and node.left.value > 0
        right_pos = isinstance(node.right, ast.Constant) and node.right.value > 0
        if isinstance(node.op, ast.Add):
            _worse(node.left, sign, out)
            _worse(node.right, sign, out)
        elif isinstance(node.op, ast.Sub):
            _worse(node.left, sign, out)
            _worse(node.right, -sign, out)
        elif isinstance(node.op, ast.Mult) and (left_pos or right_pos):
            _worse(node.right if left_pos else node.left, sign, out)
        elif isinstance(node.op, ast.Div) and right_pos:
            _worse(node.left, sign, out)


def _failing(node, p, out):
    """Collects {metric: {signs}} from a criterion: +1 when the metric growing moves it towards failing (p is
    -1 under a `not`)."""
    if isinstance(node, ast.BoolOp):
        for v in node.values:
            _failing(v, p, out)
    elif isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.Not):
        _failing(node.operand, -p, out)
    elif isinstance(node, ast.Compare):
        left = node.left
        for op, right in zip(node.ops, node.comparators):
            if isinstance(op, (ast.Lt, ast.LtE)):
                _worse(left, p, out)
                _worse(right, -p, out)
            elif isinstance(op, (ast.Gt, ast.GtE)):
                _worse(left, -p, out)
                _worse(right, p, out)
            left = right


def worse_direction(exp, metric):
    """+1 when a higher value of the metric is the worse run of this row, -1 when a lower one is: what the
    row's criteria say (e.g. `distance_m >= 2.5`: lower is worse), else the metric's default (WORSE_LOWER),
    except that distance counts as drift, higher worse, on a row that stands in place."""
    signs = {}
    for c in exp.criteria:
        _failing(c.tree.body, +1, signs)
    if len(signs.get(metric, ())) == 1:
        return next(iter(signs[metric]))
    if metric == "distance_m" and "stand" in exp.args and not any(a in exp.args for a in MOVES):
        return +1
    return -1 if metric in WORSE_LOWER else +1


def median_and_worst(exp, metric, values):
    """(median, worst) of one metric over a row's carried-out runs; None values are left out of the median
    and are the worst for NONE_IS_WORST metrics."""
    known = [v for v in values if v is not None]
    if metric in NONE_IS_WORST and len(known) < len(values):
        worst = None
    elif not known:
        return None, None
    else:
        worst = max(known) if worse_direction(exp, metric) > 0 else min(known)
    return (statistics.median(known) if known else None), worst


def median_metrics(metrics_list):
    """{metric: median over the runs} of every numeric metric (the RPC column's context)."""
    out = {}
    for k in {k for m in metrics_list for k in m}:
        vals = [m.get(k) for m in metrics_list]
        nums = [v for v in vals if isinstance(v, (int, float)) and not isinstance(v, bool)]
        if nums:
            med = statistics.median(nums)
            out[k] = int(med) if all(isinstance(v, int) for v in nums) and med == int(med) else med
    return out


def evaluate_row(exp, entry):
    """A row over all its runs (seeds x azimuths): {status, passed, total, reasons, carried (the metrics of
    the runs carried out), results [(run, record, status, reasons, metrics)]}.  PASS only when every run
    passes; a run that could not be carried out is a FAIL, one not in the store makes the row NOT RUN."""
    row = {"status": "NOT RUN", "passed": 0, "total": 0, "reasons": [], "carried": [], "results": []}
    if entry is None:
        return row
    if entry.get("skipped"):
        return dict(row, status="SKIP", reasons=[entry["skipped"]])
    for plan, rec in zip(entry["planned"], entry["runs"]):
        row["results"].append((plan, rec) + evaluate(exp, rec))
    res = row["results"]
    row["total"] = len(res)
    row["passed"] = sum(1 for r in res if r[2] == "PASS")
    missing = [run_label(r[0]) for r in res if r[2] == "NOT RUN"]
    errors = [r for r in res if r[2] == "FAIL" and r[3] and r[3][0].startswith("run error")]
    row["carried"] = [r[4] for r in res if r[2] in ("PASS", "FAIL", "INFO") and not (r in errors)]
    failing = [r for r in res if r[2] == "FAIL"]
    if missing:
        row["status"] = "NOT RUN"
        row["reasons"] = [f"{len(res) - len(missing)} of {len(res)} runs stored, not run: {', '.join(missing)}"]
        return row
    row["status"] = ("FAIL" if errors else "INFO") if not exp.criteria else ("FAIL" if failing else "PASS")
    if len(res) == 1:
        row["reasons"] = list(res[0][3])
        return row
    groups = {}   # the failing runs by what failed: "seed 1, 3: not fell (...)"
    for r in failing:
        groups.setdefault("; ".join(r[3]), []).append(r[0])
    shown = list(groups.items())[:4]
    for why, runs in shown:
        by_az = {}
        for r in runs:
            by_az.setdefault(r.get("azimuth"), []).append(str(r["seed"]))
        labels = [("" if az is None else f"az {az:g} ") + f"seed{'s' if len(sd) > 1 else ''} {', '.join(sd)}"
                  for az, sd in by_az.items()]
        row["reasons"].append(f"{'; '.join(labels)}: {why}")
    rest = sum(len(v) for _, v in list(groups.items())[4:])
    if rest:
        row["reasons"].append(f"and {rest} more failing runs")
    return row


def by_azimuth(exp, row):
    """'az 0 5/5, az 45 4/5, ...': passing runs per push direction of a row with azimuths."""
    if not exp.azimuths:
        return ""
    parts = []
    for az in exp.azimuths:
        rs = [r for r in row["results"] if r[0].get("azimuth") == az]
        parts.append(f"az {az:g} {sum(1 for r in rs if r[2] == 'PASS')}/{len(rs)}")
    return ", ".join(parts)


# --------------------------------------------------------------------------------------------------- plots
def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams["figure.constrained_layout.use"] = True
    return plt


def _rows_between(trace, t0, t1):
    return [i for i, t in enumerate(trace["t"]) if t0 <= t <= t1]


def plot_grf(trace, path, from_s, cycles, period_s, fell_at=None):
    """Commanded forces per leg and the contact schedule over `cycles` gait cycles from from_s; when the run
    fell before the end of that window, the window ends 0.2 s before the fall."""
    plt = _plt()
    t0, note = from_s, ""
    if fell_at is not None and fell_at - 0.2 < from_s + cycles * period_s:
        t0 = max(trace["t"][0], fell_at - 0.2 - cycles * period_s)
        note = f"\n(window moved to end 0.2 s before the fall at {fell_at:.2f} s)"
    idx = _rows_between(trace, t0, t0 + cycles * period_s)
    if len(idx) < 3:
        return "the trace does not cover the window"
    t = [trace["t"][i] for i in idx]
    fig, axes = plt.subplots(4, 1, figsize=(8, 8), sharex=True, gridspec_kw={"height_ratios": [2, 2, 2, 1]})
    for ax, comp in zip(axes, "xyz"):
        for leg, name in enumerate(LEGS):
            ax.plot(t, [trace[f"f{comp}{leg}"][i] for i in idx], label=name)
        ax.set_ylabel(f"f{comp} [N]")
        ax.grid(alpha=0.3)
    axes[0].legend(ncol=4, fontsize=8)
    axes[0].set_title(f"Commanded ground reaction forces, {cycles} trot cycles in place (thesis Fig. 5-8){note}",
                      fontsize=10)
    for leg in range(4):
        st = [trace[f"stance{leg}"][i] for i in idx]
        axes[3].fill_between(t, leg + 0.1, leg + 0.9, where=[s > 0.5 for s in st], step="post", color=f"C{leg}")
    axes[3].set_yticks([0.5, 1.5, 2.5, 3.5])
    axes[3].set_yticklabels(LEGS)
    axes[3].set_xlabel("t [s]")
    axes[3].set_ylabel("stance")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return None


def plot_tracking(trace, path, kind, fell_at=None):
    """Velocity or yaw-rate against its command, with roll and pitch; a run that fell is cut 0.2 s after."""
    plt = _plt()
    if fell_at is not None:
        n = len(_rows_between(trace, trace["t"][0], fell_at + 0.2))
        trace = {k: v[:n] for k, v in trace.items()}
    t = trace["t"]
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    if kind == "velocity":
        a.plot(t, trace["vx_cmd"], "k--", label="vx command")
        vbx = [math.cos(y) * vx + math.sin(y) * vy for y, vx, vy in zip(trace["yaw"], trace["vx"], trace["vy"])]
        a.plot(t, vbx, label="vx (truth, body)")
        a.set_ylabel("forward velocity [m/s]")
        a.set_title("Velocity tracking (thesis Fig. 5-10)")
        b.axhline(5, color="r", lw=0.8, ls=":")
        b.axhline(-5, color="r", lw=0.8, ls=":", label="thesis bound 5 deg")
    else:
        a.plot(t, trace["yaw_rate_cmd"], "k--", label="yaw-rate command")
        a.plot(t, trace["yaw_rate"], label="yaw rate (truth)")
        a.set_ylabel("yaw rate [rad/s]")
        a.set_title("Turn-rate tracking (thesis Fig. 5-11)")
    b.plot(t, [math.degrees(r) for r in trace["roll"]], label="roll")
    b.plot(t, [math.degrees(p) for p in trace["pitch"]], label="pitch")
    b.set_ylabel("[deg]")
    b.set_xlabel("t [s]")
    if fell_at is not None:
        for ax in (a, b):
            ax.axvline(fell_at, color="r", lw=1.2, label=f"fell at {fell_at:.2f} s" if ax is a else None)
        b.set_ylim(-30, 30)
    for ax in (a, b):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return None


THESIS_SOLVE = {"standing": "thesis: 5.5 ms mean (~180 Hz)",
                "trotting": "thesis: ~8 ms (120 Hz) at speed, spikes to 20 ms",
                "disturbances": "thesis: up to ~16 ms, sustained"}


def plot_solve_time(traces, path):
    """traces: {situation: trace}; solve_ms > 0 marks the ticks where a plan arrived."""
    plt = _plt()
    fig, axes = plt.subplots(1, len(traces), figsize=(4 * len(traces), 3.6), sharey=True, squeeze=False)
    for ax, (sit, tr) in zip(axes[0], traces.items()):
        pts = [(t, s) for t, s in zip(tr["t"], tr["solve_ms"]) if s > 0]
        if pts:
            ts, ss = zip(*pts)
            ax.plot(ts, ss, ".", ms=3)
            mean = sum(ss) / len(ss)
            ax.axhline(mean, color="k", lw=0.8, label=f"mean {mean:.1f} ms")
        ax.set_title(f"{sit}\n{THESIS_SOLVE.get(sit, '')}", fontsize=9)
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel("solve time [ms]")
    fig.suptitle("Solve time by situation (thesis Fig. 6-13)", fontsize=10)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return None


def plot_solve_rate(points, path):
    """points: [(label, rate_hz, survived_s, duration_s, fell, latency_ms, fallback_fraction, tracking)];
    latency_ms None when free-running (each solve's own time)."""
    plt = _plt()
    if not points:
        return "no solve-rate runs"
    fig, (ax, axf) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    top = max(120, max(p[1] for p in points) + 10)
    for a in (ax, axf):
        a.axvspan(0, 20, color="r", alpha=0.08, label="thesis: unstable < 20 Hz")
        a.axvspan(20, 40, color="y", alpha=0.1, label="thesis: decent 20-40 Hz")
        a.axvspan(40, top, color="g", alpha=0.06, label="thesis: good > 40 Hz")
        a.grid(alpha=0.3)
    for label, rate, survived, duration, fell, latency, fb, tracking in points:
        color = ("r" if fell else "g") if tracking else ("m" if fell else "b")
        ax.plot([rate], [survived], "x" if fell else "o", color=color, ms=8)
        text = label if latency is None else f"{label}, {latency:.0f} ms"
        ax.annotate(text, (rate, survived), textcoords="offset points", xytext=(4, 4 if tracking else -10),
                    fontsize=6)
        axf.plot([rate], [100 * fb], "o" if tracking else "s", color="k" if tracking else "0.6", ms=5)
    for mark, color, text in (("o", "g", "tracker on, upright"), ("x", "r", "tracker on, fell"),
                              ("o", "b", "no tracker, upright"), ("x", "m", "no tracker, fell")):
        ax.plot([], [], mark, color=color, label=text)
    axf.plot([], [], "o", color="k", label="tracker on")
    axf.plot([], [], "s", color="0.6", label="no tracker")
    axf.set_xlabel("RPC solve rate reached [Hz] (median); plan applied 1/rate after its request")
    axf.set_ylabel("ticks on heuristics [%]")
    ax.set_ylabel("time upright [s]")
    ax.set_title("Stability against solve rate, trot 0.5 m/s (label: latency)")
    ax.set_ylim(0, max(p[3] for p in points) * 1.1)
    ax.legend(fontsize=6, loc="lower right", ncol=2)
    axf.legend(fontsize=6, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return None


def disturbance_times(exp):
    """[(t_s, text)] of a row's disturbances: its --push T:NS:AZ and --hit T:LEG:NS:AZ flags and the
    `disturbances` of its --scenario file (times in simulated seconds, as cheetah-run applies them)."""
    out = []
    for i, a in enumerate(exp.args[:-1]):
        f = exp.args[i + 1].split(":")
        if a == "--push" and len(f) == 3:
            out.append((float(f[0]), f"push {f[1]} N s at the CoM, az {f[2]} deg"))
        elif a == "--hit" and len(f) == 4:
            out.append((float(f[0]), f"hit {f[2]} N s on the {f[1]} shank, az {f[3]} deg"))
    if "--scenario" in exp.args:
        path = exp.args[exp.args.index("--scenario") + 1]
        try:
            with open(path if os.path.isabs(path) else os.path.join(ROOT, path)) as f:
                scen = yaml.safe_load(f) or {}
        except (OSError, yaml.YAMLError):
            scen = {}
        for d in scen.get("disturbances") or []:
            j = d.get("impulse_W") or d.get("force_W") or [0, 0, 0]
            what = {"impulse": "impulse", "force": "force", "leg_impulse": f"{d.get('leg', '?')} leg impulse"}.get(
                d.get("type"), d.get("type", "?"))
            unit = "N" if d.get("type") == "force" else "N s"
            at = f" at body point [{', '.join(f'{c:g}' for c in d['point_B'])}] m" if d.get("point_B") else ""
            out.append((float(d["time_s"]), f"{what} [{', '.join(f'{c:g}' for c in j)}] {unit} (world){at}"))
    return sorted(out)


def plot_push_states(trace, path, title, at_s, what, before_s=0.5, after_s=2.5, fell_at=None):
    """States and ground reaction forces around a disturbance at at_s (thesis Fig. 6-7): CoM velocity (world),
    roll, pitch and yaw change, yaw rate, and per foot the world x, y, z ground reaction forces, commanded by
    the controller (solid) and measured at the contact (simulator truth, dotted).  Simulated time on the x axis;
    a run that fell is cut 0.2 s after the fall.  Each force axis is scaled to the commanded forces; the
    measured touchdown impacts beyond it are clipped, and the axis says how high they went."""
    plt = _plt()
    t1 = at_s + after_s if fell_at is None else min(at_s + after_s, fell_at + 0.2)
    idx = _rows_between(trace, at_s - before_s, t1)
    if len(idx) < 3:
        return "the trace does not cover the window"
    col = lambda name: [trace[name][i] for i in idx]   # noqa: E731
    t = col("t")
    yaw = col("yaw")
    unwrapped = [yaw[0]]
    for y in yaw[1:]:
        d = (y - unwrapped[-1] + math.pi) % (2 * math.pi) - math.pi
        unwrapped.append(unwrapped[-1] + d)
    i0 = min(range(len(t)), key=lambda i: abs(t[i] - at_s))
    fig, axes = plt.subplots(6, 1, figsize=(10.5, 13), sharex=True, gridspec_kw={"height_ratios": [2, 2, 1.5, 2, 2, 2]})
    a_v, a_o, a_w, a_fx, a_fy, a_fz = axes
    for name, style in (("vx", "C0"), ("vy", "C1"), ("vz", "C2")):
        a_v.plot(t, col(name), color=style, label=f"{name} (truth)")
    c, s_ = [math.cos(y) for y in yaw], [math.sin(y) for y in yaw]
    vxc, vyc = col("vx_cmd"), col("vy_cmd")
    a_v.plot(t, [ci * x - si * y for ci, si, x, y in zip(c, s_, vxc, vyc)], "--", color="C0", lw=1,
             label="vx command\n(body command in world)")
    a_v.plot(t, [si * x + ci * y for ci, si, x, y in zip(c, s_, vxc, vyc)], "--", color="C1", lw=1,
             label="vy command\n(body command in world)")
    a_v.set_ylabel("CoM velocity,\nworld [m/s]")
    a_o.plot(t, [math.degrees(r) for r in col("roll")], label="roll")
    a_o.plot(t, [math.degrees(p) for p in col("pitch")], label="pitch")
    a_o.plot(t, [math.degrees(y - unwrapped[i0]) for y in unwrapped], label=f"yaw - yaw at {at_s:g} s")
    a_o.set_ylabel("orientation [deg]")
    a_w.plot(t, col("yaw_rate"), color="C3", label="yaw rate (truth, about world z)")
    a_w.plot(t, col("yaw_rate_cmd"), "--", color="C3", lw=1, label="yaw-rate command")
    a_w.set_ylabel("yaw rate [rad/s]")
    for ax, comp in ((a_fx, "x"), (a_fy, "y"), (a_fz, "z")):
        cmd, meas = [], []
        for leg, name in enumerate(LEGS):
            cmd += col(f"f{comp}{leg}")
            ax.plot(t, col(f"f{comp}{leg}"), color=f"C{leg}", lw=1.4, label=f"{name} commanded")
            if f"f{comp}_true{leg}" in trace:
                meas += col(f"f{comp}_true{leg}")
                ax.plot(t, col(f"f{comp}_true{leg}"), ":", color=f"C{leg}", lw=1.0,
                        label=f"{name} measured (contact, truth)")
        lo, hi = min(cmd + [0.0]), max(cmd + [0.0])
        pad = max(10.0, 0.25 * (hi - lo))
        lo, hi = lo - pad, hi + pad
        ax.set_ylim(lo, hi)
        out_of = [f for f in meas if f < lo or f > hi]
        if out_of:
            ax.text(0.005, 0.96, f"measured from {min(meas):.0f} to {max(meas):.0f} N (touchdown peaks clipped)",
                    transform=ax.transAxes, fontsize=7, color="0.25", va="top",
                    bbox={"facecolor": "white", "edgecolor": "0.8", "alpha": 0.85, "pad": 2})
        ax.set_ylabel(f"ground force {comp},\nworld [N]")
    for ax in axes:
        ax.axvline(at_s, color="k", lw=1, ls="-.", label=f"disturbance at {at_s:g} s" if ax is a_v else None)
        if fell_at is not None and fell_at <= t1:
            ax.axvline(fell_at, color="r", lw=1.2, label=f"fell at {fell_at:.2f} s" if ax is a_v else None)
        ax.grid(alpha=0.3)
    for ax in (a_v, a_o, a_w, a_fx):
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    axes[-1].set_xlabel("simulated time t [s]")
    fig.suptitle(f"{title}\n{what}", fontsize=9)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return None


def read_plan_trace(path):
    """JSON lines of `cheetah-run --plan-trace` (one plan per line), or None."""
    if not path or not os.path.exists(path):
        return None
    plans = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line:
                plans.append(json.loads(line))
    return plans or None


def plot_footsteps(plans, trace, path, at_vx):
    """Two plans at about at_vx with opposite stance pairs: current feet (filled), predicted footsteps
    (circles, darker = sooner) and the predicted CoM (grey, darker = sooner), in the XY plane (Fig. 5-9)."""
    plt = _plt()
    t_fast = [t for t, v in zip(trace["t"], trace["vx_cmd"]) if abs(v - at_vx) < 0.05] if trace else []
    cands = [p for p in plans if (not t_fast or t_fast[0] + 0.5 <= p["t"] <= t_fast[-1])]
    chosen = []
    for p in cands:
        if not chosen or (tuple(p["stance"]) != tuple(chosen[0]["stance"]) and p["t"] > chosen[0]["t"]):
            chosen.append(p)
        if len(chosen) == 2:
            break
    if not chosen:
        return "no plan in the trace at the requested speed"
    fig, axes = plt.subplots(1, len(chosen), figsize=(6 * len(chosen), 4.5), squeeze=False)
    for ax, p, tag in zip(axes[0], chosen, "ab"):
        n = len(p["segments"])
        for leg in range(4):
            fx, fy = p["feet_W"][leg][:2]
            if p["stance"][leg]:
                ax.plot(fx, fy, "o", color=f"C{leg}", ms=9)
            for k, seg in enumerate(p["segments"]):
                if not seg["contact"][leg]:
                    continue
                shade = 1.0 - 0.8 * k / max(1, n - 1)
                # The planned foot position in the world (p_W); r_W is the CoM-relative lever arm.
                rx, ry = seg["p_W"][leg][:2]
                ax.plot(rx, ry, "o", mfc="none", mec=f"C{leg}", ms=14, alpha=shade)
        for k, c in enumerate(p["com_W"]):
            g = 0.1 + 0.8 * k / max(1, len(p["com_W"]) - 1)
            ax.plot(c[0], c[1], "o", color=(g, g, g), ms=5)
        ax.set_title(f"({tag}) t = {p['t']:.2f} s", fontsize=9)
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
        ax.set_xlabel("world x [m]")
        ax.set_ylabel("world y [m]")
    for leg, name in enumerate(LEGS):
        axes[0][0].plot([], [], "o", color=f"C{leg}", label=f"{name} in contact")
    axes[0][0].plot([], [], "o", mfc="none", mec="k", ms=10, label="predicted footsteps (darker: sooner)")
    axes[0][0].plot([], [], "o", color=(0.3, 0.3, 0.3), ms=5, label="predicted CoM (darker: sooner)")
    axes[0][0].legend(fontsize=8)
    fig.suptitle(f"Predicted footsteps and CoM at {at_vx} m/s (thesis Fig. 5-9)", fontsize=10)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return None


def make_plots(cfg, records, plots_dir):
    """Writes the figures; returns [(file, caption)] and [(figure, why it is missing)]."""
    os.makedirs(plots_dir, exist_ok=True)
    made, missing = [], []
    traces = {}

    def trace_of(name):
        if name not in traces:
            rec = records.get(name)
            traces[name] = read_trace(os.path.join(ROOT, rec["trace"])) if rec and rec.get("trace") else None
        return traces[name]

    def attempt(key, fname, caption, fn):
        if key not in cfg.plots:
            return
        try:
            why = fn(cfg.plots[key], os.path.join(plots_dir, fname))
        except (KeyError, IndexError, ValueError) as e:
            why = f"trace lacks data ({e})"
        if why:
            missing.append((caption, why))
        else:
            made.append((fname, caption))

    def need(name):
        tr = trace_of(name)
        if tr is None:
            raise ValueError(f"no trace of {name}")
        return tr

    def fell_at(name):
        m = (records.get(name) or {}).get("metrics") or {}
        return m.get("time_to_fall_s") if m.get("fell") else None

    def grf(p, out):
        return plot_grf(need(p["experiment"]), out, float(p.get("from_s", 5.0)), int(p.get("cycles", 3)),
                        float(p.get("period_s", 0.5)), fell_at(p["experiment"]))

    def footsteps(p, out):
        rec = records.get(p["experiment"]) or {}
        plans = read_plan_trace(os.path.join(ROOT, rec["plan_trace"])) if rec.get("plan_trace") else None
        if plans is None:
            return ("needs `cheetah-run --plan-trace FILE` (predicted CoM and footsteps of every plan); "
                    "not available in this cheetah-run")
        return plot_footsteps(plans, trace_of(p["experiment"]), out, float(p.get("at_vx", 1.4)))

    def solve_time(p, out):
        return plot_solve_time({sit: need(name) for sit, name in p.items()}, out)

    def solve_rate(p, out):
        pts = []
        for e in cfg.experiments:
            if e.group != p["group"] or e.rate_hz is None:
                continue
            rec = records.get(e.name)
            m = (rec or {}).get("metrics")
            if not m or rec.get("rc") not in (0, 3):
                continue
            dur = float(e.args[e.args.index("--duration") + 1]) if "--duration" in e.args else m["duration_s"]
            rate = m.get("rpc_rate_hz_median") or 0.0   # what was reached (a forced rate is an upper bound)
            survived = m["time_to_fall_s"] if m.get("fell") else dur
            lat = float(e.args[e.args.index("--rpc-latency-ms") + 1]) if "--rpc-latency-ms" in e.args else None
            pts.append((f"{e.rate_hz} Hz" if e.rate_hz != "free" else "free", rate, survived, dur,
                        bool(m.get("fell")), lat, float(m.get("fallback_fraction") or 0.0),
                        "--no-plan-tracking" not in e.args))
        return plot_solve_rate(pts, out)

    attempt("grf", "grf_trot.png", "Ground reaction forces over three trot cycles (Fig. 5-8)", grf)
    attempt("footsteps", "footsteps.png", "Predicted footsteps and CoM (Fig. 5-9)", footsteps)
    attempt("velocity", "velocity_tracking.png", "Velocity tracking (Fig. 5-10)",
            lambda p, out: plot_tracking(need(p["experiment"]), out, "velocity", fell_at(p["experiment"])))
    attempt("turn_rate", "turn_rate_tracking.png", "Turn-rate tracking (Fig. 5-11)",
            lambda p, out: plot_tracking(need(p["experiment"]), out, "turn", fell_at(p["experiment"])))
    attempt("solve_time", "solve_time.png", "Solve time by situation (Fig. 6-13)", solve_time)
    attempt("solve_rate", "solve_rate_stability.png", "Stability against forced solve rate", solve_rate)

    def push_states(p, out):
        exp = cfg.get(p["experiment"])
        dist = disturbance_times(exp)
        if "at_s" in p:
            dist = [d for d in dist if abs(d[0] - float(p["at_s"])) < 1e-9] or [(float(p["at_s"]), "disturbance")]
        if not dist:
            return "the row has no --push, --hit or scenario disturbance"
        at_s, what = dist[0]
        title = (f"{exp.title}, seed 1: states and forces around the disturbance\n(cf. thesis Fig. 6-7, which "
                 "shows them for the standing 13.5 N s hip push)")
        return plot_push_states(need(exp.name), out, title, at_s, what, float(p.get("before_s", 0.5)),
                                float(p.get("after_s", 2.5)), fell_at(exp.name))

    attempt("push_states", "push_states.png", "States and ground reaction forces around a push while trotting "
            "(cf. Fig. 6-7)", push_states)
    return made, missing


# -------------------------------------------------------------------------------------------------- report
def md_cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


SOURCE_DIRS = ("lib", "apps", "sim_ode", "legboard", "config/controller", "config/rpc", "config/heuristics",
               "config/robots", "config/scenarios", "config/experiments")


def git_describe():
    """HEAD, and the source folders with uncommitted changes (the binary may have been built from them)."""
    def git(*args):
        return subprocess.run(["git"] + list(args), cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                              timeout=10).stdout.decode()
    try:
        sha = git("rev-parse", "--short", "HEAD").strip() or "unknown"
        dirty = sorted({os.path.dirname(line[3:].strip('"')) or line[3:]
                        for line in git("status", "--porcelain", "--", *SOURCE_DIRS).splitlines()})
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    return sha + (f" plus uncommitted changes in {', '.join(dirty)}" if dirty else "")


def write_report(cfg, rows, out_md, plots_dir, info):
    """docs/results.md from the stored runs (rows: {name: load_runs(...)}); returns {status: count}."""
    counts = {}
    sections = []
    loads = []
    for gkey in list(cfg.groups) or sorted({e.group for e in cfg.experiments}):
        exps = [e for e in cfg.experiments if e.group == gkey]
        if not exps:
            continue
        lines = [f"## {cfg.groups.get(gkey, gkey)}", "",
                 "| Experiment | Pass criterion | Ours: median (worst) | RPC: median | Thesis | Result: runs passed |",
                 "|---|---|---|---|---|---|"]
        for e in exps:
            row = evaluate_row(e, rows.get(e.name))
            status, reasons = row["status"], row["reasons"]
            counts[status] = counts.get(status, 0) + 1
            crit = "; ".join(c.text for c in e.criteria) or "(none: thesis expects a fall)"
            carried = row["carried"]
            ours = ours_cell(e, carried) if carried else ""
            rpc = rpc_cell(median_metrics(carried)) if carried else ""
            run_loads = [r[1]["load_1m_start"] for r in row["results"] if r[1] and r[1].get("load_1m_start") is not None]
            loads += run_loads
            if rpc and run_loads and "--rpc-latency-ms" not in e.args and not uses_solve_model(cfg, e):   # free-running: the load matters
                rpc += f"; load {min(run_loads):.1f}-{max(run_loads):.1f}"
            result = f"**{status}**" if status in ("PASS", "FAIL") else status
            if row["total"] and status in ("PASS", "FAIL", "INFO"):
                result += f" {row['passed']}/{row['total']}" if e.criteria else f" ({row['total']} runs)"
            if e.azimuths and status != "NOT RUN":
                result += f" ({by_azimuth(e, row)})"
            if reasons:
                result += ": " + "; ".join(reasons)
            lines.append(f"| {md_cell(e.title)} | `{md_cell(crit)}` | {md_cell(ours)} | {md_cell(rpc)} | "
                         f"{md_cell(e.thesis)} | {md_cell(result)} |")
        sections.append("\n".join(lines))
    records = {name: entry["runs"][0] for name, entry in rows.items()
               if entry and entry.get("runs") and entry["runs"][0] is not None}
    made, missing = make_plots(cfg, records, plots_dir)
    rel = os.path.relpath(plots_dir, os.path.dirname(os.path.abspath(out_md)))
    total = sum(counts.values())
    summary = ", ".join(f"{counts[s]} {s}" for s in ("PASS", "FAIL", "INFO", "SKIP", "NOT RUN") if counts.get(s))
    seeds = info.get("seeds", "?")
    load = f"{min(loads):.1f}-{max(loads):.1f}" if loads else "?"
    head = [
        "# Results: the thesis experiments in simulation", "",
        "Generated by `make experiments` (`scripts/experiments.py`, experiment set and pass criteria in",
        "`config/experiments/experiments.yaml`, format in `docs/experiments.md`); do not edit by hand.", "",
        f"- Generated {info.get('date', '?')}, commit {info.get('commit', '?')}, binary `{info.get('binary', '?')}`; "
        f"run on the sweep engine (`cheetahrpc.sweep`, docs/sweeps.md) {info.get('where', '?')}, host "
        f"{info.get('host', '?')}"
        + (f"; the runs took {info['wall_s'] / 60:.1f} min of wall time" if info.get("wall_s") else "") + ".",
        *([f"- RPC weights of every Mini Cheetah run from `{info['weights']}` (`--weights`, docs/gains.md), not the "
           "shipped RPC file's."] if info.get("weights") else []),
        f"- Statistics: every row ran over {seeds} seeds (`cheetah-run --seed 1..{seeds}`: the seed of the "
        "simulated sensors' noise, which every shipped scenario has at the Mini Cheetah's level, docs/sim.md), "
        "push rows with `azimuths` also over each push direction. A row "
        "PASSes only when every run passes; the Result column gives the runs that passed of all (k/K) and names "
        "the failing runs. *Ours* gives each metric's median over the runs and the worst run in brackets (worst "
        "by the row's criterion: the largest error, tilt, recovery time or drift, the smallest distance walked "
        "or solve rate; *never* when a run did not recover or stand again); *fell k/K* counts the runs that "
        "fell. The RPC column gives the medians. Figures are drawn from the first run of a row (seed 1, its "
        "first azimuth).",
        "- Every number is measured from simulator truth (`cheetah-run --json`, `apps/run/run_metrics.cpp`). "
        + solve_time_text(cfg, load) + " Every run replans at most at 100 Hz (cheetah-run's default "
        "`--rpc-rate-hz`) unless its row says otherwise. The RPC column gives the median solve rate and "
        "solve time, the share of control ticks run on heuristics and the solves dropped. Every Mini Cheetah "
        "run drives its joints through the four leg boards' C firmware over in-memory CAN "
        "(`apps/hw_bridge/actuator_path.h`); a row that bypasses them says so in its title (the Cheetah 3 "
        "rows: ideal actuators, as the Mini Cheetah motor protocol cannot carry Cheetah 3's 230 N m joints).",
        "- Fell: a body other than a foot (the trunk, a thigh or a shank) touched the ground, or the trunk's roll "
        "or pitch passed 45 deg (cheetah-run's one criterion, `apps/run/run_metrics.cpp`; the simulator "
        "collides the leg links with the ground, each other and the trunk). The bound: at 45 deg of roll a leg "
        "pointing straight down already needs 45 deg of its abad joint's 57 deg (1 rad) range, so no foot can "
        "be placed out beyond the low side to catch the body any more.",
        "- *settled_s* / *touchdown_s* are derived from the per-tick trace by the harness: standing again = "
        f"velocity error < {SETTLE['vel_err']} m/s, |vz| < {SETTLE['vz']} m/s, tilt < {SETTLE['tilt_deg']} deg "
        f"and height within {SETTLE['dz']} m, held for {SETTLE['window_s']} s.",
        f"- Recovery (`recovered`, `recovery_time_s`) is cheetah-run's: after the last disturbance, velocity "
        "error < 0.25 m/s and tilt < 10 deg held for 1 s; the bound, 5 gait cycles, is taken at the thesis' "
        "trot period (0.5 s): 2.5 s (our recovery trot steps at 0.3 s: 5 of its cycles are 1.5 s).", "",
        f"**{summary} of {total} rows.**", ""]
    body = "\n\n".join(sections)
    figs = ["## Plots", ""]
    for fname, caption in made:
        figs += [f"### {caption}", "", f"![{caption}]({rel}/{fname})", ""]
    if missing:
        figs += ["Not drawn:", ""] + [f"- {c}: {why}" for c, why in missing] + [""]
    os.makedirs(os.path.dirname(os.path.abspath(out_md)), exist_ok=True)
    with open(out_md, "w") as f:
        f.write("\n".join(head) + "\n" + body + "\n\n" + "\n".join(figs))
    return counts


# ---------------------------------------------------------------------------------------------------- main
def select(cfg, patterns):
    if not patterns:
        return list(cfg.experiments)
    chosen = [e for e in cfg.experiments if any(fnmatch.fnmatchcase(e.name, p) for p in patterns)]
    if not chosen:
        raise ConfigError(f"--only: no experiment matches {' '.join(patterns)}")
    return chosen


def print_rows(exps, rows, pass_lines):
    """One line per row: `PASS NAME`, `FAIL NAME: why`, `SKIP NAME: why` (--pass-lines; INFO prints PASS), or
    the status with k/K."""
    for e in exps:
        row = evaluate_row(e, rows.get(e.name))
        why = "; ".join(row["reasons"])
        if pass_lines:
            word = {"PASS": "PASS", "INFO": "PASS", "SKIP": "SKIP"}.get(row["status"], "FAIL")
            if word == "FAIL" and row["total"] > 1:
                why = f"{row['passed']}/{row['total']} runs passed; {why}"
            print(f"{word} {e.name}" + (f": {why}" if why else ""), flush=True)
        else:
            k = "" if not row["total"] else (f" {row['passed']}/{row['total']}" if e.criteria
                                               else f" ({row['total']} runs)")
            print(f"{row['status']:7s} {e.name}{k}" + (f"  {why}" if why else ""), flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.environ.get("CHEETAH_BUILD", "build"))
    ap.add_argument("--config", default=DEFAULT_CONFIG)
    ap.add_argument("--jobs", type=int, default=2, help="runs side by side on the local cluster (default 2)")
    ap.add_argument("--seeds", type=int, default=DEFAULT_SEEDS,
                    help=f"runs of every row, cheetah-run --seed 1..K (default {DEFAULT_SEEDS})")
    ap.add_argument("--scheduler", help="a Dask scheduler, tcp://HOST:PORT (docs/sweeps.md; default: a local "
                                        "cluster of --jobs threads)")
    ap.add_argument("--only", nargs="+", metavar="PATTERN", help="experiment names (shell patterns)")
    ap.add_argument("--report-only", action="store_true", help="rebuild the report from the stored runs")
    ap.add_argument("--no-report", action="store_true")
    ap.add_argument("--pass-lines", action="store_true", help="print PASS/FAIL/SKIP NAME lines (for tests)")
    ap.add_argument("--out", default=os.path.join("docs", "results.md"))
    ap.add_argument("--plots", default=os.path.join("docs", "plots"))
    ap.add_argument("--work", help="the results store (default BUILD/experiments)")
    ap.add_argument("--strict", action="store_true", help="exit 1 when a row FAILs")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--weights", metavar="FILE", help="RPC weights for every Mini Cheetah run (a YAML file with a "
                    "weights: block, e.g. build/gains/mini_cheetah/weights.yaml; docs/gains.md); use its own --work")
    a = ap.parse_args(argv)
    weights = None
    if a.weights:
        try:
            weights = gains.load_weights(a.weights)
        except (OSError, ValueError, TypeError, yaml.YAMLError) as e:
            print(f"experiments.py: --weights: {e}", file=sys.stderr)
            return 2
    if a.jobs < 1 or a.seeds < 1:
        ap.error("--jobs and --seeds must be >= 1")
    build = a.build if os.path.isabs(a.build) else os.path.join(ROOT, a.build)
    binary = os.path.join(build, "bin", "cheetah-run")
    cfg_path = a.config if os.path.isabs(a.config) else os.path.join(ROOT, a.config)
    try:
        cfg = Config(cfg_path, os.path.relpath(cfg_path, ROOT) if cfg_path.startswith(ROOT + os.sep) else None)
        exps = select(cfg, a.only)
    except ConfigError as e:
        print(f"experiments.py: {e}", file=sys.stderr)
        return 2
    if a.list:
        for e in exps:
            az = f"  azimuths {' '.join(f'{x:g}' for x in e.azimuths)}" if e.azimuths else ""
            print(f"{e.name:28s} {' '.join(e.args)}{az}")
        return 0
    work = a.work or os.path.join(build, "experiments")
    work = work if os.path.isabs(work) else os.path.join(os.getcwd(), work)
    os.makedirs(work, exist_ok=True)
    where = f"on the Dask scheduler {a.scheduler}" if a.scheduler else (
        f"{a.jobs} runs side by side on this machine" if a.jobs > 1 else "one run at a time on this machine")
    info = {"date": datetime.datetime.now().strftime("%Y-%m-%d %H:%M"), "commit": git_describe(),
            "binary": os.path.relpath(binary, ROOT) + (time.strftime(" (built %Y-%m-%d %H:%M)", time.localtime(
                os.path.getmtime(binary))) if os.path.exists(binary) else ""), "where": where, "seeds": a.seeds,
            "host": socket.gethostname(), **({"weights": a.weights} if a.weights else {})}
    info_path = os.path.join(work, "report_info.json")  # the last sweep's provenance, for --report-only
    if a.report_only and os.path.exists(info_path):
        with open(info_path) as f:
            info.update({k: v for k, v in json.load(f).items() if k in ("date", "commit", "binary", "where", "host",
                                                                         "wall_s")})
    if not a.report_only:
        if not os.access(binary, os.X_OK):
            print(f"experiments.py: {os.path.relpath(binary, ROOT)} is missing (make BUILD={a.build})",
                  file=sys.stderr)
            return 2
        plan = plan_runs(cfg, exps, work, a.seeds, cheetah_run_usage(binary), weights)
        n = sum(len(p.get("runs", [])) for p in plan.values())
        if not a.pass_lines:
            print(f"{len(exps)} experiments, {n} runs ({a.seeds} seeds; pushes also over azimuths), {where} "
                  f"({_rel(work)})", flush=True)
        t0 = time.time()
        try:
            run_plan(plan, binary, work, a.jobs, a.scheduler, quiet=a.pass_lines)
        except (sweep.ClusterError, sweep.StoreBusyError, OSError, TimeoutError) as e:
            print(f"experiments.py: {type(e).__name__}: {e}; the finished runs are kept in {_rel(work)}: run "
                  "again to resume", file=sys.stderr)
            return 1
        except KeyboardInterrupt:
            print(f"experiments.py: interrupted; the finished runs are kept in {_rel(work)}: run again to resume",
                  file=sys.stderr)
            return 1
        info["wall_s"] = round(time.time() - t0)
        with open(info_path, "w") as f:
            json.dump(info, f)
        if not a.pass_lines:
            print(f"done in {info['wall_s']} s", flush=True)
    index = load_index(work)
    rows = {e.name: load_runs(work, index, e.name) for e in cfg.experiments}
    if not a.report_only:
        print_rows(exps, rows, a.pass_lines)
    failed = any(evaluate_row(e, rows.get(e.name))["status"] == "FAIL" for e in exps)
    if not a.no_report:
        info_path = os.path.join(work, "run_info.json")
        if a.report_only and os.path.exists(info_path):
            with open(info_path) as f:
                info = json.load(f)
        elif not a.report_only:
            sweep.write_json(info_path, info)
        counts = write_report(cfg, rows, os.path.join(ROOT, a.out) if not os.path.isabs(a.out) else a.out,
                              os.path.join(ROOT, a.plots) if not os.path.isabs(a.plots) else a.plots, info)
        print(f"wrote {a.out}: " + ", ".join(f"{v} {k}" for k, v in counts.items()))
    return 1 if (a.strict and failed) else 0


if __name__ == "__main__":
    sys.exit(main())
