#!/usr/bin/env python3
"""Gain tuning of the RPC weights (thesis 5.4) through cheetah-run on the sweep engine
(python/cheetahrpc/gains.py, docs/gains.md).

  gains.py [--robot NAME] [--build DIR] [--out DIR] [--seeds 1,2] [--held-out-seeds 101,102] [--steps N]
           [--factor F] [--passes N] [--min-gain X] [--jobs N | --scheduler tcp://HOST:PORT] [--report-only]
           [--no-fig56] [--publish DOCS]

Writes OUT (default BUILD/gains/ROBOT): gains.json (tuned weights, scores, every pass and every value tried),
report.md, weights.yaml (the tuned weights: block for an RPC file; the shipped file is never edited),
fig56.png (Fig. 5-6: the yaw-rate weight at 1 and 500, actual against predicted yaw rate) and runs/ (the
engine's store: a rerun takes every finished run from there and replays the same decisions, so an interrupted
tuning resumes).  --publish DOCS also writes DOCS/gains/ROBOT.json and DOCS/plots/gains/.
Exit status: 0 when the tuning finished and was written, 1 when runs failed or the sweep could not run, 2 on
bad usage.
"""
import argparse
import json
import os
import shutil
import socket
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "python"))
from cheetahrpc import gains, sweep  # noqa: E402


def _int_list(text):
    try:
        out = tuple(int(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"a comma-separated list of integers, not {text!r}")
    if not out:
        raise argparse.ArgumentTypeError("at least one seed")
    return out


def rpc_file_of(robot):
    """The RPC file the robot's controller file names (files.rpc, relative to it)."""
    import yaml
    ctrl = os.path.join(ROOT, "config", "controller", f"{robot}.yaml")
    with open(ctrl) as f:
        doc = yaml.safe_load(f)
    return os.path.normpath(os.path.join(os.path.dirname(ctrl), doc["files"]["rpc"]))


def fig56(binary, robot, weights, opts, out_dir):
    """Two traced runs, the yaw-rate weight at 1 and at 500 (the thesis' two bounds), forward trot at 1 m/s."""
    cases = []
    for value in (1.0, 500.0):
        w = json.loads(json.dumps(weights))
        w["Q_thetadot"][2] = value
        stem = os.path.join(out_dir, f"fig56_wz{value:g}")
        args = [a for a in gains.run_args(robot, gains.SETPOINTS[0], w, 1, opts) if a != "--json"]
        subprocess.run([binary] + args + ["--trace", stem + ".csv", "--plan-trace", stem + ".jsonl"],
                       check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=600)
        actual, preds = gains.yaw_prediction_series(stem + ".csv", stem + ".jsonl")
        cases.append((f"yaw-rate weight {value:g}", actual, preds))
    t1 = opts["duration_s"]
    path = os.path.join(out_dir, "fig56.png")
    gains.plot_fig56(cases, path, t_window=(t1 - 1.5, t1))
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    d = gains.DEFAULTS
    ap.add_argument("--robot", default="mini_cheetah", help="config/controller/NAME.yaml's RPC file (default mini_cheetah)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build folder (default: build)")
    ap.add_argument("--out", help="output folder (default: BUILD/gains/ROBOT)")
    ap.add_argument("--seeds", type=_int_list, default=d["seeds"], help="seeds of every value (default 1,2)")
    ap.add_argument("--held-out-seeds", type=_int_list, default=(101, 102),
                    help="new seeds scoring the shipped and the tuned set at the end (default 101,102)")
    ap.add_argument("--steps", type=int, default=d["max_steps"], help=f"log steps each way (default {d['max_steps']})")
    ap.add_argument("--factor", type=float, default=d["factor"], help="ratio of one step (default sqrt(10))")
    ap.add_argument("--passes", type=int, default=d["max_passes"], help=f"at most this many passes (default {d['max_passes']})")
    ap.add_argument("--min-gain", type=float, default=d["min_gain"], help="relative score gain a move needs (default 0.02)")
    ap.add_argument("--only", help="comma-separated weights to sweep, as in the report, e.g. 'Q_thetadot[yaw]' "
                    "(default: every non-zero weight)")
    ap.add_argument("--setpoints", help="comma-separated setpoints (default all: "
                    f"{','.join(s[0] for s in gains.SETPOINTS)})")
    ap.add_argument("--duration", type=float, default=d["duration_s"],
                    help=f"simulated time of a run, {d['start_s']:g} s of it standing up [s] (default {d['duration_s']:g})")
    ap.add_argument("--jobs", type=int, default=2, help="runs side by side on a local cluster (default 2)")
    ap.add_argument("--scheduler", help="a Dask scheduler's address, tcp://HOST:PORT (default: a local cluster)")
    ap.add_argument("--report-only", action="store_true", help="run nothing: the report from the stored runs")
    ap.add_argument("--bounds-decades", type=int, default=4,
                    help="after the tuning, each weight of the tuned set alone in x10 steps out to 10^N each way "
                    "until a run falls: its stability bounds, first seed only (default 4; 0: none)")
    ap.add_argument("--no-fig56", action="store_true", help="skip Fig. 5-6's two traced runs")
    ap.add_argument("--publish", metavar="DOCS", help="also write DOCS/gains/ROBOT.json and DOCS/plots/gains/")
    ap.add_argument("--quiet", action="store_true", help="no progress bar (one line per weight still)")
    a = ap.parse_args(argv)

    binary = os.path.join(a.build, "bin", "cheetah-run")
    if not os.path.isfile(binary):
        print(f"gains.py: no {binary} (build it first: make -j2 all)", file=sys.stderr)
        return 2
    if a.steps < 1 or a.passes < 1 or a.factor <= 1.0 or not 0.0 <= a.min_gain < 1.0 or a.jobs < 1:
        print("gains.py: --steps and --passes >= 1, --factor > 1, --min-gain in [0, 1), --jobs >= 1", file=sys.stderr)
        return 2
    if a.duration <= d["start_s"] + 0.5:
        print(f"gains.py: --duration must leave more than 0.5 s after the {d['start_s']:g} s stand-up", file=sys.stderr)
        return 2
    try:
        start = gains.load_weights(rpc_file_of(a.robot))
    except (OSError, KeyError, TypeError, ValueError) as e:
        print(f"gains.py: {a.robot}: {e}", file=sys.stderr)
        return 2
    labels = [gains.weight_label(b, j) for b, j in gains.tunable(start)]
    only = a.only.split(",") if a.only else None
    if only and set(only) - set(labels):
        print(f"gains.py: --only: unknown {sorted(set(only) - set(labels))} (known: {', '.join(labels)})", file=sys.stderr)
        return 2
    by_name = {s[0]: s for s in gains.SETPOINTS}
    sp_names = a.setpoints.split(",") if a.setpoints else list(by_name)
    if set(sp_names) - set(by_name):
        print(f"gains.py: --setpoints: unknown {sorted(set(sp_names) - set(by_name))} (known: {', '.join(by_name)})",
              file=sys.stderr)
        return 2
    setpoints = tuple(by_name[n] for n in sp_names)
    opts = dict(d, seeds=a.seeds, max_steps=a.steps, factor=a.factor, max_passes=a.passes, min_gain=a.min_gain,
                duration_s=a.duration)
    out = a.out or os.path.join(a.build, "gains", a.robot)
    store_dir = os.path.join(out, "runs")
    os.makedirs(store_dir, exist_ok=True)
    t0 = time.time()
    client = None if a.report_only else sweep.connect(a.scheduler, a.jobs)
    bar = None
    try:
        if not a.quiet:
            from tqdm import tqdm
            bar = tqdm(total=len(only or labels) * a.passes, unit="weight", desc="tuning")
        log = bar.write if bar else (lambda m: print(m, flush=True))
        ev = gains.engine_evaluator(a.robot, opts, setpoints, store_dir, binary, ROOT, client)
        tuner = gains.Tuner(start, opts, setpoints=setpoints, log=log, only=only)

        def on_weight(p, rec):
            if bar:
                bar.update(1)
        tuner.run(ev, on_weight=on_weight)
        held_opts = dict(opts, seeds=a.held_out_seeds)
        held_ev = gains.engine_evaluator(a.robot, held_opts, setpoints, store_dir, binary, ROOT, client)
        (rs, rt) = held_ev([tuner.start, tuner.weights])
        s_ship, p_ship = gains.score(rs, setpoints, a.held_out_seeds, opts["w_pred"])
        s_tuned, p_tuned = gains.score(rt, setpoints, a.held_out_seeds, opts["w_pred"])
        held = {"seeds": list(a.held_out_seeds), "score_shipped": s_ship, "score_tuned": s_tuned,
                "parts_shipped": p_ship, "parts_tuned": p_tuned}
        failed = ev.totals["failed"] + held_ev.totals["failed"]
        bounds = None
        if a.bounds_decades > 0:
            b_opts = dict(opts, seeds=a.seeds[:1])
            b_ev = gains.engine_evaluator(a.robot, b_opts, setpoints, store_dir, binary, ROOT, client)
            log("stability bounds of the tuned set:")
            bounds = {"opts": {"factor": 10.0, "decades": a.bounds_decades, "seeds": list(a.seeds[:1])},
                      "weights": gains.stability_bounds(b_ev, tuner.weights, only, 10.0, a.bounds_decades, log)}
            failed += b_ev.totals["failed"]
    except KeyError as e:
        print(f"gains.py: --report-only: {e}", file=sys.stderr)
        return 1
    except (sweep.ClusterError, sweep.StoreBusyError, RuntimeError, OSError) as e:
        print(f"gains.py: {e}", file=sys.stderr)
        return 1
    finally:
        if bar:
            bar.close()
        if client is not None:
            sweep.close_client(client)
    doc = gains.document(tuner, held, bounds)
    commit, dirty = sweep.git_commit(ROOT)
    info_path = os.path.join(out, "report_info.json")
    info = {"runs": len(tuner.cache) * len(setpoints) * len(a.seeds), "host": socket.gethostname(),
            "wall_s": time.time() - t0, "commit": commit + ("+dirty" if dirty else "")}
    if a.report_only and os.path.exists(info_path):
        with open(info_path) as f:
            info = json.load(f)
    else:
        sweep.write_json(info_path, info)
    doc["info"] = info
    sweep.write_json(os.path.join(out, "gains.json"), doc)
    with open(os.path.join(out, "weights.yaml"), "w") as f:
        f.write(gains.rpc_yaml_weights(tuner.weights))
    figs = []
    if not a.no_fig56 and not a.report_only:
        figs.append(fig56(binary, a.robot, start, opts, out))
    elif os.path.exists(os.path.join(out, "fig56.png")):
        figs.append(os.path.join(out, "fig56.png"))
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write(gains.report_md(doc) + ("\n![Fig. 5-6](fig56.png)\n" if figs else ""))
    print(f"gains.py: score shipped {doc['score_shipped']:.4f} -> tuned {doc['score_tuned']:.4f} on seeds "
          f"{list(a.seeds)}; new seeds {held['seeds']}: {s_ship:.4f} -> {s_tuned:.4f}; "
          f"{len(doc['changed'])} weight(s) changed; {out}/report.md")
    if a.publish:
        os.makedirs(os.path.join(a.publish, "gains"), exist_ok=True)
        os.makedirs(os.path.join(a.publish, "plots", "gains"), exist_ok=True)
        sweep.write_json(os.path.join(a.publish, "gains", f"{a.robot}.json"), doc)
        for p in figs:
            shutil.copy(p, os.path.join(a.publish, "plots", "gains", f"{a.robot}_" + os.path.basename(p)))
    if failed:
        print(f"gains.py: {failed} run(s) without a result after their retry (scored as falls)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
