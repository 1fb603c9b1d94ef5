#!/usr/bin/env python3
"""Thesis Fig. 4-14 in our simulator: the pitch compensation's a1, a0 learned on line (4.33-4.34) while the
forward command steps through a range of speeds, and the pitch error with and without them (docs/adaptation.md).

Runs cheetah-run one at a time (same seed, --rpc-solve-model 1.5:0.7: deterministic): for each robot, the
timeline without adaptation, with --adapt pitch, and again without adaptation but with the values learned in
the adapted run written into a copy of the heuristics file ("learned constants", as the thesis keeps them in
the robot's memory).  Prints pitch error mean +- std per run and writes a plot.

    python3 scripts/adaptation_experiment.py --out docs/plots/adaptation_pitch.png
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Trot in place 3 s (a0 learns below v_min), then forward and backward steps of 2 s each.
SPEEDS = [0.0, 0.5, 1.0, 1.5, 2.0, 1.0, 0.5, 0.0, -0.5, -1.0, -1.5, -1.0, 0.0]
ROBOTS = {"nominal": "mini_cheetah", "com_forward": "config/experiments/robots/mini_cheetah_com_forward.yaml"}


def timeline(speeds, first_s=3.0, step_s=2.0):
    items, t = [], 0.0
    for k, v in enumerate(speeds):
        items.append(f"{t:g}:{v:g}:0:0")
        t += first_s if k == 0 else step_s
    return ",".join(items), t


def run(build, robot, tl, duration, extra, trace):
    cmd = [os.path.join(build, "bin", "cheetah-run"), "--robot", robot, "--gait", "trot", "--timeline", tl,
           "--duration", f"{duration:g}", "--rpc-solve-model", "1.5:0.7", "--seed", "1", "--json",
           "--trace", trace] + extra
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if out.returncode not in (0, 3):
        sys.exit(f"{' '.join(cmd)}: exit {out.returncode}\n{out.stderr}")
    return json.loads(out.stdout)


def learned_controller(work, adapted):
    """A controller file whose heuristics file has the learned pitch a1, a0 (orientation compensation)."""
    heur = open(os.path.join(ROOT, "config/heuristics/mini_cheetah.yaml")).read()
    block = re.search(r"orientation_compensation:.*?\n  a1: \[([^,]+), ([^\]]+)\](.*?)\n  a0: \[([^,]+), ([^\]]+)\]",
                      heur, re.S)
    new = (f"orientation_compensation:  # learned by scripts/adaptation_experiment.py\n"
           f"  a1: [{block.group(1)}, {adapted['pitch_a1']!r}]\n  a0: [{block.group(4)}, {adapted['pitch_a0']!r}]")
    heur = heur[:block.start()] + new + heur[block.end():]
    hpath = os.path.join(work, "heuristics.yaml")
    open(hpath, "w").write(heur)
    ctl = open(os.path.join(ROOT, "config/controller/mini_cheetah.yaml")).read()
    ctl = ctl.replace("../rpc/rpc.yaml", os.path.join(ROOT, "config/rpc/rpc.yaml"))
    ctl = ctl.replace("../heuristics/mini_cheetah.yaml", hpath)
    cpath = os.path.join(work, "controller.yaml")
    open(cpath, "w").write(ctl)
    return cpath


def read_trace(path):
    rows = list(csv.DictReader(open(path)))
    return {k: np.array([float(r[k]) for r in rows]) for k in ("t", "pitch", "vx_cmd", "pitch_a1", "pitch_a0")}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs/plots/adaptation_pitch.png"))
    ap.add_argument("--robots", default="nominal,com_forward")
    args = ap.parse_args()
    tl, t_end = timeline(SPEEDS)
    start = 1.5
    duration = start + t_end + 1.0
    results = {}
    with tempfile.TemporaryDirectory() as work:
        for name in args.robots.split(","):
            robot = ROBOTS[name]
            runs = {}
            for label, extra in (("off", []), ("adapting", ["--adapt", "pitch"])):
                trace = os.path.join(work, f"{name}_{label}.csv")
                runs[label] = (run(args.build, robot, tl, duration, extra, trace), read_trace(trace))
            ctl = learned_controller(work, runs["adapting"][0]["adapted"])
            trace = os.path.join(work, f"{name}_learned.csv")
            runs["learned constants"] = (run(args.build, robot, tl, duration, ["--controller", ctl], trace),
                                         read_trace(trace))
            results[name] = runs
            for label, (j, _) in runs.items():
                a = j["adapted"]
                print(f"{name:12s} {label:18s} fell {str(j['fell']):5s} pitch error {j['pitch_error_mean_rad']:+.4f} "
                      f"+- {j['pitch_error_std_rad']:.4f} rad  vx_rmse {j['vx_rmse']:.3f}  "
                      f"a1 {a['pitch_a1']:+.4f} a0 {a['pitch_a0']:+.4f}")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = list(results)
    fig, axes = plt.subplots(3, len(names), figsize=(6.5 * len(names), 8), sharex=True, squeeze=False)
    for c, name in enumerate(names):
        runs = results[name]
        ax = axes[0][c]
        for label, (j, tr) in runs.items():
            ax.plot(tr["t"], tr["pitch"], lw=0.7, label=f"{label}: {j['pitch_error_mean_rad']:+.4f} "
                                                          f"± {j['pitch_error_std_rad']:.4f} rad")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel("pitch (truth) [rad]")
        ax.set_title(f"{name} robot: pitch error (commanded 0)")
        ax.legend(fontsize=7)
        tr = runs["adapting"][1]
        axes[1][c].plot(tr["t"], tr["pitch_a1"], label="a1 [rad s/m]")
        axes[1][c].plot(tr["t"], tr["pitch_a0"], label="a0 [rad]")
        axes[1][c].set_ylabel("learned parameters")
        axes[1][c].legend(fontsize=7)
        axes[2][c].plot(tr["t"], tr["vx_cmd"], color="k")
        axes[2][c].set_ylabel("forward command (ramped) [m/s]")
        axes[2][c].set_xlabel("simulated time [s]")
    fig.tight_layout()
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print("wrote", args.out)


if __name__ == "__main__":
    main()
