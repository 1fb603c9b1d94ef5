"""The heuristic extraction's fitting and verdicts (python/cheetahrpc/extraction) on synthetic data whose true
model is known: the fits recover it and score it on data they were not fitted to; the weights and the choice of
the simplest model; an overfit degree-9 polynomial, a dependency on time under a staircase and a pair coupled only
through the command pattern are flagged on purpose; V from a plan-trace line.  No simulation (about 10 s)."""
import json
import math
import os
import sys

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
from cheetahrpc.extraction import analysis, fitting, patterns, variables as V  # noqa: E402


def samples(**cols):
    n = len(next(iter(cols.values())))
    full = {k: np.full(n, np.nan) for k in V.NAMES}
    full.update({k: np.asarray(v, float) for k, v in cols.items()})
    return V.Samples(full, np.zeros(n, int), np.ones(n, bool), np.zeros(n, int))


def staircase_series(levels, hold_s, rate_hz=100.0):
    t = np.arange(0.0, len(levels) * hold_s, 1.0 / rate_hz)
    return t, np.asarray(levels)[np.minimum((t / hold_s).astype(int), len(levels) - 1)]


# ------------------------------------------------------------------------------------------------ fits
def test_polynomial_recovers_its_model_and_scores_it_on_unseen_data():
    rng = np.random.default_rng(3)
    truth = lambda x: 0.30 - 0.20 * x + 0.05 * x ** 2   # noqa: E731
    sigma = 0.02
    x = rng.uniform(-2, 2, 3000)
    y = truth(x) + rng.normal(0, sigma, x.size)
    models = fitting.fit_polys(x, y, np.ones_like(x))
    quad = models[2]
    assert np.allclose(quad["params"]["a"], [0.30, -0.20, 0.05], atol=0.005)
    # Degree 9 evaluated in its stable form equals its power series (4.8).
    a9 = models[9]["params"]["a"]
    assert np.allclose(np.polynomial.polynomial.polyval(x, a9), fitting.evaluate(models[9], x), atol=1e-8)
    # On fresh data: R^2 near its expected value 1 - sigma^2 / var(y).
    xt = rng.uniform(-2, 2, 3000)
    yt = truth(xt) + rng.normal(0, sigma, xt.size)
    expected = 1 - sigma ** 2 / np.var(yt)
    r2 = fitting.weighted_r2(yt, fitting.evaluate(quad, xt), np.ones_like(xt))
    assert abs(r2 - expected) < 0.01
    # The linear model misses the curvature on the fresh data too.
    assert fitting.weighted_r2(yt, fitting.evaluate(models[1], xt), np.ones_like(xt)) < r2 - 0.05


def test_one_sine_recovers_the_periodic_pitch_of_a_trot():
    """(4.13): pitch = b sin(c Phi + d) with two cycles per gait cycle, c = 4 pi."""
    rng = np.random.default_rng(5)
    phi = rng.uniform(0, 1, 4000)
    y = 0.023 * np.sin(4 * np.pi * phi + 3.0) + rng.normal(0, 0.006, phi.size)
    m = fitting.fit_sines(phi, y, np.ones_like(phi), terms=[1])[0]
    b, c = m["params"]["b"][0], m["params"]["c"][0]
    assert abs(c - 4 * np.pi) < 0.15
    assert abs(b - 0.023) < 0.002
    pt = rng.uniform(0, 1, 2000)
    yt = 0.023 * np.sin(4 * np.pi * pt + 3.0) + rng.normal(0, 0.006, pt.size)
    assert fitting.weighted_r2(yt, fitting.evaluate(m, pt), np.ones_like(pt)) > 0.85


def test_sines_never_raise_and_never_lose_r2_with_more_terms():
    rng = np.random.default_rng(7)
    for x, y in ((np.zeros(50) + 1.0, rng.normal(size=50)),                 # constant x
                 (rng.uniform(0, 1, 300), np.full(300, 2.0)),              # constant y
                 (rng.standard_cauchy(500), rng.standard_cauchy(500)),     # wild data
                 (np.linspace(0, 1, 12), np.sign(np.sin(40 * np.linspace(0, 1, 12))))):
        models = fitting.fit_pair(x, y, np.ones_like(x))
        r2 = [m["r2"] for m in models if m["model"] == "sines"]
        assert all(np.isfinite(r) or math.isnan(r) for r in r2)
    x = rng.uniform(-3, 3, 2000)
    y = np.tanh(2 * x) + rng.normal(0, 0.05, x.size)
    ms = fitting.fit_sines(x, y, np.ones_like(x), max_samples=5000)
    r2 = [fitting.weighted_r2(y, fitting.evaluate(m, x), np.ones_like(x)) for m in ms]
    assert all(b >= a - 1e-9 for a, b in zip(r2, r2[1:]))
    assert r2[-1] > 0.95


def test_weighted_r2_forms():
    y = np.array([1.0, 2.0, 3.0, 4.0])
    w = np.ones(4)
    assert fitting.weighted_r2(y, y, w) == 1.0
    assert fitting.weighted_r2(y, np.full(4, 2.5), w) == 0.0
    assert fitting.weighted_r2(y, -y, w) < 0          # a wrong model on other data: below zero
    assert math.isnan(fitting.weighted_r2(np.ones(4), np.ones(4), w))
    # On its own fitting data a least-squares line's R^2 equals the ratio printed in (4.10).
    rng = np.random.default_rng(1)
    x = rng.normal(size=200)
    yy = 2 * x + rng.normal(size=200)
    ww = rng.uniform(0.5, 2, 200)
    m = fitting.fit_polys(x, yy, ww, degrees=[1])[0]
    yh = fitting.evaluate(m, x)
    assert abs(fitting.weighted_r2(yy, yh, ww) - fitting.explained_ratio(yy, yh, ww)) < 1e-9


def test_range_weights_count_every_level_of_a_staircase_alike():
    """A 10 s hold does not outweigh a 2 s hold: each level's total weight is the same."""
    x = np.concatenate([np.full(1000, 0.0), np.full(200, 1.0), np.full(600, 2.0)])
    w = fitting.range_weights(x, bins=20)
    totals = [w[x == v].sum() for v in (0.0, 1.0, 2.0)]
    assert np.allclose(totals, totals[0])
    u = np.random.default_rng(0).uniform(0, 1, 5000)     # a uniformly covered variable keeps ~equal weights
    assert np.std(fitting.range_weights(u)) < 0.15
    # A lone outlier in an empty part of the range is capped at 1 / (floor x the uniform share).
    z = np.concatenate([np.random.default_rng(1).normal(0, 1, 2000), [50.0]])
    wz = fitting.range_weights(z)
    assert wz[-1] < 0.2 * wz.sum()


def test_selection_prefers_the_simplest_model_within_the_margin():
    rng = np.random.default_rng(2)
    x = rng.uniform(-2, 2, 2000)
    y = 0.07 * x - 0.05 + rng.normal(0, 0.01, x.size)
    chosen, best = fitting.select(fitting.fit_pair(x, y, np.ones_like(x)))
    assert (chosen["model"], chosen["degree"]) == ("poly", 1)
    assert best["r2"] >= chosen["r2"]
    assert abs(chosen["params"]["a"][1] - 0.07) < 0.002 and abs(chosen["params"]["a"][0] + 0.05) < 0.002


# ------------------------------------------------------------------------------------------------ verdicts
def test_overfit_degree_nine_is_flagged_against_the_linear_model():
    """Fig. 4-16: eleven staircase levels, each with its own systematic offset, let a degree 8-9 polynomial
    pass (nearly) through every level; on a validation with continuous speeds it swings between the levels while the line
    holds."""
    rng = np.random.default_rng(11)
    levels = np.linspace(-2, 2, 11)
    bias = rng.choice([-1, 1], 11) * 0.03
    x = np.repeat(levels, 300) + rng.normal(0, 0.01, 3300)
    y = 0.073 * x - 0.0475 + np.repeat(bias, 300) + rng.normal(0, 0.004, 3300)
    xv = rng.uniform(-2, 2, 3000)
    yv = 0.073 * xv - 0.0475 + rng.normal(0, 0.012, 3000)
    s_ex, s_val = samples(vx=x, pitch=y), samples(vx=xv, pitch=yv)
    fits = analysis.fit_all(s_ex, ["vx", "pitch"], dependents=["pitch"])
    cands = analysis.validate(analysis.candidates(fits, tau=0.8), fits, s_val)
    by = {(c["fit"]["model"], c["fit"]["degree"]): c for c in cands}
    high = [c for c in cands if c["fit"]["model"] == "poly" and c["fit"]["degree"] >= 5]
    assert high and all(c["verdict"] == "overfit" for c in high), [(k, c["verdict"]) for k, c in by.items()]
    assert all(c["simpler"]["r2_validate"] > c["r2_validate"] for c in high)
    # The same form checked directly: the line validates, degree 9 does not.
    lin = next(m for m in fits[("pitch", "vx")] if m["model"] == "poly" and m["degree"] == 1)
    c_lin = analysis.validate([{"dependent": "pitch", "independent": "vx", "role": "x", "fit": lin, "note": ""}],
                              fits, s_val)[0]
    assert c_lin["verdict"] == "accept" and c_lin["r2_validate"] > 0.8


def test_time_under_a_staircase_is_a_false_dependency_and_the_physical_relation_validates():
    """Fig. 4-17: velocity against time under the thesis' staircase (0.4 m/s every 7 s up to 2 and down)."""
    rng = np.random.default_rng(4)
    t, vx_cmd = staircase_series(patterns.staircase_levels(-2.0, 2.0, 0.4), 7.0, 20.0)
    vx = vx_cmd + rng.normal(0, 0.03, t.size)
    pitch = 0.02 * vx + rng.normal(0, 0.002, t.size)
    holds = patterns.random_holds({"vx": (-2.0, 2.0)}, t[-1] + 0.05, (3.5, 10.5), seed=9)
    vx_v_cmd = np.array([next(h[1] for h in reversed(holds) if h[0] <= tt) for tt in t])
    vx_v = vx_v_cmd + rng.normal(0, 0.03, t.size)
    s_ex = samples(t=t, vx=vx, pitch=pitch)
    s_val = samples(t=t, vx=vx_v, pitch=0.02 * vx_v + rng.normal(0, 0.002, t.size))
    fits = analysis.fit_all(s_ex, ["t", "vx", "pitch"], dependents=["vx", "pitch"])
    cands = analysis.validate(analysis.candidates(fits, tau=0.8), fits, s_val)
    vt = [c for c in cands if (c["dependent"], c["independent"]) == ("vx", "t")]
    assert vt and max(c["fit"]["r2"] for c in vt) > 0.95          # it does correlate on the exploration ...
    assert all(c["verdict"] == "false-dependency" for c in vt)    # ... and is discarded on validation
    pv = next(c for c in cands if (c["dependent"], c["independent"], c["role"]) == ("pitch", "vx", "selected"))
    assert pv["verdict"] == "accept" and pv["fit"]["degree"] == 1


def test_a_pair_coupled_only_through_the_command_pattern_is_a_false_dependency():
    """A combined staircase steps the forward speed and the turn rate together: turn rate 'depends' on the
    forward speed there, and not at all under independent randomized holds."""
    rng = np.random.default_rng(8)
    t, s = staircase_series(patterns.staircase_levels(-1.0, 1.0, 0.25), 4.0, 25.0)
    vx, wz = 1.5 * s + rng.normal(0, 0.03, t.size), 1.5 * s + rng.normal(0, 0.05, t.size)
    vxv, wzv = rng.uniform(-1.5, 1.5, t.size), rng.uniform(-1.5, 1.5, t.size)
    fits = analysis.fit_all(samples(vx=vx, wz=wz), ["vx", "wz"])
    cands = analysis.validate(analysis.candidates(fits, tau=0.8), fits, samples(vx=vxv, wz=wzv))
    assert cands and all(c["verdict"] == "false-dependency" for c in cands)


def test_validation_outside_the_explored_range_is_untested():
    rng = np.random.default_rng(0)
    x = rng.uniform(0, 1, 500)
    fits = analysis.fit_all(samples(vx=x, pitch=x + rng.normal(0, 0.01, 500)), ["vx", "pitch"], ["pitch"])
    cands = analysis.validate(analysis.candidates(fits), fits, samples(vx=x + 5, pitch=x + 5))
    assert cands and all(c["verdict"] == "untested" for c in cands)


# ------------------------------------------------------------------------------------------------ V and patterns
def test_variables_from_a_plan_trace_line(tmp_path):
    yaw = math.pi / 2         # facing +y: world +y velocity is forward, world -x force is to the left of... right
    line = {"t": 2.0, "t_start": 2.001, "solve_ms": 3.0, "iterations": 3, "cmd": [0.5, 0.0, 0.2],
            "cmd_ramped": [0.4, 0.0, 0.2], "gait": "trot", "period": 0.5, "phase": 0.25,
            "truth": {"p_W": [1.0, 2.0, 0.3], "rpy": [0.01, -0.02, yaw], "v_W": [0.0, 0.5, 0.0],
                      "omega_W": [0.0, 0.0, 0.2]},
            "stance": [1, 0, 0, 1], "segments": [{"dt": 0.05, "contact": [1, 0, 0, 1],
                                                  "f_W": [[-10.0, 0, 60], [0, 0, 0], [0, 0, 0], [0, 5.0, 60]]}],
            "steps_H": [None, {"k": 3, "t": 0.1, "r_hip_H": [0.06, -0.01, -0.29]}, None,
                        {"k": 5, "t": 0.2, "r_hip_H": [0.05, 0.02, -0.29]}]}
    path = tmp_path / "p.jsonl"
    path.write_text(json.dumps(dict(line, t=1.0)) + "\n" + json.dumps(line) + "\n" + '{"t": 3.0, "torn')
    s = V.load_samples([str(path)], start_s=1.5, settle_s=0.0)
    assert len(s) == 1                                     # before the start dropped, the torn line skipped
    assert s["vx"][0] == pytest.approx(0.5) and s["vy"][0] == pytest.approx(0.0, abs=1e-12)
    assert s["wz"][0] == pytest.approx(0.2) and s["roll"][0] == 0.01 and s["pitch"][0] == -0.02
    assert s["f_FR_y"][0] == pytest.approx(10.0) and s["f_FR_x"][0] == pytest.approx(0.0, abs=1e-12)
    assert s["f_BL_x"][0] == pytest.approx(5.0)
    assert math.isnan(s["r_FR_x"][0]) and s["r_FL_x"][0] == 0.06 and s["r_BL_y"][0] == 0.02
    assert (s["vx_d"][0], s["wz_d"][0], s["phase"][0], s["t"][0]) == (0.5, 0.2, 0.25, 0.5)
    assert s["cross_y"][0] == pytest.approx(-0.5 * 0.2) and s["cross_x"][0] == pytest.approx(0.0, abs=1e-12)
    old = dict(line)
    del old["steps_H"]
    path.write_text(json.dumps(old) + "\n")
    with pytest.raises(ValueError, match="older cheetah-run"):
        V.load_samples([str(path)])


def test_patterns():
    lv = patterns.staircase_levels(-2.0, 2.0, 0.4)
    assert lv[0] == 0 and max(lv) == 2.0 and min(lv) == -2.0 and lv[-1] == 0 and len(lv) == 21
    plan = patterns.exploration_plan("mini_cheetah", hold_s=4.0)
    assert set(plan) == {"forward", "lateral", "turning", "combined"}
    for g in plan.values():
        assert patterns.parse_timeline(patterns.timeline_arg(g["explore"])) == [tuple(map(float, h)) for h in
                                                                               g["explore"]]
        assert g["validate"][-1][0] < g["duration"] and g["explore"] != g["validate"]
    fw = plan["forward"]["validate"]
    assert all(-2 <= h[1] <= 2 and h[2] == 0 and h[3] == 0 for h in fw)
