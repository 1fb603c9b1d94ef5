"""Candidates and their validation (thesis 4.1.2, 4.2, 4.5): every ordered pair (v_i, v_j) of V fitted on the
exploration, the candidates chosen, then judged on a validation exploration with another command pattern.

Verdicts (docs/extraction.md):
  accept            the exploration's model predicts the validation data with R^2 >= tau_validate;
  overfit           a model more complex than linear whose validation R^2 falls by more than `drop` while a
                    simpler model of the same pair, fitted on the same exploration, validates (R^2 >=
                    tau_validate) and better by more than `margin` (Fig. 4-16: degree 9 against linear);
  false-dependency  the relation does not hold under the other pattern: its validation R^2 is below
                    tau_validate and even the same model form re-fitted on the validation data stays below it (the
                    pair only correlated through the exploration's command pattern), or the independent variable
                    is the time t (Fig. 4-17) and the validation R^2 is below tau_validate;
  suspect-time      t as the independent variable and yet validated: time is never a cause (e.g. an integral of a
                    command held for the whole run) -- for the designer to look at;
  not-general       the same form re-fitted on the validation data holds but the exploration's parameters do not;
  untested          too few validation samples inside the exploration's range of v_j.
"""
import concurrent.futures
import os

import numpy as np

from . import fitting, variables as V

DEFAULTS = {"tau_candidate": 0.8, "tau_validate": 0.7, "margin": 0.02, "drop": 0.15, "min_coverage": 0.2,
            "bins": 20}
# Dependents whose residual after their best relation is fitted again (the thesis' second pass: "run again
# after embedding the velocity-based orientation compensation", which found the periodic pitch).
RESIDUAL_TARGETS = ("roll", "pitch", "pz")


def _pair_data(s, dep, ind):
    x, y = s[ind], s[dep]
    ok = np.isfinite(x) & np.isfinite(y)
    return x[ok], y[ok]


def _fit_one(args):
    x, y, bins, sines, seed = args
    w = fitting.range_weights(x, bins)
    return fitting.fit_pair(x, y, w, sines=sines, rng=np.random.default_rng(seed))


def varying(s, names, min_distinct=3):
    """The names whose steady samples vary (at least 3 distinct values: a command held at 0 in this exploration is
    no variable here, a square wave of 3 levels is)."""
    out = []
    for n in names:
        v = s[n][np.isfinite(s[n])]
        if v.size >= 10 and np.unique(np.round(v, 9)).size >= min_distinct and np.ptp(v) > 1e-9:
            out.append(n)
    return out


def fit_all(s, names=None, dependents=None, sines=True, bins=20, procs=1, progress=None):
    """{(dep, ind): [models with r2]} for every ordered pair of `names` (default: every varying variable of V)
    with dep in `dependents` (default: all of them).  progress(done, total) is called as pairs finish."""
    names = varying(s, names or s.names())
    deps = [d for d in (dependents or names) if d in s.cols]
    pairs = [(d, i) for d in deps for i in names if d != i]
    jobs = [(*_pair_data(s, d, i), bins, sines, k) for k, (d, i) in enumerate(pairs)]
    out = {}
    if procs > 1:
        with concurrent.futures.ProcessPoolExecutor(procs) as ex:
            for k, models in enumerate(ex.map(_fit_one, jobs, chunksize=8)):
                out[pairs[k]] = models
                if progress:
                    progress(k + 1, len(pairs))
    else:
        for k, job in enumerate(jobs):
            out[pairs[k]] = _fit_one(job)
            if progress:
                progress(k + 1, len(pairs))
    return out


def r2_matrix(fits, names, which="linear", margin=0.02):
    """R^2 matrix [dependent, independent] (NaN on the diagonal and where nothing was fitted): "linear" the
    degree-1 polynomial (Fig. 4-4), "selected" the simplest model within margin of the best, "best"."""
    M = np.full((len(names), len(names)), np.nan)
    idx = {n: k for k, n in enumerate(names)}
    for (d, i), models in fits.items():
        if d not in idx or i not in idx or not models:
            continue
        if which == "linear":
            m = next((m for m in models if m["model"] == "poly" and m["degree"] == 1), None)
        else:
            chosen, best = fitting.select(models, margin)
            m = chosen if which == "selected" else best
        if m is not None:
            M[idx[d], idx[i]] = m["r2"]
    return M


def note_for(dep, ind):
    """What kind of relation a pair is, for the reader: tracking (a state and its own command), leg-leg (two
    legs' footsteps or forces: the gait's symmetry), time, or '' (a heuristic candidate proper)."""
    base = {"vx_d": "vx", "vy_d": "vy", "wz_d": "wz"}
    if base.get(ind) == dep or base.get(dep) == ind:
        return "tracking"
    if dep[:2] in ("r_", "f_") and ind[:2] in ("r_", "f_"):
        return "leg-leg"
    if V.TIME in (dep, ind):
        return "time"
    return ""


def candidates(fits, tau=0.8, margin=0.02):
    """Candidates: per pair the simplest model within `margin` of its best R^2, when that R^2 >= tau (role
    "selected"); and per model family (polynomial, sines) the family's best model when it is more complex than
    the selected one and correlates at least as well (role "alternative": the high-degree fits an overfit would
    show in, Fig. 4-16)."""
    out = []
    for (d, i), models in fits.items():
        chosen, best = fitting.select(models, margin)
        if chosen is None or not chosen["r2"] >= tau:
            continue
        note = note_for(d, i)
        out.append({"dependent": d, "independent": i, "role": "selected", "fit": chosen, "note": note})
        for fam in ("poly", "sines"):
            fm = [m for m in models if m["model"] == fam and np.isfinite(m["r2"])]
            if not fm:
                continue
            top = max(fm, key=lambda m: m["r2"])
            if top is not chosen and fitting.complexity(top) > fitting.complexity(chosen) and top["r2"] >= chosen["r2"]:
                out.append({"dependent": d, "independent": i, "role": "alternative", "fit": top, "note": note})
    return out


def refit_same_form(model, x, y, w):
    """R^2 of the same model form (family and degree) fitted on other data."""
    if model["model"] == "poly":
        ms = [m for m in fitting.fit_polys(x, y, w, degrees=[model["degree"]]) if m is not None]
    else:
        ms = fitting.fit_sines(x, y, w, terms=[model["degree"]])
    if not ms:
        return float("nan")
    return fitting.weighted_r2(y, fitting.evaluate(ms[-1], x), w)


def validate(cands, fits, s_val, opts=None):
    """Adds to each candidate r2_validate (the exploration's model on the validation samples within its range
    of v_j, range-weighted there), r2_refit (the same form fitted on them), coverage, n_validate and the
    verdict."""
    o = dict(DEFAULTS, **(opts or {}))
    cache = {}
    for c in cands:
        d, i, m = c["dependent"], c["independent"], c["fit"]
        x, y = _pair_data(s_val, d, i) if d in s_val.cols and i in s_val.cols else (np.zeros(0), np.zeros(0))
        lo, hi = m["domain"]
        inside = (x >= lo) & (x <= hi)
        c["coverage"] = float(inside.mean()) if x.size else 0.0
        x, y = x[inside], y[inside]
        c["n_validate"] = int(x.size)
        if x.size < 30 or c["coverage"] < o["min_coverage"] or np.ptp(y) == 0:
            c.update(r2_validate=float("nan"), r2_refit=float("nan"), verdict="untested")
            continue
        w = fitting.range_weights(x, o["bins"])
        c["r2_validate"] = fitting.weighted_r2(y, fitting.evaluate(m, x), w)
        c["r2_refit"] = refit_same_form(m, x, y, w)
        cache[(d, i)] = (x, y, w)
    for c in cands:
        if c.get("verdict") == "untested":
            continue
        c["verdict"] = _verdict(c, fits, cache, o)
    return cands


def _simpler_validates_better(c, fits, cache, o):
    """The best validation R^2 among the pair's exploration models simpler than c's, and that model."""
    x, y, w = cache[(c["dependent"], c["independent"])]
    best, best_m = -np.inf, None
    for m in fits.get((c["dependent"], c["independent"]), []):
        if fitting.complexity(m) >= fitting.complexity(c["fit"]) or m["model"] == "poly" and m["degree"] == 0:
            continue
        r = fitting.weighted_r2(y, fitting.evaluate(m, x), w)
        if r > best:
            best, best_m = r, m
    return best, best_m


def _verdict(c, fits, cache, o):
    r2e, r2v, r2r = c["fit"]["r2"], c["r2_validate"], c["r2_refit"]
    m = c["fit"]
    if c["independent"] == V.TIME:
        return "suspect-time" if r2v >= o["tau_validate"] else "false-dependency"
    more_than_linear = fitting.complexity(m) > (2, 0, 1)
    if more_than_linear and r2e - r2v > o["drop"]:
        simple_r2, simple_m = _simpler_validates_better(c, fits, cache, o)
        if simple_m is not None and simple_r2 >= o["tau_validate"] and simple_r2 > r2v + o["margin"]:
            c["simpler"] = {"model": simple_m["model"], "degree": simple_m["degree"], "r2_explore": simple_m["r2"],
                            "r2_validate": simple_r2}
            return "overfit"
    if r2v >= o["tau_validate"]:
        return "accept"
    if not (r2r >= o["tau_validate"]):
        return "false-dependency"
    return "not-general"


def residual_variables(s, fits, cands, targets=RESIDUAL_TARGETS):
    """{name: (dep, ind, model)} for each target's residual after its strongest selected relation on a
    non-time, non-command, non-leg variable (the thesis' second pass after embedding the first heuristics):
    e.g. "pitch|vx" = pitch - H_pitch(vx)."""
    out = {}
    for d in targets:
        best = None
        for c in cands:
            if c["dependent"] != d or c["role"] != "selected" or c["note"] or c["independent"] in V.COMMANDS:
                continue
            if c["independent"] == "phase" or c["independent"][:2] in ("r_", "f_"):
                continue
            if best is None or c["fit"]["r2"] > best["fit"]["r2"]:
                best = c
        if best is not None:
            out[f"{d}|{best['independent']}"] = (d, best["independent"], best["fit"])
    return out


def add_residuals(s, resid):
    """Adds the residual columns of residual_variables() to a Samples (exploration or validation)."""
    for name, (d, i, m) in resid.items():
        s.cols[name] = s[d] - fitting.evaluate(m, s[i])
        lab_d, unit = V.VARIABLES.get(d, (d, ""))
        V.VARIABLES.setdefault(name, (lab_d + r" $-\,\mathcal{H}$(" + V.VARIABLES[i][0] + ")", unit))
    return s


def n_procs(requested):
    return max(1, min(int(requested or 1), os.cpu_count() or 1))
