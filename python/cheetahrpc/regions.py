"""Viable operating regions (thesis 4.3, Fig. 4-13): grids of constant velocity commands, trotting, with the
heuristics added one at a time in the thesis' order; a cell is viable when the robot stays upright in every seed.
scripts/regions.py is the command line, docs/regions.md the method and the shipped result.

Each run is one cheetah-run job on the sweep engine (python/cheetahrpc/sweep.py: resumable, keyed by arguments
and build): stand up, ramp the command at the controller's acceleration limits, hold it `hold_s`, fell or not.
The solves' latency comes from a model of their iterations (`--rpc-solve-model`), so a map does not depend on
the load of the machine and runs may go side by side.

By default the grid is grown outwards from the standing cell ring by ring (Chebyshev distance): a cell is run
when one of its neighbours one ring further in is viable, and its seeds after the first only when the first
stayed upright.  Cells beyond a closed boundary are never run and count as not viable; `full=True` runs every
cell with every seed.
"""
import itertools
import json
import math
import os

from . import sweep

# The heuristics of cheetah-run --heuristics (lib/src/heuristics, Table 4.1 and Appendix C).
HEURISTICS = ("translational_stepping", "in_place_turning", "high_speed_turning", "capture_point",
              "orientation_compensation", "periodic_orientation", "height_compensation")
# Fig. 4-13 a-e: the naive case (4.20), then each heuristic of section 4.2 added in the order the thesis found
# them; the orientation compensation (4.32) comes with its periodic part; "full" is every heuristic we have
# (the height compensation, which the thesis says did not grow the region, and the capture point of Table C.1).
SETS = (("naive", ()),
        ("translational_stepping", ("translational_stepping",)),
        ("in_place_turning", ("translational_stepping", "in_place_turning")),
        ("high_speed_turning", ("translational_stepping", "in_place_turning", "high_speed_turning")),
        ("orientation_compensation", ("translational_stepping", "in_place_turning", "high_speed_turning",
                                      "orientation_compensation", "periodic_orientation")),
        ("full", HEURISTICS))
SET_NAMES = tuple(n for n, _ in SETS)
# The axes: command name, cheetah-run option, unit; the thesis' validation ranges (4.17-4.19).
AXES = {"vx": ("--vx", "m/s", 3.5), "vy": ("--vy", "m/s", 2.4), "yaw_rate": ("--yaw-rate", "rad/s", 4.5)}
PLANES = (("vx", "vy"), ("vx", "yaw_rate"), ("vy", "yaw_rate"))
THESIS = {"naive": {"vx_max": 1.6, "vy_max": 1.4, "yaw_rate_max": 1.8},
          "full": {"vx_max": 3.5, "vy_max": 2.4, "yaw_rate_max": 4.5, "area_gain": 4.0}}
DEFAULTS = {"step_vx": 0.5, "step_vy": 0.6, "step_yaw_rate": 0.9, "seeds": (1, 2, 3), "hold_s": 1.5,
            "start_s": 1.5, "solve_model": "1.5:0.7"}


def plane_name(plane):
    return f"{plane[0]}-{plane[1]}"


def axis_values(limit, step):
    """0, ±step, ±2 step, ... out to ±limit (the last one exactly the limit when step does not divide it)."""
    if step <= 0 or limit < 0:
        raise ValueError(f"a grid needs a positive step and a limit >= 0 (step {step}, limit {limit})")
    n = int(math.floor(limit / step + 1e-9))
    vals = [round(k * step, 6) for k in range(n + 1)]
    if limit - vals[-1] > 1e-6:
        vals.append(round(limit, 6))
    return vals


class Grid:
    """The cells of the three planes: integer indices (i, j) from the standing cell, command values per index."""

    def __init__(self, steps, limits=None):
        limits = limits or {a: AXES[a][2] for a in AXES}
        self.values = {}
        for a in AXES:
            pos = axis_values(limits[a], steps[a])
            self.values[a] = {k: v for k, v in enumerate(pos)}
            self.values[a].update({-k: -v for k, v in enumerate(pos) if k})
        self.steps = dict(steps)
        self.limits = dict(limits)

    def cells(self, plane):
        a, b = plane
        return [(i, j) for i in sorted(self.values[a]) for j in sorted(self.values[b])]

    def command(self, plane, cell):
        """{vx, vy, yaw_rate} of a plane's cell (the third command zero)."""
        c = {"vx": 0.0, "vy": 0.0, "yaw_rate": 0.0}
        c[plane[0]] = self.values[plane[0]][cell[0]]
        c[plane[1]] = self.values[plane[1]][cell[1]]
        return c

    def cell_width(self, axis, k):
        """The width of the strip of axis values nearest to index k (half way to each neighbour; the outermost
        cells reach half a step past their value): a map's area is the sum of its viable cells' widths."""
        vals = self.values[axis]
        v = vals[k]
        lo = vals.get(k - 1, v - (vals[k + 1] - v) if k + 1 in vals else v)
        hi = vals.get(k + 1, v + (v - vals[k - 1]) if k - 1 in vals else v)
        return abs(hi - lo) / 2.0


def ring(cell):
    return max(abs(cell[0]), abs(cell[1]))


def inner_neighbours(cell):
    """The 8-neighbours one ring further in (towards the standing cell)."""
    r = ring(cell)
    return [(cell[0] + di, cell[1] + dj) for di in (-1, 0, 1) for dj in (-1, 0, 1)
            if (di or dj) and ring((cell[0] + di, cell[1] + dj)) == r - 1]


def ramp_s(cmd, max_accel, max_yaw_accel):
    """How long the controller's command ramp takes to reach cmd (config/controller/<robot>.yaml `command`)."""
    return max(math.hypot(cmd["vx"], cmd["vy"]) / max_accel, abs(cmd["yaw_rate"]) / max_yaw_accel)


def run_args(robot, cmd, heuristics, seed, opts, max_accel, max_yaw_accel):
    dur = opts["start_s"] + ramp_s(cmd, max_accel, max_yaw_accel) + opts["hold_s"]
    h = ",".join(heuristics) if heuristics else "none"
    return ["--robot", robot, "--gait", "trot", "--vx", f"{cmd['vx']:g}", "--vy", f"{cmd['vy']:g}",
            "--yaw-rate", f"{cmd['yaw_rate']:g}", "--start", f"{opts['start_s']:g}", "--duration", f"{dur:.3f}",
            "--heuristics", h, "--rpc-solve-model", opts["solve_model"], "--seed", str(seed), "--json"]


def command_limits(root, robot):
    """(max_accel, max_yaw_accel, max_speed, max_yaw_rate) of the robot's controller file."""
    import yaml
    path = os.path.join(root, "config", "controller", f"{robot}.yaml")
    with open(path) as f:
        c = yaml.safe_load(f)["command"]
    return float(c["max_accel"]), float(c["max_yaw_accel"]), float(c["max_speed"]), float(c["max_yaw_rate"])


class Sweep:
    """The state of one region sweep: every (set, command, seed) run's outcome, the cells' verdicts."""

    def __init__(self, robot, grid, sets, opts, limits, full=False, planes=PLANES):
        self.robot, self.grid, self.sets, self.opts, self.full = robot, grid, sets, opts, full
        self.planes = tuple(planes)
        self.max_accel, self.max_yaw_accel = limits[0], limits[1]
        self.outcome = {}   # (set, cmd tuple, seed) -> True upright / False fell / None error

    def key(self, set_name, cmd, seed):
        return (set_name, (cmd["vx"], cmd["vy"], cmd["yaw_rate"]), seed)

    def args(self, set_name, cmd, seed):
        return run_args(self.robot, cmd, dict(self.sets)[set_name], seed, self.opts, self.max_accel,
                        self.max_yaw_accel)

    def runs_of(self, set_name, cmd):
        return [self.outcome[k] for s in self.opts["seeds"]
                if (k := self.key(set_name, cmd, s)) in self.outcome]

    def viable(self, set_name, cmd):
        r = self.runs_of(set_name, cmd)
        return len(r) == len(self.opts["seeds"]) and all(x is True for x in r)

    def wanted(self, ring_no):
        """The runs of one ring: [(key, args)], first seeds then the rest (two stages, `stage` 0 and 1)."""
        stages = ([], [])
        seen = set()
        for set_name, _ in self.sets:
            for plane in self.planes:
                for cell in self.grid.cells(plane):
                    if ring(cell) != ring_no:
                        continue
                    cmd = self.grid.command(plane, cell)
                    if not self.full and ring_no > 0 and not any(
                            self.viable(set_name, self.grid.command(plane, n)) for n in inner_neighbours(cell)
                            if n[0] in self.grid.values[plane[0]] and n[1] in self.grid.values[plane[1]]):
                        continue
                    for n, seed in enumerate(self.opts["seeds"]):
                        k = self.key(set_name, cmd, seed)
                        if k in seen:
                            continue
                        seen.add(k)
                        stages[0 if (n == 0 or self.full) else 1].append((k, self.args(set_name, cmd, seed)))
        return stages

    def first_upright(self, k):
        set_name, cmd, _ = k
        return self.outcome.get((set_name, cmd, self.opts["seeds"][0])) is True

    def max_ring(self):
        return max(max(ring(c) for c in self.grid.cells(p)) for p in self.planes)


def fell_of(metrics):
    """True upright / False fell from a run's metrics; None when there are none (an error)."""
    if not metrics or "fell" not in metrics:
        return None
    return not bool(metrics["fell"])


def grow(sw, run_stage, on_ring=None):
    """Runs the sweep ring by ring: run_stage([(key, args)]) -> {key: outcome} for each stage (the first seeds,
    then the other seeds of the cells whose first stayed upright); fills sw.outcome."""
    for r in range(sw.max_ring() + 1):
        first, rest = sw.wanted(r)
        for n, stage in enumerate((first, rest)):
            # the later seeds only where the first stayed upright (known once stage 0 ran)
            stage = [kv for kv in stage if kv[0] not in sw.outcome and (n == 0 or sw.first_upright(kv[0]))]
            if stage:
                sw.outcome.update(run_stage(stage))
        if on_ring:
            on_ring(r)


def execute(sw, store_dir, binary, root, client, progress=True, log=None, timeout=300.0, on_ring=None):
    """grow() on the sweep engine (store_dir: resumable) and the Dask client.  Returns the engine's counts."""
    store = sweep.ResultStore(store_dir)
    version = sweep.build_version(binary, root)
    totals = {"jobs": 0, "executed": 0, "failed": 0}

    def run_stage(stage):
        s = sweep.run_sweep([a for _, a in stage], store_dir, binary, client, root=root, timeout=timeout,
                            progress=progress, **({"log": log} if log else {}))
        for key in totals:
            totals[key] += s[key]
        out = {}
        for k, a in stage:
            rec = store.load(sweep.job_key(a, version, root)) or {}
            out[k] = fell_of(rec.get("metrics")) if rec.get("status") == "done" else None
        return out

    grow(sw, run_stage, on_ring)
    return totals


def stored(sw, store_dir):
    """--report-only: outcomes from the newest finished record of each run's arguments, whatever build (a run
    not in the store stays unknown, and its cell not viable)."""
    by_args = sweep.newest_by_args(store_dir)

    def run_stage(stage):
        out = {}
        for k, a in stage:
            rec = by_args.get(tuple(sweep.job_args(a)))
            if rec is not None:
                out[k] = fell_of(rec.get("metrics"))
        return out

    grow(sw, run_stage)


def axis_max(sw, set_name, axis):
    """(largest |command| on the axis reached from standing through viable cells, per sign (neg, pos))."""
    best = {}
    for sign in (-1, 1):
        m = 0.0   # stays 0 when the standing cell (k = 0) is not viable
        for k in itertools.count(0):
            v = sw.grid.values[axis].get(sign * k)
            if v is None or not sw.viable(set_name, dict({"vx": 0.0, "vy": 0.0, "yaw_rate": 0.0}, **{axis: v})):
                break
            m = abs(v)
        best[sign] = m
    return best[-1], best[1]


def summarize(sw):
    """The document of docs/regions/<robot>.json: per set its cells, max viable commands and areas."""
    out = {"robot": sw.robot, "seeds": list(sw.opts["seeds"]), "hold_s": sw.opts["hold_s"],
           "start_s": sw.opts["start_s"], "solve_model": sw.opts["solve_model"], "full_grid": sw.full,
           "steps": {a: sw.grid.steps[a] for a in AXES}, "limits": {a: sw.grid.limits[a] for a in AXES},
           "planes": [plane_name(p) for p in sw.planes], "sets": []}
    for set_name, heur in sw.sets:
        cells, seen, areas = [], set(), {}
        for plane in sw.planes:
            area = 0.0
            for cell in sw.grid.cells(plane):
                cmd = sw.grid.command(plane, cell)
                runs = sw.runs_of(set_name, cmd)
                if sw.viable(set_name, cmd):
                    area += sw.grid.cell_width(plane[0], cell[0]) * sw.grid.cell_width(plane[1], cell[1])
                t = (cmd["vx"], cmd["vy"], cmd["yaw_rate"])
                if t in seen:
                    continue
                seen.add(t)
                cells.append(dict(cmd, runs=len(runs), upright=sum(1 for x in runs if x is True),
                                  errors=sum(1 for x in runs if x is None)))
            areas[plane_name(plane)] = round(area, 4)
        s = {"name": set_name, "heuristics": list(heur), "cells": cells}
        for a in AXES:
            neg, pos = axis_max(sw, set_name, a)
            s[f"{a}_max"] = max(neg, pos)
            s[f"{a}_max_neg"], s[f"{a}_max_pos"] = neg, pos
        s["area"] = areas.get(plane_name(PLANES[0]))
        s["areas"] = areas
        out["sets"].append(s)
    base = next((s for s in out["sets"] if s["name"] == "naive"), None)
    for s in out["sets"]:
        s["area_gain"] = ({p: (round(v / base["areas"][p], 3) if base["areas"][p] > 0 else None)
                           for p, v in s["areas"].items()} if base else None)
    return out


# ------------------------------------------------------------------------------------------------ recheck
def boundary(sw, set_name):
    """The viable commands with a 4-neighbour (in any plane) that is not viable or off the grid (the claims
    furthest out): where a lucky seed would show first."""
    out = []
    for plane in sw.planes:
        va, vb = sw.grid.values[plane[0]], sw.grid.values[plane[1]]
        for cell in sw.grid.cells(plane):
            cmd = sw.grid.command(plane, cell)
            if not sw.viable(set_name, cmd):
                continue
            for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                n = (cell[0] + di, cell[1] + dj)
                if n[0] not in va or n[1] not in vb or not sw.viable(set_name, sw.grid.command(plane, n)):
                    out.append(cmd)
                    break
    uniq = {(c["vx"], c["vy"], c["yaw_rate"]): c for c in out}
    return [uniq[k] for k in sorted(uniq)]


def recheck_jobs(sw, seed):
    """[(set, cmd, args)] reruns of every set's boundary cells with a seed the map was not made with."""
    if seed in sw.opts["seeds"]:
        raise ValueError(f"the recheck seed {seed} is one of the map's seeds {list(sw.opts['seeds'])}")
    return [(name, cmd, run_args(sw.robot, cmd, heur, seed, sw.opts, sw.max_accel, sw.max_yaw_accel))
            for name, heur in sw.sets for cmd in boundary(sw, name)]


def recheck_summary(jobs, results, seed):
    """{set: {seed, runs, upright, fell: [cmd]}} from the reruns' outcomes (results: args tuple -> outcome)."""
    out = {}
    for name, cmd, args in jobs:
        s = out.setdefault(name, {"seed": seed, "runs": 0, "upright": 0, "errors": 0, "not_run": 0, "fell": []})
        k = tuple(sweep.job_args(args))
        if k not in results:
            s["not_run"] += 1
            continue
        o = results[k]
        s["runs"] += 1
        if o is True:
            s["upright"] += 1
        elif o is None:
            s["errors"] += 1
        else:
            s["fell"].append(cmd)
    return out


# ------------------------------------------------------------------------------------------------ report
def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_maps(doc, path, thesis=THESIS):
    """Fig. 4-13: a row per plane, a column per set; dark = upright in every seed, grey = fell in some,
    white = not run (beyond the grown boundary).  The thesis' naive and full maxima as dashed boxes."""
    from matplotlib.patches import Patch, Rectangle
    plt = _plt()
    sets = doc["sets"]
    planes = [tuple(p.split("-")) for p in doc["planes"]]
    fig, axs = plt.subplots(len(planes), len(sets), figsize=(2.6 * len(sets) + 1, 2.6 * len(planes) + 1.2),
                            squeeze=False)
    steps = doc["steps"]
    for col, s in enumerate(sets):
        byc = {(c["vx"], c["vy"], c["yaw_rate"]): c for c in s["cells"]}
        for row, plane in enumerate(planes):
            ax = axs[row][col]
            a, b = plane
            for c in byc.values():
                other = ({"vx", "vy", "yaw_rate"} - {a, b}).pop()
                if c[other] != 0:
                    continue
                if c["runs"] == 0:
                    continue
                viable = c["runs"] == len(doc["seeds"]) and c["upright"] == c["runs"]
                color = "#1b3a5c" if viable else ("#c9a227" if c["upright"] else "#d9d9d9")
                ax.add_patch(Rectangle((c[a] - steps[a] / 2, c[b] - steps[b] / 2), steps[a], steps[b],
                                       facecolor=color, edgecolor="white", linewidth=0.4))
            for name, style in (("naive", ":"), ("full", "--")):
                t = thesis.get(name, {})
                if f"{a}_max" in t and f"{b}_max" in t:
                    ax.add_patch(Rectangle((-t[f"{a}_max"], -t[f"{b}_max"]), 2 * t[f"{a}_max"], 2 * t[f"{b}_max"],
                                           fill=False, linestyle=style, edgecolor="#b22222", linewidth=0.9))
            la = max(doc["limits"][a], thesis["full"][f"{a}_max"]) + steps[a]
            lb = max(doc["limits"][b], thesis["full"][f"{b}_max"]) + steps[b]
            ax.set_xlim(-la, la)
            ax.set_ylim(-lb, lb)
            ax.axhline(0, color="#888", lw=0.3)
            ax.axvline(0, color="#888", lw=0.3)
            ax.set_xlabel(f"{a} [{AXES[a][1]}]", fontsize=8)
            ax.set_ylabel(f"{b} [{AXES[b][1]}]", fontsize=8)
            ax.tick_params(labelsize=7)
            if row == 0:
                ax.set_title(f"{chr(ord('a') + col)}) {s['name']}", fontsize=9)
            ax.text(0.02, 0.02, f"area {s['areas'][plane_name(plane)]:.1f}", transform=ax.transAxes, fontsize=7)
    handles = [Patch(color="#1b3a5c", label=f"upright in all {len(doc['seeds'])} seeds"),
               Patch(color="#c9a227", label="fell in some seeds"), Patch(color="#d9d9d9", label="fell"),
               Patch(facecolor="white", edgecolor="#999", label="not run (beyond the boundary)"),
               Patch(fill=False, linestyle=":", edgecolor="#b22222", label="thesis naive max"),
               Patch(fill=False, linestyle="--", edgecolor="#b22222", label="thesis full max")]
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.suptitle(f"Viable operating regions, {doc['robot']}, trot (Fig. 4-13): heuristics added left to right",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 0.96))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def report_md(doc, info):
    """The markdown table of a region sweep beside the thesis' numbers."""
    lines = [f"# Viable operating regions, {doc['robot']}", "",
             f"{info.get('runs', '?')} runs, seeds {doc['seeds']}, hold {doc['hold_s']:g} s after the ramp, "
             f"grid steps vx {doc['steps']['vx']:g} m/s, vy {doc['steps']['vy']:g} m/s, yaw rate "
             f"{doc['steps']['yaw_rate']:g} rad/s out to ±{doc['limits']['vx']:g}, ±{doc['limits']['vy']:g}, "
             f"±{doc['limits']['yaw_rate']:g}; {'every cell' if doc['full_grid'] else 'grown from standing'}; "
             f"solve latency model {doc['solve_model']} ms; host {info.get('host', '?')}, "
             f"wall time {info.get('wall_s', 0) / 60:.1f} min, commit {info.get('commit', '?')[:12]}.", "",
             "| set | heuristics | max \\|vx\\| (−/+) m/s | max \\|vy\\| (−/+) m/s | max \\|ψ̇\\| (−/+) rad/s | "
             "area vx-vy m²/s² | vx-ψ̇ | vy-ψ̇ | gain vx-vy / vx-ψ̇ / vy-ψ̇ | recheck |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for s in doc["sets"]:
        g = s.get("area_gain") or {}
        gain = " / ".join("—" if g.get(plane_name(p)) is None else f"{g[plane_name(p)]:.2f}×" for p in PLANES)
        rc = (doc.get("recheck") or {}).get(s["name"])
        rc_txt = (f"{rc['upright']}/{rc['runs']} (seed {rc['seed']})" + (f", {rc['not_run']} not run" if rc["not_run"]
                                                                          else "")) if rc else "—"
        lines.append(f"| {s['name']} | {', '.join(s['heuristics']) or 'none (4.20)'} | "
                     f"{s['vx_max']:g} ({s['vx_max_neg']:g}/{s['vx_max_pos']:g}) | "
                     f"{s['vy_max']:g} ({s['vy_max_neg']:g}/{s['vy_max_pos']:g}) | "
                     f"{s['yaw_rate_max']:g} ({s['yaw_rate_max_neg']:g}/{s['yaw_rate_max_pos']:g}) | "
                     + " | ".join("—" if plane_name(p) not in s["areas"] else f"{s['areas'][plane_name(p)]:.2f}"
                                  for p in PLANES) + f" | {gain} | {rc_txt} |")
    t = THESIS
    lines += [f"| thesis naive | none | {t['naive']['vx_max']} | {t['naive']['vy_max']} | "
              f"{t['naive']['yaw_rate_max']} | | | | | |",
              f"| thesis full | all | {t['full']['vx_max']} | {t['full']['vy_max']} | {t['full']['yaw_rate_max']} "
              f"| | | | ≈{t['full']['area_gain']:g}× | |", ""]
    return "\n".join(lines)
