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
