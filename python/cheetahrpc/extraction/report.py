"""The extraction's report: R^2 matrices drawn like thesis Figs. 4-3 / 4-4, the relations of Table 4.1 with their
data and models, a markdown report listing every candidate with its R^2 on exploration and validation and its
verdict, and the JSON of the candidates."""
import json
import math
import os

import numpy as np

from . import analysis, fitting, thesis, variables as V

# The truncated set of Figs. 4-3 / 4-4 (17 variables): state, the front-right leg's footstep and force,
# commands, phase, turning product, time.
TRUNCATED = ("pz", "roll", "pitch", "yaw", "vx", "vy", "wz", "r_FR_x", "r_FR_y", "f_FR_x", "f_FR_z",
             "vx_d", "vy_d", "wz_d", "phase", "cross_y", "t")
SCATTER = ("roll", "pitch", "pz", "vx", "vy", "wz", "r_FR_x", "r_FR_y", "phase", "t")
VERDICT_ORDER = ("accept", "overfit", "false-dependency", "suspect-time", "not-general", "untested")



def _subplots(*args, **kwargs):
    """plt.subplots with no layout engine of the rcParams (scripts/experiments.py turns constrained layout on
    for its own figures, in the same process under pytest): these figures call tight_layout themselves, which
    matplotlib refuses on a constrained figure that has a colorbar."""
    kwargs.setdefault("layout", "none")
    return _plt().subplots(*args, **kwargs)


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def short_label(n):
    return V.VARIABLES.get(n, (n, ""))[0]


def heatmap(M, names, path, title, annotate=False):
    plt = _plt()
    n = len(names)
    size = max(6.0, 0.26 * n + 2.5)
    fig, ax = _subplots(figsize=(size + 1.2, size))
    data = np.ma.masked_invalid(np.clip(M, 0.0, 1.0))
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("#dddddd")
    im = ax.imshow(data, cmap=cmap, vmin=0.0, vmax=1.0, interpolation="nearest")
    labels = [short_label(x) for x in names]
    ax.set_xticks(range(n), labels, rotation=90, fontsize=8 if n <= 20 else 7)
    ax.set_yticks(range(n), labels, fontsize=8 if n <= 20 else 7)
    ax.set_xlabel(r"independent variable $v_j$")
    ax.set_ylabel(r"dependent variable $v_i$")
    ax.set_title(title, fontsize=10)
    if annotate:
        for a in range(n):
            for b in range(n):
                if np.isfinite(M[a, b]):
                    v = max(M[a, b], 0.0)
                    ax.text(b, a, f"{v:.2f}".lstrip("0") if v < 1 else "1", ha="center", va="center", fontsize=6,
                            color="black" if v > 0.6 else "white")
    cb = fig.colorbar(im, ax=ax, fraction=0.04, pad=0.02)
    cb.set_label(r"weighted $R^2$ (4.10); grey: $i = j$ or not fitted")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def scatter_matrix(s, names, path, title, max_points=1500):
    """Fig. 4-3: the variables against each other."""
    plt = _plt()
    names = [n for n in names if n in s.cols and np.isfinite(s[n]).any()]
    n = len(names)
    rng = np.random.default_rng(0)
    idx = rng.choice(len(s), min(max_points, len(s)), replace=False) if len(s) else np.zeros(0, int)
    fig, axes = _subplots(n, n, figsize=(1.25 * n + 1, 1.25 * n + 1), squeeze=False)
    for a, dn in enumerate(names):
        for b, iname in enumerate(names):
            ax = axes[a][b]
            ax.set_xticks([])
            ax.set_yticks([])
            if a == b:
                ax.text(0.5, 0.5, short_label(dn), ha="center", va="center", fontsize=9, transform=ax.transAxes)
                continue
            ax.plot(s[iname][idx], s[dn][idx], ",", color="#1f77b4", alpha=0.5, rasterized=True)
        axes[n - 1][a].set_xlabel(short_label(dn), fontsize=7)
        axes[a][0].set_ylabel(short_label(dn), fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    fig.savefig(path, dpi=90)
    plt.close(fig)


def relation_plot(row, s_ex, s_val, path, extra=None):
    """Exploration and validation samples of one relation with the exploration's model (and `extra` models)."""
    plt = _plt()
    d, i = row["dependent"], row["independent"]
    fig, ax = _subplots(figsize=(6.4, 4.2))
    rng = np.random.default_rng(0)
    for s, col, lab in ((s_ex, "#1f77b4", "exploration"), (s_val, "#ff7f0e", "validation")):
        if d not in s.cols or i not in s.cols:
            continue
        x, y = s[i], s[d]
        ok = np.isfinite(x) & np.isfinite(y)
        k = np.flatnonzero(ok)
        k = rng.choice(k, min(3000, k.size), replace=False) if k.size else k
        ax.plot(x[k], y[k], ".", ms=2, color=col, alpha=0.35, label=f"{lab} ({ok.sum()} solves)", rasterized=True)
    lo, hi = row["fit"]["domain"]
    xs = np.linspace(lo, hi, 600)
    models = [(row["fit"], "k", f"{_model_name(row['fit'])}: " + _r2s(row))] + list(extra or [])
    for m, col, lab in models:
        ax.plot(xs, fitting.evaluate(m, xs), "-", color=col, lw=1.6, label=lab)
    ys = [s[d][np.isfinite(s[d])] for s in (s_ex, s_val) if d in s.cols]
    if ys and sum(y.size for y in ys):
        yy = np.concatenate(ys)
        q0, q1 = np.percentile(yy, [0.5, 99.5])
        pad = 0.15 * (q1 - q0 if q1 > q0 else 1.0)
        ax.set_ylim(q0 - pad, q1 + pad)
    ax.set_xlabel(V.label(i))
    ax.set_ylabel(V.label(d))
    ax.set_title(f"{row['title']}\n{row['group']} exploration" +
                 (f", {d}" if row["dependent"] != d else ""), fontsize=9)
    ax.legend(fontsize=7, loc="best", markerscale=4)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _model_name(m):
    return f"polynomial D={m['degree']}" if m["model"] == "poly" else f"{m['degree']} sine" + \
        ("s" if m["degree"] > 1 else "")


def _r2s(row):
    return f"R² {row['r2_explore']:.3f} expl., {_f(row.get('r2_validate'))} valid."


def _f(v, fmt="{:.3f}"):
    if v is None or not np.isfinite(v):
        return "-"
    return "< -10" if fmt == "{:.3f}" and v < -10 else fmt.format(v)


def candidate_json(c, group):
    m = c["fit"]
    params = {k: v for k, v in m["params"].items()}
    return {"group": group, "dependent": c["dependent"], "independent": c["independent"], "model": m["model"],
            "degree": m["degree"], "params": params, "domain": m["domain"],
            "formula": fitting.describe(m, c["independent"]), "r2_explore": m["r2"],
            "r2_validate": _nan_none(c.get("r2_validate")), "r2_refit_validate": _nan_none(c.get("r2_refit")),
            "coverage": c.get("coverage"), "n_validate": c.get("n_validate"), "role": c["role"],
            "note": c["note"], "verdict": c.get("verdict"), **({"simpler": c["simpler"]} if "simpler" in c else {})}


def _nan_none(v):
    return None if v is None or (isinstance(v, float) and not math.isfinite(v)) else v


def write_json(path, doc):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(doc, f, indent=1, allow_nan=False)
    os.replace(tmp, path)


def _sort_key(c):
    return (c["note"] != "", VERDICT_ORDER.index(c.get("verdict", "untested")) if c.get("verdict") in VERDICT_ORDER
            else 9, -c["fit"]["r2"])


PUBLISHED_KEYS = ("group", "dependent", "independent", "role", "model", "degree", "params", "r2_explore",
                  "r2_validate", "verdict")


def published(candidates_doc):
    """The shipped form of candidates.json (docs/extraction/<robot>.json): each candidate's model and its R² on
    exploration and validation with the verdict, without the fitting's bookkeeping."""
    return {"robot": candidates_doc["robot"],
            "candidates": [{k: c.get(k) for k in PUBLISHED_KEYS} for c in candidates_doc["candidates"]]}


def write_report(out_dir, results, rows, info):
    """report.md, candidates.json and the PNGs in out_dir.  results: {group: {"fits", "candidates", "s_ex",
    "s_val", "names", "runs"}}; rows: thesis.check(); info: what was run."""
    png = os.path.join(out_dir, "png")
    os.makedirs(png, exist_ok=True)
    all_c = []
    for g, r in results.items():
        all_c += [candidate_json(c, g) for c in r["candidates"]]
    per = [{k: p[k] for k in ("group", "dependent", "level")} | {"levels": p["result"]["levels"],
                                                                 "validate": p["result"]["validate"]}
           for p in info.get("periodic") or []]
    hm = [{k: m[k] for k in ("group", "dependent", "independent", "n", "n_validate", "r2_explore", "formula")}
          | {"r2_validate": _nan_none(m["r2_validate"]), "params": m["fit"]["params"]}
          for m in info.get("hold_means") or []]
    emb = [{k: r[k] for k in ("dependent", "independent", "a_trans", "a_turn", "r2_explore", "formula")}
           | {"r2_validate": _nan_none(r["r2_validate"]), "params": r["fit"]["params"]}
           for r in info.get("embedded_turning") or []]
    write_json(os.path.join(out_dir, "candidates.json"), {"robot": info["robot"], "candidates": all_c,
                                                          "periodic_by_level": per, "hold_means": hm,
                                                          "high_speed_turning_after_stepping": emb,
                                                          "options": info["options"]})
    L = [f"# Heuristic extraction: {info['robot']}", "",
         "Thesis chapter 4 (4.1-4.2, 4.5) on `cheetah-run` plan traces: method and the meaning of every column in "
         "docs/extraction.md.  The samples are the **in-loop** RPC plans of closed-loop simulations (one per "
         "arriving plan, steady state only), not the thesis' offline multi-start solves run to convergence.", ""]
    L += ["## What was run", ""]
    L += [f"- {x}" for x in info["lines"]]
    L += ["", "| group | run | pattern | duration | solves (steady) | fell |", "|---|---|---|---|---|---|"]
    for g, r in results.items():
        for kind, run in r["runs"].items():
            L.append(f"| {g} | {kind} | {run['pattern']} | {run['duration']:.0f} s | {run['solves']} "
                     f"({run['steady']}) | {run['fell']} |")
    L += ["", "## Table 4.1 relations", "",
          "Each relation in the thesis' own model form, fitted on the exploration (staircase) and evaluated on the "
          "validation (randomized holds over the same ranges); 'selected' is the automatic choice for the pair "
          "(the simplest model within the margin of the best R²) and its verdict.", "",
          "| relation | group | v_i | model (exploration fit) | R² expl. | R² valid. | R² re-fit on valid. | "
          "selected (verdict) | thesis |", "|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        sel = row["selected"]
        seltxt = f"{_model_name({'model': sel[0], 'degree': sel[1]})}, R² {sel[2]:.3f} ({row['selected_verdict']})" \
            if sel else "-"
        extra = thesis.sine_frequency_note(row, info.get("period_s"))
        L.append(f"| {row['title']} | {row['group']} | `{row['dependent']}` | `{row['formula']}`"
                 f"{'<br>' + extra if extra else ''} | {_f(row['r2_explore'])} | {_f(row['r2_validate'])} | "
                 f"{_f(row['r2_refit'])} | {seltxt} | {row['thesis']} |")
    L += [""]
    for row in rows:
        if row["dependent"] == row_first(rows, row["key"]):
            L += [f"![{row['title']}](png/relation_{row['key']}.png)", ""]
    means = info.get("hold_means") or []
    if means:
        L += ["## Steady-state relations on hold means", "",
              "The trot's periodic roll and pitch (±0.05 rad sideways at 1 m/s) are far larger than their "
              "speed-dependent offsets here, so per solve the orientation relations (4.11)-(4.12) score the "
              "oscillation, not the offset. One point per steady command hold (its mean), fitted on the "
              "exploration's holds and evaluated on the validation's:", "",
              "| relation | group | model (exploration hold means) | holds | R² expl. | holds valid. | R² valid. |",
              "|---|---|---|---|---|---|---|"]
        for m in means:
            L.append(f"| {m['dependent']}({m['independent']}) | {m['group']} | `{m['formula']}` | {m['n']} | "
                     f"{m['r2_explore']:.3f} | {m['n_validate']} | {_f(m['r2_validate'])} |")
        L += [""] + [f"![{m['dependent']}({m['independent']}) hold means](png/holdmeans_{m['dependent']}_"
                     f"{m['independent']}.png)" for m in means] + [""]
    emb = info.get("embedded_turning") or []
    if emb:
        L += ["## High-speed turning after the stepping heuristics", "",
              "The thesis found (4.28)-(4.30) with the translational stepping and in-place turning heuristics "
              "already in place. Per leg the footstep minus those two relations (slopes from the forward/lateral "
              "and turning explorations) against the turning product, combined exploration and validation "
              "(shipped a1 = 0.0296 s², (4.31) p_z / |g| = 0.030 s²):", "",
              "| footstep | against | translational slope | turning slope | model (exploration) | R² expl. | "
              "R² valid. |", "|---|---|---|---|---|---|---|"]
        for r in emb:
            L.append(f"| `{r['dependent']}` | `{r['independent']}` | {r['a_trans']:.4f} | {r['a_turn']:.4f} | "
                     f"`{r['formula']}` | {r['r2_explore']:.3f} | {_f(r['r2_validate'])} |")
        L.append("")
    per = info.get("periodic") or []
    if per:
        L += ["## Periodic orientation speed by speed (4.13)", "",
              "Pooled over a staircase the periodic pitch averages out: its amplitude grows with the speed and its "
              "phase turns over with the direction. So per command level of the exploration one sine "
              "b sin(c Φ + d) is fitted to the dependent minus its mean at that level (the velocity term of (4.14) "
              "taken out), and per hold of the validation the nearest level's model is evaluated. Thesis (Cheetah "
              "3): pitch = 0.023 sin(12.553 Φ + 2.999), R² 0.835, c ≈ 2π·2 = 12.566.", ""]
        for p in per:
            lv, va = p["result"]["levels"], p["result"]["validate"]
            L += [f"**{p['dependent']}(Φ), {p['group']} exploration, by `{p['level']}`** "
                  f"([figure](png/periodic_{p['group']}_{p['dependent']}.png)); validation holds: "
                  + (f"median R² {np.median([v['r2'] for v in va]):.3f} over {len(va)} holds "
                     f"(R² ≥ 0.8 in {sum(v['r2'] >= 0.8 for v in va)})" if va else "none") + "", "",
                  "| level | solves | b | c | d | R² |", "|---|---|---|---|---|---|"]
            L += [f"| {x['level']:g} | {x['n']} | {x['b']:.4f} | {x['c']:.3f} | {x['d']:.3f} | {x['r2']:.3f} |"
                  for x in lv]
            L += ["", f"![{p['dependent']}(Φ) by level](png/periodic_{p['group']}_{p['dependent']}.png)", ""]
    for g, r in results.items():
        names = r["names"]
        cs = sorted(r["candidates"], key=_sort_key)
        counts = {v: sum(1 for c in cs if c.get("verdict") == v) for v in VERDICT_ORDER}
        L += [f"## Group `{g}`", "",
              f"{len(names)} variables, {len(r['fits'])} ordered pairs fitted; {len(cs)} candidates "
              f"(R² >= {info['options']['tau_candidate']}): " +
              ", ".join(f"{k} {v}" for k, v in counts.items() if v), "",
              f"![R² of the linear fits, {g}](png/heatmap_{g}_linear.png)", "",
              f"![R² of the selected models, {g}](png/heatmap_{g}_selected.png)", "",
              f"![Truncated R² matrix, {g}](png/heatmap_{g}_truncated.png)", "",
              f"![Variable relationships, {g}](png/relationships_{g}.png)", "",
              "| v_i | v_j | role | model | D | R² expl. | R² valid. | R² re-fit | coverage | verdict | note |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
        for c in cs:
            m = c["fit"]
            L.append(f"| `{c['dependent']}` | `{c['independent']}` | {c['role']} | {m['model']} | {m['degree']} | "
                     f"{m['r2']:.3f} | {_f(c.get('r2_validate'))} | {_f(c.get('r2_refit'))} | "
                     f"{_f(c.get('coverage'), '{:.0%}')} | {c.get('verdict')} | {c['note']} |")
        L.append("")
    with open(os.path.join(out_dir, "report.md"), "w") as f:
        f.write("\n".join(L) + "\n")


def row_first(rows, key):
    return next(r["dependent"] for r in rows if r["key"] == key)


def draw(out_dir, results, rows, margin=0.02):
    png = os.path.join(out_dir, "png")
    os.makedirs(png, exist_ok=True)
    for g, r in results.items():
        names = r["names"]
        heatmap(analysis.r2_matrix(r["fits"], names, "linear"), names, os.path.join(png, f"heatmap_{g}_linear.png"),
                f"{g} exploration: R² of the 1st-order polynomial fits $v_i = a_1 v_j + a_0$ (Fig. 4-4)")
        heatmap(analysis.r2_matrix(r["fits"], names, "selected", margin), names,
                os.path.join(png, f"heatmap_{g}_selected.png"),
                f"{g} exploration: R² of the selected model (simplest within {margin} of the best, 4.8/4.9)")
        tr = [n for n in TRUNCATED if n in names]
        heatmap(analysis.r2_matrix(r["fits"], tr, "linear"), tr, os.path.join(png, f"heatmap_{g}_truncated.png"),
                f"{g} exploration, {len(tr)} variables: R² of the linear fits", annotate=True)
        scatter_matrix(r["s_ex"], [n for n in SCATTER if n in names], os.path.join(png, f"relationships_{g}.png"),
                       f"Variable relationships, {g} exploration (steady-state solves; Fig. 4-3)")
    done = set()
    for row in rows:
        if row["key"] in done:
            continue
        done.add(row["key"])
        g = results[row["group"]]
        extra = []
        if row["key"] == "overfit":
            lin = next((m for m in g["fits"].get((row["dependent"], row["independent"]), [])
                        if m["model"] == "poly" and m["degree"] == 1), None)
            if lin is not None:
                c = analysis.validate([{"dependent": row["dependent"], "independent": row["independent"],
                                        "role": "x", "fit": lin, "note": ""}], g["fits"], g["s_val"])[0]
                extra.append((lin, "#2ca02c", f"polynomial D=1: R² {lin['r2']:.3f} expl., "
                                              f"{_f(c.get('r2_validate'))} valid."))
        relation_plot(row, g["s_ex"], g["s_val"], os.path.join(png, f"relation_{row['key']}.png"), extra)


def periodic_plot(p, s_ex, path):
    """The periodic orientation per command level: centred data and the level's sine."""
    plt = _plt()
    levels = p["result"]["levels"]
    if not levels:
        return
    fig, ax = _subplots(figsize=(7.5, 4.6))
    cmap = plt.get_cmap("coolwarm")
    vals = [x["level"] for x in levels]
    lo, hi = min(vals), max(vals)
    xs = np.linspace(0, 1, 300)
    for x in levels:
        col = cmap(0.5 if hi == lo else (x["level"] - lo) / (hi - lo))
        m = (s_ex[p["level"]] == x["level"]) & np.isfinite(s_ex[p["dependent"]])
        y = s_ex[p["dependent"]][m]
        ax.plot(s_ex["phase"][m], y - y.mean(), ".", ms=1.5, color=col, alpha=0.35, rasterized=True)
        ax.plot(xs, x["b"] * np.sin(x["c"] * xs + x["d"]), "-", color=col, lw=1.4,
                label=f"{x['level']:+g}: R² {x['r2']:.2f}, c {x['c']:.2f}")
    ax.set_xlabel(V.label("phase"))
    ax.set_ylabel(V.label(p["dependent"]) + " minus its mean at the level")
    ax.set_title(f"Periodic {p['dependent']} at each command level ({V.label(p['level'])}), {p['group']} "
                 f"exploration: one sine per level (4.13)", fontsize=9)
    ax.legend(fontsize=6.5, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.14), title=V.label(p["level"]),
              title_fontsize=7)
    ax.grid(alpha=0.3)
    fig.set_size_inches(7.5, 5.6)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def hold_mean_plot(m, path):
    plt = _plt()
    fig, ax = _subplots(figsize=(6.4, 4.2))
    ax.plot(m["x"], m["y"], "o", color="#1f77b4", label=f"exploration holds ({m['n']})")
    ax.plot(m["xv"], m["yv"], "s", color="#ff7f0e", mfc="none", label=f"validation holds ({m['xv'].size})")
    lo, hi = m["fit"]["domain"]
    xs = np.linspace(lo, hi, 200)
    ax.plot(xs, fitting.evaluate(m["fit"], xs), "k-", lw=1.5,
            label=f"{_model_name(m['fit'])}: R² {m['r2_explore']:.3f} expl., {_f(m['r2_validate'])} valid.")
    ax.set_xlabel(V.label(m["independent"]) + " (hold mean)")
    ax.set_ylabel(V.label(m["dependent"]) + " (hold mean)")
    ax.set_title(f"{m['dependent']}({m['independent']}) on steady-hold means, {m['group']} exploration", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
