"""The whole extraction: exploration and validation runs on the sweep engine (resumable), V from their plan
traces, the fits of every pair, candidates, validation, report.  scripts/extract.py is its command line."""
import hashlib
import json
import os
import pickle
import sys
import time

from .. import sweep
from . import analysis, patterns, report, thesis, variables as V

START_S = 1.5
# The solves' latency from a model of their iterations instead of the measured CPU time: the exploration then
# does not depend on the load of the (shared) machine, and a rerun reproduces it (cheetah-run --help).
SOLVE_MODEL = "1.5:0.7"
CACHE_VERSION = 1


def plan_runs(robot, out_dir, groups=None, hold_s=4.0, scale=1.0, seed=1, plan=None, heuristics_file=None):
    """[{group, kind, args, plan_trace, pattern, duration}] for the exploration and validation runs;
    heuristics_file: cheetah-run --heuristics-file (the loop's "explore again" with an embedded file; the sweep
    engine keys a run by the file's contents too)."""
    plan = plan or patterns.exploration_plan(robot, hold_s, seed, scale)
    runs = []
    for g, p in plan.items():
        if groups and g not in groups:
            continue
        for kind in ("explore", "validate"):
            holds = p[kind]
            trace = os.path.join(out_dir, "traces", f"{g}.{kind}.plans.jsonl")
            dur = START_S + p["duration"] + 0.25
            args = ["--robot", robot, "--gait", "trot", "--start", f"{START_S:g}", "--duration", f"{dur:g}",
                    "--timeline", patterns.timeline_arg(holds), "--rpc-solve-model", SOLVE_MODEL,
                    "--seed", str(seed), "--plan-trace", trace]
            if heuristics_file:
                args += ["--heuristics-file", os.path.abspath(heuristics_file)]
            runs.append({"group": g, "kind": kind, "args": args, "plan_trace": trace, "duration": p["duration"],
                         "pattern": ("staircase" if kind == "explore" else "randomized holds") +
                         f" of {', '.join(p['varied'])}"})
    return runs


def run_explorations(runs, out_dir, binary, root, jobs=1, scheduler=None, progress=True, log=None):
    """Runs the jobs on the sweep engine into out_dir/runs (keyed by arguments and build: a rerun runs only what
    is missing).  A run stored as done whose trace file is gone is run again.  Sets each run's "metrics" and
    "error"; returns the engine's summary."""
    store_dir = os.path.join(out_dir, "runs")
    store = sweep.ResultStore(store_dir)
    version = sweep.build_version(binary, root)
    for r in runs:
        os.makedirs(os.path.dirname(r["plan_trace"]), exist_ok=True)
        r["key"] = sweep.job_key(r["args"], version, root)
        rec = store.load(r["key"])
        if rec and rec.get("status") == "done" and not os.path.exists(r["plan_trace"]):
            os.remove(store.path(r["key"]))
    timeout = max(120 + 3 * (r["duration"] + START_S) for r in runs)
    client = sweep.connect(scheduler, jobs, log)
    try:
        summary = sweep.run_sweep([r["args"] for r in runs], store_dir, binary, client, root=root, timeout=timeout,
                                  progress=progress, **({"log": log} if log else {}))
    finally:
        sweep.close_client(client)
    for r in runs:
        rec = store.load(r["key"]) or {}
        r["metrics"] = rec.get("metrics") if rec.get("status") == "done" else None
        r["error"] = rec.get("error")
        r["version"], r["finished_utc"] = rec.get("version"), rec.get("finished_utc")
    return summary


def stored_metrics(runs, store_dir):
    """--report-only: each run's metrics from the store, from the newest finished record with the same
    arguments whatever build it was run with (the traces beside it are that run's)."""
    by_args = sweep.newest_by_args(store_dir)
    for r in runs:
        rec = by_args.get(tuple(sweep.job_args(r["args"])), {})
        r["metrics"] = rec.get("metrics")
        r["version"], r["finished_utc"] = rec.get("version"), rec.get("finished_utc")


def _file_sha(path):
    return sweep.file_sha256(path) if os.path.exists(path) else "missing"


def load_group(runs, group, settle_s):
    """(s_explore, s_validate, run info) of a group, steady-state samples only; a run that fell is cut 1 s
    before the fall."""
    out, info = {}, {}
    for r in runs:
        if r["group"] != group:
            continue
        if not os.path.exists(r["plan_trace"]):
            raise FileNotFoundError(f"{r['plan_trace']}: no plan trace ({r.get('error') or 'the run did not finish'})")
        s = V.samples_from_plans(V.read_plan_trace(r["plan_trace"]), START_S, settle_s, r["plan_trace"])
        m = r.get("metrics") or {}
        fell = bool(m.get("fell"))
        if fell and m.get("time_to_fall_s", -1) > 0:
            s = s.subset(s["t"] < m["time_to_fall_s"] - START_S - 1.0)
        steady = s.steady_only()
        out[r["kind"]] = steady
        info[r["kind"]] = {"pattern": r["pattern"], "duration": r["duration"], "solves": len(s),
                           "steady": len(steady), "fell": f"yes, at {m['time_to_fall_s']:.1f} s" if fell else "no"}
    return out["explore"], out["validate"], info


def analyse_group(s_ex, s_val, names=None, opts=None, sines=True, procs=1, progress=None, fit=None):
    """Fits, residual second pass, candidates and their validation of one group.  fit(s, names, dependents,
    tag) fits pairs (default analysis.fit_all; the pipeline's caches them)."""
    o = dict(analysis.DEFAULTS, **(opts or {}))
    fit = fit or (lambda s, n, deps, tag: analysis.fit_all(s, n, deps, sines, o["bins"], procs, progress))
    names = analysis.varying(s_ex, names or s_ex.names())
    fits = fit(s_ex, names, None, "all")
    cands = analysis.candidates(fits, o["tau_candidate"], o["margin"])
    resid = analysis.residual_variables(s_ex, fits, cands, [t for t in analysis.RESIDUAL_TARGETS if t in names])
    if resid:
        analysis.add_residuals(s_ex, resid)
        analysis.add_residuals(s_val, resid)
        tag = hashlib.sha256(json.dumps({k: [v[0], v[1], v[2]["params"], v[2]["domain"]] for k, v in resid.items()},
                                        sort_keys=True).encode()).hexdigest()[:12]
        fits_r = fit(s_ex, names, list(resid), "resid-" + tag)
        fits = {**fits, **fits_r}
        cands += analysis.candidates(fits_r, o["tau_candidate"], o["margin"])
    analysis.validate(cands, fits, s_val, o)
    return {"fits": fits, "candidates": cands, "names": names, "resid_models": resid}


def _cache_key(runs, group, names, sines, settle_s, bins, tag):
    """The fits depend on the traces, the variables fitted, the fitting code and these options only (the
    candidates and verdicts are recomputed every time)."""
    here = os.path.dirname(os.path.abspath(__file__))
    code = [sweep.file_sha256(os.path.join(here, f)) for f in ("fitting.py", "variables.py")]
    doc = {"v": CACHE_VERSION, "traces": [_file_sha(r["plan_trace"]) for r in runs if r["group"] == group],
           "names": names, "sines": sines, "settle": settle_s, "bins": bins, "code": code, "tag": tag}
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:20]


def _cached_fitter(cache_dir, runs, group, sines, settle_s, bins, procs, progress):
    def fit(s, names, deps, tag):
        key = _cache_key(runs, group, names, sines, settle_s, bins, [tag, deps])
        path = os.path.join(cache_dir, f"{group}.{tag.split('-')[0]}.{key}.pkl")
        if os.path.exists(path):
            try:
                with open(path, "rb") as f:
                    return pickle.load(f)
            except (OSError, pickle.UnpicklingError, EOFError):
                pass
        bar = _bar(progress, f"fit {group}" + ("" if tag == "all" else " (residuals)"))
        fits = analysis.fit_all(s, names, deps, sines, bins, procs, bar)
        bar(None, None)
        with open(path + ".tmp", "wb") as f:
            pickle.dump(fits, f)
        os.replace(path + ".tmp", path)
        return fits
    return fit


def extract(robot, out_dir, binary, root, groups=None, names=None, hold_s=4.0, scale=1.0, seed=1, settle_s=1.0,
            jobs=1, scheduler=None, procs=1, sines=True, opts=None, run=True, progress=True, plan=None,
            heuristics_file=None):
    """Everything; returns {"results", "rows", "summary", "info", "runs"}.  Fits are cached in out_dir/fits by the traces'
    contents and the options, so a report can be redrawn without fitting again."""
    o = dict(analysis.DEFAULTS, **(opts or {}))
    os.makedirs(out_dir, exist_ok=True)
    runs = plan_runs(robot, out_dir, groups, hold_s, scale, seed, plan, heuristics_file)
    t0 = time.monotonic()
    summary = None
    if run:
        summary = run_explorations(runs, out_dir, binary, root, jobs, scheduler, progress)
    else:
        stored_metrics(runs, os.path.join(out_dir, "runs"))
    sim_wall = time.monotonic() - t0
    results = {}
    cache_dir = os.path.join(out_dir, "fits")
    os.makedirs(cache_dir, exist_ok=True)
    t1 = time.monotonic()
    for g in dict.fromkeys(r["group"] for r in runs):
        s_ex, s_val, info = load_group(runs, g, settle_s)
        fitter = _cached_fitter(cache_dir, runs, g, sines, settle_s, o["bins"], procs, progress)
        res = analyse_group(s_ex, s_val, names, o, sines, procs, fit=fitter)
        res.update(s_ex=s_ex, s_val=s_val, runs=info)
        results[g] = res
    fit_wall = time.monotonic() - t1
    rows = thesis.check(results, o)
    period = _period(runs)
    lines = [f"robot `{robot}`, trot (T_P = {period:g} s), `cheetah-run --rpc-solve-model {SOLVE_MODEL}` "
             f"(solve latency from the iteration count), seed {seed}" +
             (f", heuristics `--heuristics-file {heuristics_file}`" if heuristics_file else
              ", the controller file's heuristics"),
             f"holds {hold_s * scale:g} s (staircase steps; the randomized holds last 0.5-1.5 times that), "
             f"steady state from {settle_s:g} s after every command change",
             f"groups: {', '.join(results)}; {sum(len(r['fits']) for r in results.values())} pairs fitted "
             f"({'polynomials D 0-9 and 1-8 sines' if sines else 'polynomials D 0-9 only'})",
             f"wall time: runs {sim_wall:.0f} s" + (f" ({summary['executed']} run, {summary['skipped']} from the "
                                                    f"store)" if summary else " (from the store)") +
             f", fitting {fit_wall:.0f} s"]
    periodic = [{"group": g, "dependent": d, "level": lv,
                 "result": thesis.periodic_by_level(results[g]["s_ex"], results[g]["s_val"], d, "phase", lv)}
                for g, d, lv in thesis.PERIODIC if g in results and d in results[g]["s_ex"].cols]
    means = [dict(r, group=g) for g, d, i, deg in thesis.HOLD_MEANS if g in results
             for r in [thesis.hold_mean_check(results[g]["s_ex"], results[g]["s_val"], d, i, deg)] if r]
    info = {"robot": robot, "lines": lines, "options": o, "period_s": period, "periodic": periodic,
            "hold_means": means, "embedded_turning": thesis.embedded_turning_check(results)}
    report.draw(out_dir, results, rows, o["margin"])
    for m in means:
        report.hold_mean_plot(m, os.path.join(out_dir, "png", f"holdmeans_{m['dependent']}_{m['independent']}.png"))
    for p in periodic:
        report.periodic_plot(p, results[p["group"]]["s_ex"],
                             os.path.join(out_dir, "png", f"periodic_{p['group']}_{p['dependent']}.png"))
    report.write_report(out_dir, results, rows, info)
    return {"results": results, "rows": rows, "summary": summary, "info": info, "runs": runs}


def _period(runs):
    for r in runs:
        if os.path.exists(r["plan_trace"]):
            with open(r["plan_trace"]) as f:
                for line in f:
                    try:
                        p = json.loads(line).get("period", 0)
                    except ValueError:
                        break
                    if p:
                        return p
    return 0.0


def _bar(enabled, desc):
    if not enabled:
        return lambda done, total: None
    from tqdm import tqdm
    state = {}

    def cb(done, total):
        if done is None:
            if "bar" in state:
                state["bar"].close()
            return
        if "bar" not in state:
            state["bar"] = tqdm(total=total, unit="pair", desc=desc, file=sys.stderr, smoothing=0.05)
        state["bar"].n = done
        state["bar"].refresh()
    return cb
