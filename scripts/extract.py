#!/usr/bin/env python3
"""Heuristic extraction (thesis chapter 4): exploration and validation runs of cheetah-run on the sweep engine,
fits of every pair of the variable set V, candidates, validation, report (python/cheetahrpc/extraction,
docs/extraction.md).

  extract.py [--robot NAME] [--build DIR] [--out DIR] [--groups forward,lateral,...] [--vars a,b,...]
             [--hold S] [--scale K] [--jobs N | --scheduler tcp://HOST:PORT] [--procs N] [--no-sines]
             [--report-only] [--write-heuristics FILE [--base-heuristics FILE]] [--heuristics-file FILE]

Writes OUT (default BUILD/extract/ROBOT): report.md, candidates.json, png/, traces/ (the plan traces), runs/ (the
sweep engine's store: a rerun runs only the missing runs), fits/ (fits cached by the traces' contents and the
options: a rerun with the same traces only redraws).

The loop of thesis Fig. 4-2 (docs/extraction.md, "The loop"):
  --write-heuristics FILE  after the report, write the fitted relations whose verdict is `accept` as the
                           parameters of a heuristics file (the others keep the base file's values), with a
                           comment per parameter and a provenance block (python/cheetahrpc/extraction/embed.py);
  --heuristics-file FILE   run the explorations with FILE embedded (cheetah-run --heuristics-file): explore
                           again; OUT defaults to BUILD/extract/ROBOT.<FILE's name without .yaml>.

Exit status: 0 when the report was written, 1 when a run
or the fitting failed, 2 on bad usage or a missing binary.
"""
import argparse
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "python"))
from cheetahrpc import sweep  # noqa: E402
from cheetahrpc.extraction import analysis, embed, pipeline, patterns, report, variables  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--robot", default="mini_cheetah", help="config/robots/NAME.yaml (default mini_cheetah)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="build folder (default: build)")
    ap.add_argument("--out", help="output folder (default: BUILD/extract/ROBOT)")
    ap.add_argument("--groups", help="comma-separated groups to run (default: forward,lateral,turning,combined)")
    ap.add_argument("--vars", help="comma-separated variables of V to fit (default: all of them)")
    ap.add_argument("--hold", type=float, default=4.0, help="staircase hold time [s] (default 4)")
    ap.add_argument("--scale", type=float, default=1.0, help="multiplies the hold times (a short smoke run: 0.3)")
    ap.add_argument("--settle", type=float, default=1.0, help="steady state from S after a command change (1 s)")
    ap.add_argument("--seed", type=int, default=1, help="cheetah-run --seed and the randomized holds' seed")
    ap.add_argument("--jobs", type=int, default=1, help="runs side by side on a local cluster (default 1)")
    ap.add_argument("--scheduler", help="a Dask scheduler's address, tcp://HOST:PORT (default: a local cluster)")
    ap.add_argument("--procs", type=int, default=1, help="processes fitting pairs side by side (default 1)")
    ap.add_argument("--no-sines", action="store_true", help="polynomials only (4.8), no sums of sines (4.9)")
    ap.add_argument("--report-only", action="store_true", help="run nothing: report from the stored traces")
    ap.add_argument("--publish", metavar="DOCS", help="also write DOCS/extraction/ROBOT.json (the candidates, "
                    "their R² and verdicts)")
    ap.add_argument("--quiet", action="store_true", help="no progress bars")
    ap.add_argument("--write-heuristics", metavar="FILE",
                    help="write the accepted relations as a heuristics file (embed.py; the loop of Fig. 4-2)")
    ap.add_argument("--base-heuristics", metavar="FILE",
                    help="the file whose values the unaccepted parameters keep (default: --heuristics-file, "
                         "else config/heuristics/ROBOT.yaml)")
    ap.add_argument("--heuristics-file", metavar="FILE",
                    help="run the explorations with this heuristics file (cheetah-run --heuristics-file)")
    for k, v in analysis.DEFAULTS.items():
        ap.add_argument("--" + k.replace("_", "-"), type=type(v), default=v, help=f"(default {v})")
    a = ap.parse_args(argv)
    binary = os.path.join(a.build, "bin", "cheetah-run")
    if not os.path.isfile(binary):
        print(f"extract.py: no {binary} (build it first: make -j2 all)", file=sys.stderr)
        return 2
    groups = a.groups.split(",") if a.groups else None
    known = set(patterns.exploration_plan(a.robot))
    if groups and not set(groups) <= known:
        print(f"extract.py: --groups: unknown {sorted(set(groups) - known)} (known: {sorted(known)})", file=sys.stderr)
        return 2
    names = a.vars.split(",") if a.vars else None
    if names and not set(names) <= set(variables.NAMES):
        print(f"extract.py: --vars: unknown {sorted(set(names) - set(variables.NAMES))}", file=sys.stderr)
        return 2
    for flag, path in (("--heuristics-file", a.heuristics_file), ("--base-heuristics", a.base_heuristics)):
        if path and not (path.endswith(".yaml") and os.path.isfile(path)):
            print(f"extract.py: {flag}: {path}: no such .yaml file", file=sys.stderr)
            return 2
    if a.write_heuristics and not a.write_heuristics.endswith(".yaml"):
        print("extract.py: --write-heuristics: the file name must end in .yaml", file=sys.stderr)
        return 2
    stem = os.path.basename(a.heuristics_file)[:-5] if a.heuristics_file else ""
    out = a.out or os.path.join(a.build, "extract", a.robot + (f".{stem}" if stem else ""))
    opts = {k: getattr(a, k) for k in analysis.DEFAULTS}
    try:
        res = pipeline.extract(a.robot, out, binary, ROOT, groups, names, a.hold, a.scale, a.seed, a.settle, a.jobs,
                               a.scheduler, analysis.n_procs(a.procs), not a.no_sines, opts, not a.report_only,
                               not a.quiet, heuristics_file=a.heuristics_file)
    except (FileNotFoundError, ValueError, KeyError) as e:
        print(f"extract.py: {e}", file=sys.stderr)
        return 1
    s = res["summary"]
    if s and s["failed"]:
        print(f"extract.py: {s['failed']} runs failed (see {os.path.join(out, 'runs', 'results.csv')})",
              file=sys.stderr)
        return 1
    for row in res["rows"]:
        print(f"{row['title']:60s} {row['dependent']:9s} R2 explore {row['r2_explore']:6.3f}  "
              f"validate {row['r2_validate']:6.3f}  {row['verdict']}")
    print(f"report: {os.path.join(out, 'report.md')}")
    if a.publish:
        with open(os.path.join(out, "candidates.json")) as f:
            doc = report.published(json.load(f))
        os.makedirs(os.path.join(a.publish, "extraction"), exist_ok=True)
        dest = os.path.join(a.publish, "extraction", a.robot + ".json")
        sweep.write_json(dest, doc)
        print(f"published: {dest} ({len(doc['candidates'])} candidates)")
    if a.write_heuristics:
        base = a.base_heuristics or a.heuristics_file or os.path.join(ROOT, "config", "heuristics", a.robot + ".yaml")
        record = embed.extraction_record(res, out, a.robot, a.seed, a.hold, a.scale, a.settle, opts,
                                         a.heuristics_file)
        try:
            entries, prov = embed.embed(res, a.write_heuristics, base,
                                        os.path.join(ROOT, "config", "robots", a.robot + ".yaml"), ROOT, record)
        except (OSError, ValueError, KeyError) as e:
            print(f"extract.py: --write-heuristics: {e}", file=sys.stderr)
            return 1
        for name, p in prov["parameters"].items():
            print(f"{name:40s} {p['old']!s:>9} -> {p['new']!s:<9} " +
                  ("replaced" if p["replaced"] else f"kept: {p['why_kept']}"))
        print(f"heuristics: {a.write_heuristics} ({len(prov['replaced'])} of {len(prov['parameters'])} values "
              f"replaced)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
