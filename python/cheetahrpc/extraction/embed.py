"""Embedding (thesis Fig. 4-2): the extraction's fitted relations written as heuristic parameters into a heuristics
file (config/heuristics/<robot>.yaml form), with provenance, so that `cheetah-run --heuristics-file FILE` (and
`scripts/extract.py --heuristics-file FILE`, the loop's "explore again") runs with them.

Only a relation whose verdict is `accept` replaces a value; every other value is the base file's, and the file's
comment says why.  What the controller applies (lib/src/rpc/problem_builder.cpp, lib/src/heuristics), and so how a
fitted relation maps onto a parameter:

  footsteps   the touchdown of leg i, relative to the CoM at the moment of touchdown, is
                  P R(Theta_td) r_hip,i + R_z(psi_td) step_H (+ the capture point, zero in steady state)
              with step_H = a1 .* pdot_H + a0 (translational, 4.23) + gain psidot (z x P r_hip,i) (in place, 4.26)
              + a1_hs .* (pdot_y psidot, -pdot_x psidot) (high speed, 4.30), in the heading frame; r_hip,i the
              point under which a vertical leg stands (the abad joint moved out by the abad link and the shank
              offset, model/make_builder_context).  The plan trace's r_<leg>_x/y (`steps_H`) is the planned
              touchdown minus that same hip, rotated into the heading frame of the touchdown knot: exactly step_H.
              So r_x(vx) gives translational a1[0], a0[0] (mean over the legs), r_y(vy) a1[1], a0[1]; the
              per-leg slopes of r_x and r_y against the yaw rate are gain * (-y_hip,i, x_hip,i): the gain is their
              least-squares fit over the 8 slopes; the high-speed a1 is the slope of the footstep minus the
              stepping and turning relations against (pdot x Thetadot) (thesis.embedded_turning_check).
  orientation roll = a1[0] pdot_y + a0[0], pitch = a1[1] pdot_x + a0[1]: the roll(vy) and pitch(vx) lines.
  periodic    (roll, pitch) += b1 .* sin(c1 .* Phi + d1), one sine for every speed.  The trot's periodic pitch
              turns over with the direction of travel and grows with the speed (docs/extraction.md), so the
              file's speed-independent sine is fitted on the forward exploration's levels vx_d > 0 only (the
              robot's forward trot): per level the dependent minus its mean, c fixed at the nearest multiple of
              2 pi to the levels' own frequencies (a sine that does not close over Phi in [0, 1) jumps at every
              cycle), b sin + b' cos by linear least squares over the pooled levels; R^2 pooled over the levels,
              on the exploration and on the validation's holds with vx_d > 0.
  height      the reference height is ground + commanded height + (a2 v^2 + a1 v + a0), v = pdot_x,H: the
              z(vx) quadratic minus the commanded (nominal) height.  That keeps the steady offset between the
              commanded and the tracked height in a0.
"""
import datetime
import hashlib
import math
import os
import subprocess

import numpy as np
import yaml

from . import fitting, thesis

LEGS = ("FR", "FL", "BR", "BL")
BLOCKS = ("translational_stepping", "in_place_turning", "high_speed_turning", "capture_point",
          "orientation_compensation", "periodic_orientation", "height_compensation")


# ------------------------------------------------------------------------------------------------ geometry
def robot_geometry(robot_yaml):
    """({leg: (x, y)} the heuristics' hips in the body frame, nominal CoM height) from config/robots/<robot>.yaml:
    the point under which a vertical leg stands (hip_B moved out by side * (abad_link + knee_y_offset)), as
    rpc::make_builder_context computes it."""
    with open(robot_yaml) as f:
        doc = yaml.safe_load(f)
    g = doc["leg_geometry"]
    out = g["abad_link"] + g.get("knee_y_offset", 0.0)
    hips = {leg["name"]: (float(leg["hip_B"][0]), float(leg["hip_B"][1]) + leg["side"] * out) for leg in doc["legs"]}
    return hips, float(doc["nominal"]["body_height"])


# ------------------------------------------------------------------------------------------------ mapping
def _rows(rows, key):
    return [r for r in rows if r["key"] == key]


def _lin(fit):
    a = list(fit["params"]["a"]) + [0.0, 0.0]
    return float(a[0]), float(a[1])


def _r2s(items):
    ex = [float(i["r2_explore"]) for i in items]
    va = [float(i["r2_validate"]) for i in items]
    return (min(ex), max(ex)) if ex else (math.nan, math.nan), (min(va), max(va)) if va else (math.nan, math.nan)


def _entry(block, key, idx, value, accepted, group, items, relation, why=""):
    (ex_lo, ex_hi), (va_lo, va_hi) = _r2s(items)
    return {"block": block, "key": key, "index": idx, "value": value, "accepted": bool(accepted), "group": group,
            "relation": relation, "r2_explore": [ex_lo, ex_hi], "r2_validate": [va_lo, va_hi],
            "verdicts": sorted({str(i.get("verdict")) for i in items}), "why": why}


def _all_accepted(items, n):
    return len(items) == n and all(i.get("verdict") == "accept" for i in items)


def _verdict_note(items, n):
    if len(items) < n:
        return f"fitted for {len(items)} of {n} dependents (a group or leg missing from the extraction)"
    bad = sorted({str(i.get('verdict')) for i in items if i.get("verdict") != "accept"})
    return "verdict " + ", ".join(bad) if bad else ""


def stepping_entries(rows):
    out = []
    for comp, key, group, rel in ((0, "step_x_vx", "forward", "r_x(vx) (4.21)"),
                                  (1, "step_y_vy", "lateral", "r_y(vy) (4.22)")):
        items = _rows(rows, key)
        ok = _all_accepted(items, 4)
        a0 = a1 = None
        if items:
            lines = [_lin(r["fit"]) for r in items]
            a0, a1 = float(np.mean([c[0] for c in lines])), float(np.mean([c[1] for c in lines]))
        why = "" if ok else _verdict_note(items, 4)
        out.append(_entry("translational_stepping", "a1", comp, a1, ok, group, items, rel, why))
        out.append(_entry("translational_stepping", "a0", comp, a0, ok, group, items, rel + ", intercept", why))
    return out


def turning_gain(slopes, hips):
    """The in-place turning gain from per-leg slopes {(leg, "x"|"y"): dr/dpsidot}: least squares of
    slope_x,i = -gain y_hip,i and slope_y,i = gain x_hip,i, and the per-leg gains for the report."""
    num = den = 0.0
    per_leg = {}
    for (leg, comp), s in slopes.items():
        lever = -hips[leg][1] if comp == "x" else hips[leg][0]
        num += s * lever
        den += lever * lever
        per_leg[(leg, comp)] = s / lever if lever else math.nan
    return (num / den if den else math.nan), per_leg


def turning_entries(rows, hips):
    items = _rows(rows, "turn_x") + _rows(rows, "turn_y")
    ok = _all_accepted(items, 8)
    slopes = {(r["dependent"].split("_")[1], r["dependent"][-1]): _lin(r["fit"])[1] for r in items}
    gain, per_leg = turning_gain(slopes, hips) if slopes else (None, {})
    why = "" if ok else _verdict_note(items, 8)
    e = _entry("in_place_turning", "gain", None, gain, ok, "turning", items,
               "r_x(yaw rate), r_y(yaw rate) (4.24-4.25), gain = LSQ of the 8 slopes over the hips' lever arms", why)
    if per_leg:
        vals = [v for v in per_leg.values() if np.isfinite(v)]
        e["detail"] = f"per-leg gains {min(vals):.4g}-{max(vals):.4g} s"
    return [e]


def high_speed_entries(info, opts):
    rows = info.get("embedded_turning") or []
    out = []
    for comp, name in ((0, "cross_x"), (1, "cross_y")):
        items = [dict(r, verdict="accept" if r["r2_explore"] >= opts["tau_candidate"] and
                      r["r2_validate"] >= opts["tau_validate"] else
                      f"below R² {opts['tau_candidate']:g} / {opts['tau_validate']:g}")
                 for r in rows if r["independent"] == name]
        ok = _all_accepted(items, 4)
        a1 = float(np.mean([_lin(r["fit"])[1] for r in items])) if items else None
        why = "" if ok else _verdict_note(items, 4)
        out.append(_entry("high_speed_turning", "a1", comp, a1, ok, "combined", items,
                          f"footstep minus stepping and turning against (pdot x Thetadot)_{'xy'[comp]} (4.28-4.30)",
                          why))
    return out


def orientation_entries(rows):
    out = []
    for comp, key, group, rel in ((0, "roll_vy", "lateral", "roll(vy) (4.11)"),
                                  (1, "pitch_vx", "forward", "pitch(vx) (4.12)")):
        items = _rows(rows, key)
        ok = _all_accepted(items, 1)
        a0, a1 = _lin(items[0]["fit"]) if items else (None, None)
        why = "" if ok else _verdict_note(items, 1)
        out.append(_entry("orientation_compensation", "a1", comp, a1, ok, group, items, rel, why))
        out.append(_entry("orientation_compensation", "a0", comp, a0, ok, group, items, rel + ", intercept", why))
    return out


def common_sine(s_ex, s_val, dep, level="vx_d", c=None, min_samples=100):
    """One sine b sin(c Phi + d) for all the levels of `level` > 0: per level the dependent minus its mean, c the
    nearest multiple of 2 pi to the per-level fits' median frequency (or given), b and d by linear least squares
    over the pooled levels.  {"b", "c", "d", "r2_explore", "r2_validate", "levels", "c_levels"}; None without
    data."""
    def pooled(s, by_hold):
        xs, ys = [], []
        keys = s.hold if by_hold else s[level]
        for k in np.unique(keys[np.isfinite(keys)]):
            m = (keys == k) & (s[level] > 0) & np.isfinite(s[dep]) & np.isfinite(s["phase"])
            if m.sum() >= min_samples:
                xs.append(s["phase"][m])
                ys.append(s[dep][m] - np.mean(s[dep][m]))
        return (np.concatenate(xs), np.concatenate(ys), len(xs)) if xs else (np.zeros(0), np.zeros(0), 0)
    if dep not in s_ex.cols or level not in s_ex.cols:
        return None
    per = thesis.periodic_by_level(s_ex, s_val, dep, "phase", level, min_samples)
    c_levels = [lv["c"] for lv in per["levels"] if lv["level"] > 0]
    x, y, n = pooled(s_ex, False)
    if n == 0 or not c_levels:
        return None
    if c is None:
        c_med = float(np.median(c_levels))
        c = 2 * math.pi * max(1, round(c_med / (2 * math.pi)))
    A = np.column_stack([np.sin(c * x), np.cos(c * x)])
    (p, q), *_ = np.linalg.lstsq(A, y, rcond=None)
    b, d = float(math.hypot(p, q)), float(math.atan2(q, p))
    model = {"model": "sines", "degree": 1, "params": {"b": [b], "c": [c], "d": [d]}, "domain": [0.0, 1.0]}
    w = np.ones_like(y)
    r2e = fitting.weighted_r2(y, fitting.evaluate(model, x), w)
    xv, yv, nv = pooled(s_val, True)
    r2v = fitting.weighted_r2(yv, fitting.evaluate(model, xv), np.ones_like(yv)) if nv else math.nan
    return {"b": b, "c": float(c), "d": d, "r2_explore": r2e, "r2_validate": r2v, "levels": n, "holds_validate": nv,
            "c_levels": c_levels, "per_level": per["levels"]}


def periodic_entries(results, opts):
    out = []
    g = results.get("forward")
    for comp, dep in ((0, "roll"), (1, "pitch")):
        fit = common_sine(g["s_ex"], g["s_val"], dep) if g else None
        rel = f"{dep}(Phi) (4.13), one sine over the forward levels vx_d > 0"
        if fit is None:
            out += [_entry("periodic_orientation", k, comp, None, False, "forward", [], rel, "no forward exploration")
                    for k in ("b1", "c1", "d1")]
            continue
        ok = fit["r2_explore"] >= opts["tau_candidate"] and fit["r2_validate"] >= opts["tau_validate"]
        item = {"r2_explore": fit["r2_explore"], "r2_validate": fit["r2_validate"],
                "verdict": "accept" if ok else "below the thresholds"}
        why = "" if ok else (f"pooled R² {fit['r2_explore']:.2f} / {fit['r2_validate']:.2f} below "
                             f"{opts['tau_candidate']:g} / {opts['tau_validate']:g}")
        amps = [lv["b"] for lv in fit["per_level"] if lv["level"] > 0]
        detail = (f"{fit['levels']} levels, per-level |b| {min(map(abs, amps)):.3g}-{max(map(abs, amps)):.3g} rad, "
                  f"c {min(fit['c_levels']):.4g}-{max(fit['c_levels']):.4g} -> {fit['c']:.5g}")
        for k, v in (("b1", fit["b"]), ("c1", fit["c"]), ("d1", fit["d"])):
            e = _entry("periodic_orientation", k, comp, v, ok, "forward", [item], rel, why)
            e.update(detail=detail, why_has_r2=True)
            out.append(e)
    return out


def height_entries(rows, height_des):
    items = _rows(rows, "height_vx")
    ok = _all_accepted(items, 1)
    a = (list(items[0]["fit"]["params"]["a"]) + [0.0, 0.0, 0.0])[:3] if items else [None] * 3
    why = "" if ok else _verdict_note(items, 1)
    rel = "z(vx) (Table 4.1), quadratic"
    out = [_entry("height_compensation", "a2", None, None if a[2] is None else float(a[2]), ok, "forward", items, rel,
                  why),
           _entry("height_compensation", "a1", None, None if a[1] is None else float(a[1]), ok, "forward", items, rel,
                  why),
           _entry("height_compensation", "a0", None, None if a[0] is None else float(a[0]) - height_des, ok, "forward",
                  items, rel + f", minus the commanded height {height_des:g} m", why)]
    return out


def map_parameters(results, rows, info, hips, height_des, opts):
    """Every parameter the extraction can give, one entry per value (vector components apart):
    {block, key, index, value (the fitted parameter, None when not fitted), accepted, group, relation,
    r2_explore [lo, hi], r2_validate [lo, hi], verdicts, why}."""
    return (stepping_entries(rows) + turning_entries(rows, hips) + high_speed_entries(info, opts) +
            orientation_entries(rows) + periodic_entries(results, opts) + height_entries(rows, height_des))


# ------------------------------------------------------------------------------------------------ the file
def _num(v):
    v = float(v)
    return 0.0 if v == 0 else float(f"{v:.5g}")


def _fmt(v):
    return "[" + ", ".join(repr(_num(x)) for x in v) + "]" if isinstance(v, list) else repr(_num(v))


def _r2_text(e):
    def rng(lo, hi):
        return f"{lo:.3f}" if abs(hi - lo) < 5e-4 else f"{lo:.3f}-{hi:.3f}"
    (el, eh), (vl, vh) = e["r2_explore"], e["r2_validate"]
    if not np.isfinite(el):
        return "not fitted"
    return f"R² {rng(el, eh)} / {rng(vl, vh) if np.isfinite(vl) else 'n/a'}"


def merge(base, entries):
    """(the new parameter doc, {(block, key): comment}, provenance parameters): the base file's values with every
    accepted entry's value in place."""
    doc = {k: (list(v) if isinstance(v, list) else v) if not isinstance(v, dict) else
           {kk: (list(vv) if isinstance(vv, list) else vv) for kk, vv in v.items()} for k, v in base.items()}
    comments, prov = {}, {}
    by_key = {}
    for e in entries:
        by_key.setdefault((e["block"], e["key"]), []).append(e)
    for (block, key), es in by_key.items():
        old = doc[block][key]
        parts = []
        for e in es:
            name = f"{block}.{key}" + ("" if e["index"] is None else f"[{e['index']}]")
            old_v = old[e["index"]] if e["index"] is not None else old
            comp = "" if e["index"] is None else ("xyz" if len(old) == 3 else ("roll", "pitch"))[e["index"]] + ": "
            if e["accepted"] and e["value"] is not None and np.isfinite(e["value"]):
                new_v = _num(e["value"])
                if e["index"] is None:
                    doc[block][key] = new_v
                else:
                    doc[block][key][e["index"]] = new_v
                parts.append(f"{comp}{_num(old_v):g} -> {new_v:g} ({_r2_text(e)}, {e['group']})")
            else:
                fitted = "" if e["value"] is None else f", fit {_num(e['value']):g}"
                why = e["why"] or "not accepted"
                r2 = "" if e.get("why_has_r2") else f"; {_r2_text(e)}"
                parts.append(f"{comp}kept {_num(old_v):g} ({why}{r2}, {e['group']}{fitted})")
            prov[name] = {"old": _num(old_v), "new": _num(e["value"]) if e["accepted"] else _num(old_v),
                          "replaced": bool(e["accepted"]), "relation": e["relation"], "group": e["group"],
                          "r2_explore": [round(x, 4) for x in e["r2_explore"]] if np.isfinite(e["r2_explore"][0])
                          else None,
                          "r2_validate": [round(x, 4) for x in e["r2_validate"]] if np.isfinite(e["r2_validate"][0])
                          else None}
            if not e["accepted"]:
                prov[name]["why_kept"] = e["why"] or "not accepted"
                if e["value"] is not None:
                    prov[name]["fitted"] = _num(e["value"])
            if e.get("detail"):
                prov[name]["detail"] = e["detail"]
        comments[(block, key)] = "; ".join(dict.fromkeys(parts))
    for block in BLOCKS:
        for key in base.get(block, {}):
            comments.setdefault((block, key), "kept (the extraction does not fit it)")
    return doc, comments, prov


def git_state(root):
    def git(*args):
        try:
            return subprocess.run(["git", "-C", root, *args], capture_output=True, text=True, timeout=20).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    return git("rev-parse", "HEAD") or "unknown", bool(git("status", "--porcelain", "--untracked-files=no"))


def _sha(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        h.update(f.read())
    return h.hexdigest()


def render(doc, comments, provenance, header):
    """The heuristics file's text: the base file's layout, a comment per parameter, the provenance mapping."""
    lines = [f"# {h}" if h else "#" for h in header]
    lines.append(f"robot: {doc['robot']}")
    if "enabled" in doc:
        lines.append(f"enabled: [{', '.join(doc['enabled'])}]")
    for block in BLOCKS:
        lines.append(f"{block}:")
        for key, v in doc[block].items():
            lines.append(f"  {key}: {_fmt(v)}  # {comments.get((block, key), '')}")
    lines.append("provenance:  # where the values came from; the controller does not read it")
    body = yaml.safe_dump(provenance, sort_keys=False, default_flow_style=None, width=110, allow_unicode=True)
    lines += ["  " + ln for ln in body.rstrip("\n").split("\n")]
    return "\n".join(lines) + "\n"


def write_heuristics(path, base_path, entries, extraction, root):
    """Writes the heuristics file at path (the base file's values, the accepted entries in place, provenance);
    returns (text, provenance)."""
    with open(base_path) as f:
        base = yaml.safe_load(f)
    base.pop("provenance", None)
    missing = [b for b in BLOCKS if b not in base]
    if missing:
        raise ValueError(f"{base_path}: not a heuristics file (no {', '.join(missing)})")
    doc, comments, params = merge(base, entries)
    commit, dirty = git_state(root)
    replaced = sorted(n for n, p in params.items() if p["replaced"])
    prov = {"tool": "scripts/extract.py --write-heuristics (python/cheetahrpc/extraction/embed.py)",
            "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "commit": commit, "uncommitted_changes": dirty,
            "base_file": {"path": os.path.relpath(base_path, root), "sha256": _sha(base_path)},
            "extraction": extraction, "replaced": replaced, "parameters": params}
    header = [f"Locomotion heuristic parameters for {doc['robot']}, EXTRACTED: written by scripts/extract.py "
              "--write-heuristics", f"(python/cheetahrpc/extraction/embed.py, docs/extraction.md \"The loop\") "
              f"on {prov['date'][:10]}, commit {commit[:12]}{' (with uncommitted changes)' if dirty else ''},",
              f"from the extraction in {extraction.get('out_dir', '?')} on top of {prov['base_file']['path']}.",
              "Only relations with the verdict `accept` replace a value; every other value is the base file's.",
              "Per parameter: base value -> this file's value (R² exploration / validation, the exploration group),",
              "or `kept` and why.  Run it: cheetah-run --heuristics-file THIS_FILE.  Every key is required.", ""]
    text = render(doc, comments, prov, header)
    tmp = path + ".tmp"
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    return text, prov


def extraction_record(result, out_dir, robot, seed, hold_s, scale, settle_s, opts, heuristics_file=None):
    """The provenance's `extraction`: which explorations (group, kind, pattern, trace and its SHA-256, fell)."""
    runs = []
    for r in result.get("runs", []):
        g = result["results"].get(r["group"], {}).get("runs", {}).get(r["kind"], {})
        runs.append({"group": r["group"], "kind": r["kind"], "pattern": r["pattern"],
                     "trace": os.path.relpath(r["plan_trace"], out_dir),
                     "trace_sha256": _sha(r["plan_trace"]) if os.path.exists(r["plan_trace"]) else "missing",
                     "steady_samples": g.get("steady"), "fell": g.get("fell"),
                     "run_commit": (r.get("version") or {}).get("commit", "unknown"),
                     "run_binary_sha256": (r.get("version") or {}).get("binary_sha256", "unknown"),
                     "run_finished_utc": r.get("finished_utc")})
    return {"out_dir": out_dir, "robot": robot, "seed": seed, "hold_s": hold_s, "scale": scale, "settle_s": settle_s,
            "explored_with": heuristics_file or "the controller file's heuristics",
            "thresholds": {k: opts[k] for k in ("tau_candidate", "tau_validate", "drop", "margin")}, "runs": runs}


def embed(result, path, base_path, robot_yaml, root, extraction):
    """From pipeline.extract()'s result: map, write, return (entries, provenance)."""
    hips, height_des = robot_geometry(robot_yaml)
    opts = result["info"]["options"]
    entries = map_parameters(result["results"], result["rows"], result["info"], hips, height_des, opts)
    _, prov = write_heuristics(path, base_path, entries, extraction, root)
    return entries, prov
