#!/usr/bin/env python3
"""Thesis Figs. 4-14 and 4-15 in our simulator (docs/adaptation.md).

--experiment pitch (Fig. 4-14): the pitch compensation's a1, a0 learned on line (4.33-4.34) while the
forward command steps through a range of speeds, and the pitch error with and without them.

Runs cheetah-run one at a time (same seed, --rpc-solve-model 1.5:0.7: deterministic): for each robot, the
timeline without adaptation, with --adapt pitch, and again without adaptation but with the values learned in
the adapted run written into a copy of the heuristics file ("learned constants", as the thesis keeps them in
the robot's memory).  Prints pitch error mean +- std per run and writes a plot.

    python3 scripts/adaptation_experiment.py --out docs/plots/adaptation_pitch.png

--experiment stepping (Fig. 4-15): a swing-tracking error made on purpose (the weak swing gains of
config/experiments/controllers/mini_cheetah_weak_swing.yaml) makes the feet land off their footsteps; from
translational stepping a1 = a0 = 0 (config/experiments/heuristics/mini_cheetah_stepping_zero.yaml) the law
learns while trotting at each of --speeds; the landing error with and without it, over --seeds.

    python3 scripts/adaptation_experiment.py --experiment stepping --out docs/plots/adaptation_stepping.png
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


def run(build, robot, tl, duration, extra, trace, seed=1):
    cmd = [os.path.join(build, "bin", "cheetah-run"), "--robot", robot, "--gait", "trot", "--timeline", tl,
           "--duration", f"{duration:g}", "--rpc-solve-model", "1.5:0.7", "--seed", str(seed), "--json",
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


WEAK_SWING = "config/experiments/controllers/mini_cheetah_weak_swing.yaml"
STEPPING_ZERO = "config/experiments/heuristics/mini_cheetah_stepping_zero.yaml"


def touchdowns(path):
    """[(t, leg, landing error)] of a trace: its step_err<leg> columns change at each touchdown."""
    rows = list(csv.DictReader(open(path)))
    out, last = [], [None] * 4
    for r in rows:
        for i in range(4):
            v = float(r[f"step_err{i}"])
            if v == v and v != last[i]:
                out.append((float(r["t"]), i, v))
                last[i] = v
    return out


def stepping(args):
    """Fig. 4-15: per speed and seed, the weak-swing robot from a1 = a0 = 0, without and with --adapt stepping."""
    speeds = [float(v) for v in args.speeds.split(",")]
    seeds = [int(v) for v in args.seeds.split(",")]
    start, hold = 1.5, args.hold
    res = {}
    with tempfile.TemporaryDirectory() as work:
        for v in speeds:
            for seed in seeds:
                for label, extra in (("off", []), ("adapting", ["--adapt", "stepping"])):
                    trace = os.path.join(work, f"v{v:g}_s{seed}_{label}.csv")
                    j = run(args.build, "mini_cheetah", f"0:{v:g}:0:0", start + hold, extra + [
                        "--controller", WEAK_SWING, "--heuristics-file", STEPPING_ZERO], trace, seed)
                    td = touchdowns(trace)
                    tr = list(csv.DictReader(open(trace)))
                    # the last second's landings: where the learning has (or has not) brought the error
                    late = [e for t, _, e in td if t > start + hold - 1.0]
                    res[(v, seed, label)] = {"json": j, "td": td, "late_mm": 1e3 * float(np.mean(late)) if late else
                                             float("nan"), "t": [float(r["t"]) for r in tr],
                                             "a1x": [float(r["step_a1_x"]) for r in tr],
                                             "a0x": [float(r["step_a0_x"]) for r in tr]}
    print("| speed [m/s] | case | upright | landing error, whole run [mm] median (worst) | last 1 s [mm] median "
          "(worst) | learned a1_x [s], a0_x [m] (seed 1) |")
    print("|---|---|---|---|---|---|")
    for v in speeds:
        for label in ("off", "adapting"):
            rs = [res[(v, s, label)] for s in seeds]
            up = sum(not r["json"]["fell"] for r in rs)
            whole = [1e3 * r["json"]["step_error_mean_m"] for r in rs]
            late = [r["late_mm"] for r in rs]
            a = rs[0]["json"]["adapted"]
            print(f"| {v:g} | {label} | {up}/{len(rs)} | {np.median(whole):.1f} ({max(whole):.1f}) | "
                  f"{np.median(late):.1f} ({max(late):.1f}) | {a['step_a1'][0]:+.4f}, {a['step_a0'][0]:+.4f} |")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, len(speeds), figsize=(5 * len(speeds), 6.5), sharex=True, squeeze=False)
    for c, v in enumerate(speeds):
        ax = axes[0][c]
        for label, color in (("off", "tab:red"), ("adapting", "tab:blue")):
            r = res[(v, seeds[0], label)]
            ax.plot([t for t, _, _ in r["td"]], [1e3 * e for _, _, e in r["td"]], "x" if label == "off" else ".",
                    ms=4, color=color,
                    label=f"{label}: last 1 s {r['late_mm']:.1f} mm")
        ax.set_title(f"trot at {v:g} m/s, weak swing gains (seed {seeds[0]})")
        ax.set_ylabel("landing error per touchdown [mm]")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        r = res[(v, seeds[0], "adapting")]
        axes[1][c].plot(r["t"], r["a1x"], label="a1_x [s]")
        axes[1][c].plot(r["t"], r["a0x"], label="a0_x [m]")
        axes[1][c].set_ylabel("learned stepping parameters")
        axes[1][c].set_xlabel("simulated time [s]")
        axes[1][c].legend(fontsize=8)
        axes[1][c].grid(alpha=0.3)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print("wrote", args.out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--experiment", choices=("pitch", "stepping"), default="pitch")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", help="the plot (default docs/plots/adaptation_<experiment>.png)")
    ap.add_argument("--robots", default="nominal,com_forward", help="pitch: the robots")
    ap.add_argument("--speeds", default="0.5,1.0,1.5", help="stepping: forward commands [m/s]")
    ap.add_argument("--seeds", default="1,2,3", help="stepping: seeds of every speed and case")
    ap.add_argument("--hold", type=float, default=8.0, help="stepping: trot this long at each speed [s]")
    args = ap.parse_args()
    args.out = args.out or os.path.join(ROOT, f"docs/plots/adaptation_{args.experiment}.png")
    if args.experiment == "stepping":
        return stepping(args)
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
