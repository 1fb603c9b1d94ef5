"""Gain tuning of the RPC weights (thesis 5.4, docs/gains.md): each weight of Q and R swept in log steps out
to the stability bounds found on the way (the first value at which a run falls stops that direction), the
robot trotting several gait cycles at steady setpoints at every value; the value with the lowest score is
kept, one weight after another (coordinate passes), until a pass changes nothing.

The score of a weight set is a sum over the setpoints of the run's mean over seeds of
    tracking    vx_rmse + vy_rmse + L * yaw_rate_rmse                         (what the thesis tuned on)
  + w_pred * (prediction_vel_rmse + L * prediction_yaw_rate_rmse)             (the plan against what then
                                                                               happened, cheetah-run's
                                                                               prediction_* metrics)
in m/s, L = 0.25 m/rad (about the Mini Cheetah's hip half-length: a yaw-rate error turns into a foot speed
error of that size).  A set that falls in any run scores infinity.

The tuner is independent of how runs are made: `Tuner.run(evaluate)` calls evaluate(list of weight sets) ->
list of per-run metric lists (one per setpoint x seed, None for a run without result); `execute` gives it the
sweep engine (resumable: a rerun takes every finished run from the store and replays the same decisions).
Importing this module needs neither Dask nor matplotlib.
"""
import copy
import json
import math
import os

import yaml

from . import sweep

BLOCKS = ("Q_p", "Q_theta", "Q_pdot", "Q_thetadot", "R_foot", "R_force")  # rpc::kRpcWeightNames
AXIS_NAMES = {"Q_p": "xyz", "Q_pdot": "xyz", "R_foot": "xyz", "R_force": "xyz", "Q_theta": ("roll", "pitch", "yaw"),
              "Q_thetadot": ("roll", "pitch", "yaw")}
L_YAW = 0.25  # [m/rad]
# Steady setpoints (vx, vy, yaw rate): forward, lateral and turning trot; each run holds its command after a
# ramp for `hold_s`, several trot cycles (T_P = 0.3 s).
SETPOINTS = (("forward", 1.0, 0.0, 0.0), ("lateral", 0.0, 0.5, 0.0), ("turn", 0.5, 0.0, 1.0))
DEFAULTS = {"seeds": (1, 2), "factor": math.sqrt(10.0), "max_steps": 3, "max_passes": 3, "min_gain": 0.02,
            "w_pred": 0.5, "start_s": 1.5, "duration_s": 5.0, "solve_model": "1.5:0.7", "gait": "trot"}
MAX_WEIGHT = 1e8  # rpc::kMaxRpcWeight


def weight_label(block, j):
    names = AXIS_NAMES[block]
    return f"{block}[{names[j]}]"


def load_weights(rpc_file):
    """{block: [3 floats]} of an RPC file's weights: map."""
    with open(rpc_file) as f:
        doc = yaml.safe_load(f)
    w = doc.get("weights") if isinstance(doc, dict) else None
    if not isinstance(w, dict) or set(w) != set(BLOCKS):
        raise ValueError(f"{rpc_file}: weights: expected exactly the blocks {', '.join(BLOCKS)}")
    out = {}
    for b in BLOCKS:
        v = w[b]
        try:  # PyYAML (YAML 1.1) reads 1.0e2 as a string; yaml-cpp, the robot's loader, as a number
            vals = [float(x) for x in v if not isinstance(x, bool)] if isinstance(v, list) else []
        except ValueError:
            vals = []
        if len(vals) != 3 or not all(0.0 <= x <= MAX_WEIGHT for x in vals):
            raise ValueError(f"{rpc_file}: weights.{b}: expected 3 numbers in [0, 1e8], got {v!r}")
        out[b] = vals
    return out


def tunable(weights):
    """(block, index) of every weight that can move in log steps: the non-zero ones (a zero weight is a choice
    of the formulation, e.g. no weight on the foot's height, not a gain)."""
    return [(b, j) for b in BLOCKS for j in range(3) if weights[b][j] > 0.0]


def fmt(v):
    return f"{v:.6g}"


def weight_args(weights):
    out = []
    for b in BLOCKS:
        out += ["--weight", f"{b}=" + ",".join(fmt(v) for v in weights[b])]
    return out


def run_args(robot, setpoint, weights, seed, opts):
    _, vx, vy, wz = setpoint
    return ["--robot", robot, "--gait", opts["gait"], "--vx", fmt(vx), "--vy", fmt(vy), "--yaw-rate", fmt(wz),
            "--start", fmt(opts["start_s"]), "--duration", fmt(opts["duration_s"]),
            "--rpc-solve-model", opts["solve_model"], "--seed", str(seed)] + weight_args(weights) + ["--json"]


def terms(metrics):
    """(tracking, prediction) of one run's metrics [m/s]; None when the run fell or has no result."""
    if not metrics or metrics.get("fell", True):
        return None
    track = metrics["vx_rmse"] + metrics["vy_rmse"] + L_YAW * metrics["yaw_rate_rmse"]
    pred = metrics["prediction_vel_rmse"] + L_YAW * metrics["prediction_yaw_rate_rmse"]
    return track, pred


def score(runs, setpoints, seeds, w_pred):
    """The score of one weight set from its runs (a list in setpoint-major, seed-minor order) and its parts:
    (score, {setpoint: (tracking, prediction)}); score = inf when any run fell or is missing."""
    parts, total = {}, 0.0
    for i, sp in enumerate(setpoints):
        ts = [terms(m) for m in runs[i * len(seeds):(i + 1) * len(seeds)]]
        if any(t is None for t in ts):
            return math.inf, parts
        tr = sum(t[0] for t in ts) / len(ts)
        pr = sum(t[1] for t in ts) / len(ts)
        parts[sp[0]] = (tr, pr)
        total += tr + w_pred * pr
    return total, parts


class Tuner:
    """Coordinate passes over the weights (module docstring).  `log` gets one line per weight swept."""

    def __init__(self, weights, opts=None, setpoints=SETPOINTS, log=None, only=None):
        self.only = only  # weight labels to sweep (weight_label); None: every tunable one
        self.start = copy.deepcopy(weights)
        self.weights = copy.deepcopy(weights)
        self.opts = dict(DEFAULTS, **(opts or {}))
        self.setpoints = setpoints
        self.log = log or (lambda msg: None)
        self.passes = []
        self.cache = {}  # json of a weight set -> (score, parts)

    def _key(self, w):
        return json.dumps(w, sort_keys=True)

    def _evaluate(self, evaluate, sets):
        todo = [w for w in sets if self._key(w) not in self.cache]
        if todo:
            for w, runs in zip(todo, evaluate(todo)):
                self.cache[self._key(w)] = score(runs, self.setpoints, self.opts["seeds"], self.opts["w_pred"])
        return [self.cache[self._key(w)] for w in sets]

    def score_of(self, evaluate, w):
        return self._evaluate(evaluate, [w])[0]

    def sweep_weight(self, evaluate, block, j):
        """One weight's sweep from its current value; moves it when a value scores min_gain better.  Returns the
        record of the sweep."""
        f, o = self.opts["factor"], self.opts
        c = self.weights[block][j]
        base = self.score_of(evaluate, self.weights)[0]
        tried = {c: base}
        bound = {"up": None, "down": None}  # the first value that fell in each direction
        live = {"up": True, "down": True}
        for step in range(1, o["max_steps"] + 1):
            cand = []
            for d, v in (("up", c * f ** step), ("down", c / f ** step)):
                if live[d] and v <= MAX_WEIGHT:
                    cand.append((d, v))
            if not cand:
                break
            sets = []
            for _, v in cand:
                w = copy.deepcopy(self.weights)
                w[block][j] = float(fmt(v))
                sets.append(w)
            for (d, v), w, (s, _) in zip(cand, sets, self._evaluate(evaluate, sets)):
                v = w[block][j]
                if math.isinf(s):
                    live[d] = False
                    bound[d] = v
                else:
                    tried[v] = s
        best = min(tried, key=lambda v: tried[v])
        moved = best != c and tried[best] < base * (1.0 - o["min_gain"])
        if moved:
            self.weights[block][j] = best
        stable = sorted(tried)
        rec = {"weight": weight_label(block, j), "block": block, "index": j, "from": c,
               "to": self.weights[block][j], "score_from": base, "score_to": tried[self.weights[block][j]],
               "tried": {fmt(v): tried[v] for v in stable}, "stable_range": [stable[0], stable[-1]],
               "fell_at": bound, "moved": moved}
        self.log(f"{rec['weight']:>16}: {fmt(c)} -> {fmt(rec['to'])}  score {base:.4f} -> {rec['score_to']:.4f}  "
                 f"stable {fmt(stable[0])}..{fmt(stable[-1])}"
                 + "".join(f"  fell at {fmt(v)}" for v in bound.values() if v is not None))
        return rec

    def order(self):
        return [(b, j) for b, j in tunable(self.start) if self.only is None or weight_label(b, j) in self.only]

    def run(self, evaluate, on_weight=None):
        """Passes until one changes nothing (or max_passes).  Returns self.weights."""
        base = self.score_of(evaluate, self.weights)[0]
        if math.isinf(base):
            raise RuntimeError("the starting weights fall at a setpoint: nothing to tune from")
        for p in range(self.opts["max_passes"]):
            recs = []
            for block, j in self.order():
                recs.append(self.sweep_weight(evaluate, block, j))
                if on_weight:
                    on_weight(p, recs[-1])
            moved = [r["weight"] for r in recs if r["moved"]]
            self.passes.append({"pass": p + 1, "moved": moved, "score": self.score_of(evaluate, self.weights)[0],
                                "weights": recs})
            self.log(f"pass {p + 1}: {len(moved)} weight(s) moved, score {self.passes[-1]['score']:.4f}")
            if not moved:
                break
        return self.weights


def stability_bounds(evaluate, weights, labels=None, factor=10.0, decades=4, log=None):
    """For each weight (all tunable ones, or `labels`), alone moved from `weights` in steps of `factor` up to
    factor**decades each way: the last value at which every run stayed upright and the first one that fell
    (None: none fell within the range, or the 1e8 cap).  {label: {"down": [last_ok, fell], "up": [...]}}."""
    out = {}
    for b, j in tunable(weights):
        label = weight_label(b, j)
        if labels is not None and label not in labels:
            continue
        c = weights[b][j]
        rec = {"down": [c, None], "up": [c, None]}
        live = {"down": True, "up": True}
        for step in range(1, decades + 1):
            cand = [(d, float(fmt(c * factor ** (step if d == "up" else -step)))) for d in ("down", "up") if live[d]]
            cand = [(d, v) for d, v in cand if v <= MAX_WEIGHT]
            if not cand:
                break
            sets = []
            for _, v in cand:
                w = copy.deepcopy(weights)
                w[b][j] = v
                sets.append(w)
            for (d, v), runs in zip(cand, evaluate(sets)):
                if any(not m or m.get("fell", True) for m in runs):
                    rec[d][1] = v
                    live[d] = False
                else:
                    rec[d][0] = v
        out[label] = rec
        if log:
            log(f"{label:>16}: upright {fmt(rec['down'][0])}..{fmt(rec['up'][0])}" +
                "".join(f"  fell at {fmt(rec[d][1])}" for d in ("down", "up") if rec[d][1] is not None))
    return out


def engine_evaluator(robot, opts, setpoints, store_dir, binary, root, client, progress=False, timeout=300.0):
    """evaluate() on the sweep engine: the runs of every set (setpoint-major, seed-minor) as one sweep stage."""
    store = sweep.ResultStore(store_dir)
    version = sweep.build_version(binary, root)
    totals = {"jobs": 0, "executed": 0, "failed": 0}

    def args_of(w):
        return [run_args(robot, sp, w, seed, opts) for sp in setpoints for seed in opts["seeds"]]

    def evaluate(sets):
        jobs = [a for w in sets for a in args_of(w)]
        if client is not None:
            s = sweep.run_sweep(jobs, store_dir, binary, client, root=root, timeout=timeout, progress=progress,
                                log=lambda msg: None)
            for k in totals:
                totals[k] += s[k]
        out = []
        for w in sets:
            runs = []
            for a in args_of(w):
                rec = store.load(sweep.job_key(a, version, root))
                if rec is None and client is None:
                    raise KeyError("not in the store (--report-only needs a finished tuning)")
                runs.append(rec.get("metrics") if rec and rec.get("status") == "done" else None)
            out.append(runs)
        return out

    evaluate.totals = totals
    evaluate.args_of = args_of
    return evaluate


def document(tuner, held_out=None, bounds=None):
    """docs/gains/<robot>.json: the tuned weights, both scores (on the tuning seeds and, when given, on new
    seeds), every pass."""
    ev = lambda sets: (_ for _ in ()).throw(KeyError("not evaluated"))  # noqa: E731 (cached scores only)
    s0, p0 = tuner.score_of(ev, tuner.start)
    s1, p1 = tuner.score_of(ev, tuner.weights)
    doc = {"weights": tuner.weights, "shipped": tuner.start, "score_shipped": s0, "score_tuned": s1,
           "parts_shipped": p0, "parts_tuned": p1,
           "changed": {weight_label(b, j): [tuner.start[b][j], tuner.weights[b][j]]
                       for b, j in tunable(tuner.start) if tuner.start[b][j] != tuner.weights[b][j]},
           "setpoints": [{"name": n, "vx": vx, "vy": vy, "yaw_rate": wz} for n, vx, vy, wz in tuner.setpoints],
           "opts": {k: (list(v) if isinstance(v, tuple) else v) for k, v in tuner.opts.items()},
           "score": {"L_yaw_m_per_rad": L_YAW, "w_pred": tuner.opts["w_pred"]},
           "passes": tuner.passes}
    if held_out:
        doc["held_out"] = held_out
    if bounds:
        doc["stability_bounds"] = bounds
    return doc


def rpc_yaml_weights(weights):
    """The weights: block of an RPC file, for pasting (the tuner never edits the shipped file itself)."""
    lines = ["weights:"]
    for b in BLOCKS:
        lines.append(f"  {b}: [" + ", ".join(fmt(v) for v in weights[b]) + "]")  # as the runs had them
    return "\n".join(lines) + "\n"


def _value(weights, label):
    for b in BLOCKS:
        for j in range(3):
            if weight_label(b, j) == label:
                return weights[b][j]
    raise KeyError(label)


def report_md(doc):
    o = doc["opts"]
    lines = [f"Setpoints {', '.join(s['name'] for s in doc['setpoints'])}, seeds {o['seeds']}, "
             f"{o['duration_s'] - o['start_s']:g} s of trot each, steps x{o['factor']:.3g} out to "
             f"x{o['factor'] ** o['max_steps']:.3g}, a move needs {100 * o['min_gain']:g}% better.", "",
             "| | score | " + " | ".join(f"{s['name']} track / pred" for s in doc["setpoints"]) + " |",
             "|---|---|" + "---|" * len(doc["setpoints"])]
    for name in ("shipped", "tuned"):
        parts = doc[f"parts_{name}"]
        lines.append(f"| {name} (tuning seeds) | {doc[f'score_{name}']:.4f} | " +
                     " | ".join(f"{parts[s['name']][0]:.4f} / {parts[s['name']][1]:.4f}" if s["name"] in parts
                                else "fell" for s in doc["setpoints"]) + " |")
    h = doc.get("held_out")
    if h:
        for name in ("shipped", "tuned"):
            lines.append(f"| {name} (new seeds {h['seeds']}) | {h[f'score_{name}']:.4f} | " +
                         " | ".join(f"{h[f'parts_{name}'][s['name']][0]:.4f} / {h[f'parts_{name}'][s['name']][1]:.4f}"
                                    if s["name"] in h[f"parts_{name}"] else "fell" for s in doc["setpoints"]) + " |")
    b = doc.get("stability_bounds")
    if b:
        sb = b["opts"]
        lines += ["", f"Stability bounds of the tuned set (each weight alone, x{sb['factor']:g} steps out to "
                  f"x{sb['factor'] ** sb['decades']:g} each way, seeds {sb['seeds']}, every setpoint):", "",
                  "| weight | tuned | upright from .. to | fell at (down / up) |", "|---|---|---|---|"]
        for label, r in b["weights"].items():
            fell = " / ".join(fmt(r[d][1]) if r[d][1] is not None else "-" for d in ("down", "up"))
            lines.append(f"| {label} | {fmt(_value(doc['weights'], label))} | "
                         f"{fmt(r['down'][0])} .. {fmt(r['up'][0])} | {fell} |")
    lines += ["", "| pass | moved | score |", "|---|---|---|"]
    for p in doc["passes"]:
        lines.append(f"| {p['pass']} | {', '.join(p['moved']) or '-'} | {p['score']:.4f} |")
    lines += ["", "| weight | shipped | tuned | stable range tried | fell at (down / up) |", "|---|---|---|---|---|"]
    last = {r["weight"]: r for p in doc["passes"] for r in p["weights"]}
    for b in BLOCKS:
        for j in range(3):
            r = last.get(weight_label(b, j))
            if r is None:
                continue
            fell = " / ".join(fmt(r["fell_at"][d]) if r["fell_at"][d] is not None else "-" for d in ("down", "up"))
            lines.append(f"| {r['weight']} | {fmt(doc['shipped'][b][j])} | {fmt(doc['weights'][b][j])} | "
                         f"{fmt(r['stable_range'][0])} .. {fmt(r['stable_range'][1])} | {fell} |")
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------------------------------------ Fig. 5-6
def yaw_prediction_series(trace_csv, plan_jsonl, every=3):
    """(t, actual yaw rate) from a cheetah-run --trace and, from its --plan-trace, every `every`-th plan's
    predicted yaw rate over its knots: [(t_knots, yaw_rate_knots)]."""
    import csv
    t, wz = [], []
    with open(trace_csv) as f:
        for row in csv.DictReader(f):
            t.append(float(row["t"]))
            wz.append(float(row["yaw_rate"]))
    preds = []
    with open(plan_jsonl) as f:
        for i, line in enumerate(f):
            if i % every:
                continue
            p = json.loads(line)
            tk = [p["t_start"]]
            for s in p["segments"]:
                tk.append(tk[-1] + s["dt"])
            preds.append((tk, [x[2] for x in p["thetadot"]]))
    return (t, wz), preds


def plot_fig56(cases, path, t_window=None):
    """cases: [(title, (t, wz), preds)] side by side, as Fig. 5-6: the actual yaw rate (red) and every plan's
    predicted yaw rate (thin coloured lines), in simulated time."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(cases), figsize=(6 * len(cases), 3.8), sharey=True)
    for ax, (title, (t, wz), preds) in zip(axes, cases):
        cmap = plt.get_cmap("viridis")
        for i, (tk, pk) in enumerate(preds):
            if t_window and (tk[0] < t_window[0] or tk[0] > t_window[1]):
                continue
            ax.plot(tk, pk, lw=0.7, color=cmap(i / max(1, len(preds) - 1)), alpha=0.8)
        sel = [(a, b) for a, b in zip(t, wz) if not t_window or t_window[0] <= a <= t_window[1]]
        ax.plot([a for a, _ in sel], [b for _, b in sel], color="red", lw=1.6, label="actual (simulator)")
        ax.plot([], [], color=cmap(0.5), lw=0.7, label="predicted by each plan")
        ax.set_title(title)
        ax.set_xlabel("simulated time [s]")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[0].set_ylabel("yaw rate [rad/s]")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
