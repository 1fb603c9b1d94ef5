"""The relations of thesis Table 4.1 (and the two warnings of 4.5) as pairs of V, with the thesis' numbers, and
their check on an extraction: each in the thesis' own model form, fitted on the exploration and evaluated on
the validation, beside what the automatic selection chose for the pair."""
import math

import numpy as np

from . import analysis, fitting

# name, group, dependent(s), independent, model form (family, degree), thesis R^2 / parameters.
RELATIONS = [
    {"key": "roll_vy", "title": "Orientation compensation: roll(vy) (4.11)", "group": "lateral",
     "dependent": ["roll"], "independent": "vy", "form": ("poly", 1),
     "thesis": "R^2 = 0.9827, roll = -0.339 vy + 0.00027 (Cheetah 3)", "thesis_r2": 0.9827},
    {"key": "pitch_vx", "title": "Orientation compensation: pitch(vx) (4.12)", "group": "forward",
     "dependent": ["pitch"], "independent": "vx", "form": ("poly", 1),
     "thesis": "R^2 = 0.9533, pitch = 0.073 vx - 0.0475 (Cheetah 3)", "thesis_r2": 0.9533},
    {"key": "pitch_phase", "title": "Periodic orientation: pitch(Phi) (4.13)", "group": "turning",
     "dependent": ["pitch", "pitch|wz"], "independent": "phase", "form": ("sines", 1),
     "thesis": "R^2 = 0.835, pitch = 0.023 sin(12.553 Phi + 2.999), c ~ 2 pi 2 = 12.566", "thesis_r2": 0.835},
    {"key": "pitch_phase_fwd", "title": "Periodic orientation after the velocity term: (pitch - H(vx))(Phi)",
     "group": "forward", "dependent": ["pitch|vx"], "independent": "phase", "form": ("sines", 1),
     "thesis": "found after embedding (4.12): R^2 = 0.835", "thesis_r2": 0.835},
    {"key": "step_x_vx", "title": "Translational stepping: r_x(vx) (4.21)", "group": "forward",
     "dependent": ["r_FR_x", "r_FL_x", "r_BR_x", "r_BL_x"], "independent": "vx", "form": ("poly", 1),
     "thesis": "linear, 'highly correlated' (no R^2 given)", "thesis_r2": None},
    {"key": "step_y_vy", "title": "Translational stepping: r_y(vy) (4.22)", "group": "lateral",
     "dependent": ["r_FR_y", "r_FL_y", "r_BR_y", "r_BL_y"], "independent": "vy", "form": ("poly", 1),
     "thesis": "linear, 'highly correlated' (no R^2 given)", "thesis_r2": None},
    {"key": "turn_x", "title": "In-place turning: r_x(yaw rate) (4.24)", "group": "turning",
     "dependent": ["r_FR_x", "r_FL_x", "r_BR_x", "r_BL_x"], "independent": "wz", "form": ("poly", 1),
     "thesis": "linear (no R^2 given)", "thesis_r2": None},
    {"key": "turn_y", "title": "In-place turning: r_y(yaw rate) (4.25)", "group": "turning",
     "dependent": ["r_FR_y", "r_FL_y", "r_BR_y", "r_BL_y"], "independent": "wz", "form": ("poly", 1),
     "thesis": "linear (no R^2 given)", "thesis_r2": None},
    {"key": "hs_turn_y", "title": "High-speed turning: r_y((pdot x Thetadot)_y) (4.29)", "group": "combined",
     "dependent": ["r_FR_y", "r_FL_y", "r_BR_y", "r_BL_y"], "independent": "cross_y", "form": ("poly", 1),
     "thesis": "linear, a1 = p_z / |g| (4.31) (no R^2 given)", "thesis_r2": None},
    {"key": "hs_turn_x", "title": "High-speed turning: r_x((pdot x Thetadot)_x) (4.28)", "group": "combined",
     "dependent": ["r_FR_x", "r_FL_x", "r_BR_x", "r_BL_x"], "independent": "cross_x", "form": ("poly", 1),
     "thesis": "linear (no R^2 given)", "thesis_r2": None},
    {"key": "height_vx", "title": "Height compensation: z(vx) (Table 4.1)", "group": "forward",
     "dependent": ["pz"], "independent": "vx", "form": ("poly", 2),
     "thesis": "quadratic (no R^2 given)", "thesis_r2": None},
    {"key": "overfit", "title": "Overfitting (Fig. 4-16): pitch(vx), degree 9", "group": "forward",
     "dependent": ["pitch"], "independent": "vx", "form": ("poly", 9),
     "thesis": "R^2 = 0.941 (linear 0.953); 'dramatically decreased' on validation", "thesis_r2": 0.941},
    {"key": "false_dep", "title": "False dependency (Fig. 4-17): vx(t), 8 sines", "group": "forward",
     "dependent": ["vx"], "independent": "t", "form": ("sines", 8),
     "thesis": "R^2 = 0.99 under the staircase; no correlation on validation", "thesis_r2": 0.99},
]


def _form_model(fits, dep, ind, form):
    fam, deg = form
    return next((m for m in fits.get((dep, ind), []) if m["model"] == fam and m["degree"] == deg), None)


def check(results, opts=None):
    """Rows for the report: per relation and dependent, the thesis-form model's R^2 on the exploration and the
    validation, its formula, and the automatic selection's model and verdict for the pair.
    `results`: {group: {"fits", "candidates", "s_val"}}."""
    rows = []
    for rel in RELATIONS:
        g = results.get(rel["group"])
        if g is None:
            continue
        for dep in rel["dependent"]:
            m = _form_model(g["fits"], dep, rel["independent"], rel["form"])
            if m is None:
                continue
            c = {"dependent": dep, "independent": rel["independent"], "role": "thesis-form", "fit": m, "note": ""}
            analysis.validate([c], g["fits"], g["s_val"], opts)
            tau = dict(analysis.DEFAULTS, **(opts or {}))["tau_candidate"]
            if not m["r2"] >= tau and c.get("verdict") != "untested":
                c["verdict"] = f"not a candidate (R² < {tau:g})"
            sel = next((x for x in g["candidates"] if x["dependent"] == dep and x["independent"] == rel["independent"]
                        and x["role"] == "selected"), None)
            chosen, _ = fitting.select(g["fits"].get((dep, rel["independent"]), []), (opts or {}).get("margin", 0.02))
            rows.append({"key": rel["key"], "title": rel["title"], "group": rel["group"], "dependent": dep,
                         "independent": rel["independent"], "form": rel["form"], "fit": m,
                         "formula": fitting.describe(m, rel["independent"]),
                         "r2_explore": m["r2"], "r2_validate": c.get("r2_validate", math.nan),
                         "r2_refit": c.get("r2_refit", math.nan), "verdict": c.get("verdict"),
                         "selected": (chosen["model"], chosen["degree"], chosen["r2"]) if chosen else None,
                         "selected_verdict": sel["verdict"] if sel else "not a candidate",
                         "thesis": rel["thesis"], "thesis_r2": rel["thesis_r2"]})
    return rows


def sine_frequency_note(row, period_s):
    """For a periodic row: c against two cycles per gait cycle (4 pi in Phi, 2 pi 2 / T_P per second)."""
    if row["form"][0] != "sines" or row["independent"] != "phase":
        return ""
    c = row["fit"]["params"]["c"][0]
    return (f"c = {c:.3f} (2 pi 2 = {4 * np.pi:.3f}; in time units c / T_P = {c / period_s:.1f} rad/s against "
            f"2 pi 2 / T_P = {4 * np.pi / period_s:.1f})") if period_s else f"c = {c:.3f}"


# The periodic orientation checked speed by speed: (group, dependent, the command whose levels split the data).
PERIODIC = [("forward", "pitch", "vx_d"), ("lateral", "roll", "vy_d"), ("lateral", "pitch", "vy_d")]


def periodic_by_level(s_ex, s_val, dep="pitch", ind="phase", level="vx_d", min_samples=100):
    """The periodic orientation (4.13) hold by hold: the thesis' pitch(Phi) is a steady-trot relation, and here
    its phase d (and amplitude b) change with the speed, so pooled over a staircase it averages out.  For every
    command level of the exploration: one sine fitted to the dependent minus its mean at that level (the
    velocity term of 4.14 taken out), its b, c, d and R^2; for every hold of the validation the model of the
    exploration's nearest level evaluated there (R^2) -- the validation of the per-speed heuristic."""
    out = {"levels": [], "validate": []}
    models = {}
    for lv in np.unique(s_ex[level][np.isfinite(s_ex[level])]):
        m = (s_ex[level] == lv) & np.isfinite(s_ex[dep]) & np.isfinite(s_ex[ind])
        if m.sum() < min_samples:
            continue
        x, y = s_ex[ind][m], s_ex[dep][m] - np.mean(s_ex[dep][m])
        w = np.ones_like(x)
        fit = fitting.fit_sines(x, y, w, terms=[1])[0]
        r2 = fitting.weighted_r2(y, fitting.evaluate(fit, x), w)
        models[float(lv)] = fit
        p = fit["params"]
        out["levels"].append({"level": float(lv), "n": int(m.sum()), "b": p["b"][0], "c": p["c"][0], "d": p["d"][0],
                              "r2": r2})
    if not models:
        return out
    keys = np.array(sorted(models))
    for h in np.unique(s_val.hold):
        m = (s_val.hold == h) & np.isfinite(s_val[dep]) & np.isfinite(s_val[ind])
        if m.sum() < min_samples:
            continue
        lv = float(s_val[level][m][0])
        near = float(keys[np.argmin(np.abs(keys - lv))])
        x, y = s_val[ind][m], s_val[dep][m] - np.mean(s_val[dep][m])
        r2 = fitting.weighted_r2(y, fitting.evaluate(models[near], x), np.ones_like(x))
        out["validate"].append({"level": lv, "nearest": near, "n": int(m.sum()), "r2": r2})
    return out


# Steady-state relations on hold means: (group, dependent, independent, degree).
HOLD_MEANS = [("lateral", "roll", "vy", 1), ("forward", "pitch", "vx", 1), ("forward", "pz", "vx", 2)]


def hold_means(s, dep, ind, min_samples=50):
    """(x, y) the mean of ind and dep over every steady hold (one point per command hold)."""
    xs, ys = [], []
    for h in np.unique(s.hold):
        m = (s.hold == h) & np.isfinite(s[dep]) & np.isfinite(s[ind])
        if m.sum() >= min_samples:
            xs.append(np.mean(s[ind][m]))
            ys.append(np.mean(s[dep][m]))
    return np.array(xs), np.array(ys)


def hold_mean_check(s_ex, s_val, dep, ind, degree):
    """The steady-state relation of the hold means: a polynomial fitted to the exploration's hold means, its R^2
    there and on the validation's hold means (inside the explored range).  The trot's periodic roll and pitch
    are far larger than their speed-dependent offsets here, so the per-solve R^2 measures the oscillation; the
    hold means measure the offset the orientation heuristics (4.11)-(4.12) describe."""
    x, y = hold_means(s_ex, dep, ind)
    xv, yv = hold_means(s_val, dep, ind)
    if x.size < degree + 3:
        return None
    m = fitting.fit_polys(x, y, np.ones_like(x), degrees=[degree])[0]
    if m is None:
        return None
    inside = (xv >= m["domain"][0]) & (xv <= m["domain"][1])
    r2v = fitting.weighted_r2(yv[inside], fitting.evaluate(m, xv[inside]), np.ones(inside.sum())) \
        if inside.sum() >= 3 else float("nan")
    return {"dependent": dep, "independent": ind, "fit": m, "n": int(x.size), "n_validate": int(inside.sum()),
            "r2_explore": fitting.weighted_r2(y, fitting.evaluate(m, x), np.ones_like(x)), "r2_validate": r2v,
            "formula": fitting.describe(m, ind), "x": x, "y": y, "xv": xv, "yv": yv}


def embedded_turning_check(results, legs=("FR", "FL", "BR", "BL")):
    """High-speed turning (4.28)-(4.30) as the thesis found it: after the translational stepping and in-place
    turning heuristics were in place.  Per leg, the footstep minus those two relations (their linear fits from
    the forward, lateral and turning explorations) is fitted linearly against the turning product on the
    combined exploration and evaluated on the combined validation."""
    need = ("forward", "lateral", "turning", "combined")
    if not all(g in results for g in need):
        return []
    out = []

    def slope(g, dep, ind):
        m = next((m for m in results[g]["fits"].get((dep, ind), []) if m["model"] == "poly" and m["degree"] == 1),
                 None)
        return m["params"]["a"][1] if m else 0.0
    for leg in legs:
        for comp, trans, cross in (("y", "vy", "cross_y"), ("x", "vx", "cross_x")):
            dep = f"r_{leg}_{comp}"
            a_t = slope("forward" if comp == "x" else "lateral", dep, trans)
            a_w = slope("turning", dep, "wz")
            row = {"dependent": dep, "independent": cross, "a_trans": a_t, "a_turn": a_w}
            for kind, s in (("explore", results["combined"]["s_ex"]), ("validate", results["combined"]["s_val"])):
                r = s[dep] - a_t * s[trans] - a_w * s["wz"]
                x = s[cross]
                ok = np.isfinite(r) & np.isfinite(x)
                row[kind] = (x[ok], r[ok])
            x, y = row["explore"]
            w = fitting.range_weights(x)
            m = fitting.fit_polys(x, y, w, degrees=[1])[0]
            xv, yv = row["validate"]
            inside = (xv >= m["domain"][0]) & (xv <= m["domain"][1])
            wv = fitting.range_weights(xv[inside])
            row.update(fit=m, r2_explore=fitting.weighted_r2(y, fitting.evaluate(m, x), w),
                       r2_validate=fitting.weighted_r2(yv[inside], fitting.evaluate(m, xv[inside]), wv),
                       formula=fitting.describe(m, cross))
            out.append(row)
    return out
