#!/usr/bin/env python3
"""Viable operating regions (thesis 4.3, Fig. 4-13) through cheetah-run on the sweep engine
(python/cheetahrpc/regions.py, docs/regions.md).

  regions.py [--robot NAME] [--build DIR] [--out DIR] [--sets a,b,...] [--seeds 1,2,3] [--step-vx M_S]
             [--step-vy M_S] [--step-yaw-rate RAD_S] [--max-vx ...] [--planes vx-vy,...] [--hold S] [--full]
             [--recheck-seed N]
             [--jobs N | --scheduler tcp://HOST:PORT] [--report-only] [--publish DOCS]

Writes OUT (default BUILD/regions/ROBOT): regions.json (the cells and numbers of every set), report.md,
regions.png (the maps), runs/ (the sweep engine's store: a rerun runs only what is missing, so an interrupted
sweep resumes).  --publish DOCS also writes DOCS/regions/ROBOT.json and DOCS/plots/regions/ROBOT.png.
Exit status: 0 when the maps were written, 1 when a run failed (no result after its retry), 2 on bad usage.
"""
import argparse
import json
import os
import shutil
import socket
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "python"))
from cheetahrpc import regions, sweep  # noqa: E402


def _int_list(text, what):
    try:
        return tuple(int(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{what}: a comma-separated list of integers, not {text!r}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    d = regions.DEFAULTS
    ap.add_argument("--robot", default="mini_cheetah", help="config/robots/NAME.yaml (default mini_cheetah)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build folder (default: build)")
    ap.add_argument("--out", help="output folder (default: BUILD/regions/ROBOT)")
    ap.add_argument("--sets", help=f"comma-separated heuristic sets (default all: {','.join(regions.SET_NAMES)})")
    ap.add_argument("--seeds", type=lambda t: _int_list(t, "--seeds"), default=d["seeds"],
                    help="seeds of every cell; a cell is viable when all stay upright (default 1,2,3)")
    for a in regions.AXES:
        o = a.replace("_", "-")
        ap.add_argument(f"--step-{o}", type=float, default=d[f"step_{a}"], help=f"grid step (default {d[f'step_{a}']})")
        ap.add_argument(f"--max-{o}", type=float, default=regions.AXES[a][2],
                        help=f"grid extent, the thesis' validation range (default {regions.AXES[a][2]})")
    ap.add_argument("--planes", help="comma-separated planes (default all: "
                    f"{','.join(regions.plane_name(p) for p in regions.PLANES)})")
    ap.add_argument("--hold", type=float, default=d["hold_s"], help=f"hold after the ramp [s] (default {d['hold_s']})")
    ap.add_argument("--full", action="store_true", help="every cell with every seed (default: grown from standing)")
    ap.add_argument("--recheck-seed", type=int, default=101,
                    help="rerun every set's boundary cells with this seed (default 101; 0: no recheck)")
    ap.add_argument("--jobs", type=int, default=2, help="runs side by side on a local cluster (default 2)")
    ap.add_argument("--scheduler", help="a Dask scheduler's address, tcp://HOST:PORT (default: a local cluster)")
    ap.add_argument("--report-only", action="store_true", help="run nothing: maps from the stored runs")
    ap.add_argument("--publish", metavar="DOCS", help="also write DOCS/regions/ROBOT.json, DOCS/plots/regions/ROBOT.png")
    ap.add_argument("--quiet", action="store_true", help="no progress bars")
    a = ap.parse_args(argv)

    binary = os.path.join(a.build, "bin", "cheetah-run")
    if not os.path.isfile(binary):
        print(f"regions.py: no {binary} (build it first: make -j2 all)", file=sys.stderr)
        return 2
    names = a.sets.split(",") if a.sets else list(regions.SET_NAMES)
    unknown = sorted(set(names) - set(regions.SET_NAMES))
    if unknown:
        print(f"regions.py: --sets: unknown {unknown} (known: {', '.join(regions.SET_NAMES)})", file=sys.stderr)
        return 2
    if a.hold <= 0 or a.jobs < 1:
        print("regions.py: --hold must be > 0 and --jobs >= 1", file=sys.stderr)
        return 2
    try:
        limits = regions.command_limits(ROOT, a.robot)
        steps = {x: getattr(a, f"step_{x}") for x in regions.AXES}
        extent = {x: getattr(a, f"max_{x}") for x in regions.AXES}
        grid = regions.Grid(steps, extent)
    except (OSError, KeyError, ValueError) as e:
        print(f"regions.py: {e}", file=sys.stderr)
        return 2
    for x, cap in (("vx", limits[2]), ("vy", limits[2]), ("yaw_rate", limits[3])):
        if extent[x] > cap + 1e-9:
            print(f"regions.py: note: --max-{x} {extent[x]:g} is beyond the controller's command clamp {cap:g}: "
                  "those cells run at the clamp", file=sys.stderr)
    by_name = {regions.plane_name(p): p for p in regions.PLANES}
    planes = a.planes.split(",") if a.planes else list(by_name)
    if set(planes) - set(by_name):
        print(f"regions.py: --planes: unknown {sorted(set(planes) - set(by_name))} (known: {', '.join(by_name)})",
              file=sys.stderr)
        return 2
    opts = dict(d, seeds=a.seeds, hold_s=a.hold)
    sets = [(n, h) for n, h in regions.SETS if n in names]
    sw = regions.Sweep(a.robot, grid, sets, opts, limits, full=a.full, planes=[by_name[p] for p in planes])
    out = a.out or os.path.join(a.build, "regions", a.robot)
    store_dir = os.path.join(out, "runs")
    os.makedirs(store_dir, exist_ok=True)
    t0 = time.time()
    failed = 0
    recheck = {}
    if a.report_only:
        regions.stored(sw, store_dir)
        results = _stored_by_args(store_dir)
        if a.recheck_seed:
            recheck = regions.recheck_summary(regions.recheck_jobs(sw, a.recheck_seed), results, a.recheck_seed)
    else:
        client = sweep.connect(a.scheduler, a.jobs)
        try:
            tot = regions.execute(sw, store_dir, binary, ROOT, client, progress=not a.quiet,
                                  on_ring=lambda r: _progress(sw, r, a.quiet))
            failed = tot["failed"]
            if a.recheck_seed:
                jobs = regions.recheck_jobs(sw, a.recheck_seed)
                if jobs:
                    s = sweep.run_sweep([j[2] for j in jobs], store_dir, binary, client, root=ROOT,
                                        progress=not a.quiet)
                    failed += s["failed"]
                recheck = regions.recheck_summary(jobs, _stored_by_args(store_dir), a.recheck_seed)
        except (sweep.ClusterError, sweep.StoreBusyError, OSError) as e:
            print(f"regions.py: {e}", file=sys.stderr)
            return 1
        finally:
            sweep.close_client(client)
    doc = regions.summarize(sw)
    doc["recheck"] = recheck
    commit, dirty = sweep.git_commit(ROOT)
    info = {"runs": sum(1 for v in sw.outcome.values() if v is not None), "host": socket.gethostname(),
            "wall_s": time.time() - t0, "commit": commit + ("+dirty" if dirty else "")}
    info_path = os.path.join(out, "report_info.json")
    if a.report_only and os.path.exists(info_path):
        with open(info_path) as f:
            info = dict(json.load(f), **{"runs": info["runs"]})
    else:
        sweep.write_json(info_path, info)
    doc["info"] = info
    sweep.write_json(os.path.join(out, "regions.json"), doc)
    regions.plot_maps(doc, os.path.join(out, "regions.png"))
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write(regions.report_md(doc, info) + "\n![maps](regions.png)\n")
    if a.publish:
        os.makedirs(os.path.join(a.publish, "regions"), exist_ok=True)
        os.makedirs(os.path.join(a.publish, "plots", "regions"), exist_ok=True)
        shutil.copy(os.path.join(out, "regions.json"), os.path.join(a.publish, "regions", f"{a.robot}.json"))
        shutil.copy(os.path.join(out, "regions.png"), os.path.join(a.publish, "plots", "regions", f"{a.robot}.png"))
    print(regions.report_md(doc, info))
    print(f"report: {os.path.join(out, 'report.md')}")
    if failed:
        print(f"regions.py: {failed} runs failed (see {os.path.join(store_dir, 'results.csv')})", file=sys.stderr)
        return 1
    return 0


def _stored_by_args(store_dir):
    """args tuple -> outcome (regions.fell_of) of the newest finished record."""
    return {k: regions.fell_of(r.get("metrics")) for k, r in sweep.newest_by_args(store_dir).items()}


def _progress(sw, r, quiet):
    if quiet:
        return
    parts = []
    for name, _ in sw.sets:
        n = sum(1 for p in sw.planes for c in sw.grid.cells(p)
                if regions.ring(c) <= r and sw.viable(name, sw.grid.command(p, c)))
        parts.append(f"{name} {n}")
    print(f"regions: ring {r} of {sw.max_ring()} done; viable cells so far: {', '.join(parts)}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(main())
