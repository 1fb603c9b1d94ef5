"""The embedding of thesis Fig. 4-2 (python/cheetahrpc/extraction/embed.py) on synthetic plans whose feet are placed
exactly by known heuristic parameters, the way the controller places them (rpc/problem_builder.cpp:
heuristic_footstep_W) and the plan trace records them (apps/run/experiment.cpp: steps_H): the pipeline's fits
and the mapping recover the parameters; a relation that is not accepted keeps the base file's value; the written
file is a heuristics file the C++ loader accepts.  No simulation (a few seconds)."""
import math
import os
import sys

import numpy as np
import pytest
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CHEETAH_BUILD", os.path.join(ROOT, "build"))
sys.path.insert(0, os.path.join(ROOT, "python"))
from cheetahrpc.extraction import analysis, embed, thesis, variables as V  # noqa: E402

MINI_ROBOT = os.path.join(ROOT, "config", "robots", "mini_cheetah.yaml")
MINI_HEUR = os.path.join(ROOT, "config", "heuristics", "mini_cheetah.yaml")
PERIOD = 0.5
TRUTH = {"a1": (0.097, 0.088), "a0": (0.012, -0.006), "gain": 0.141, "hs": (0.041, 0.034),
         "roll": (-0.031, 0.004), "pitch": (0.029, -0.011), "periodic_pitch": (0.008, 2.4),
         "height": (-0.006, 0.011, 0.013)}   # a2, a1, a0 relative to the commanded height


def rot_rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return Rz @ Ry @ Rx, Rz


def fake_plans(holds, hold_s, rng, hips, height_des, rate_hz=40.0):
    """Plan-trace lines of a trot under the command holds [(vx, vy, wz)], each foot at the controller's
    heuristic footstep for the COMMANDED velocity and yaw rate; the state is the commanded one plus noise."""
    lines, t, yaw = [], 1.5, 0.3
    for cmd in holds:
        vx_d, vy_d, wz_d = cmd
        for _ in range(int(hold_s * rate_hz)):
            t += 1.0 / rate_hz
            phase = (t / PERIOD) % 1.0
            vx, vy, wz = vx_d + rng.normal(0, 0.01), vy_d + rng.normal(0, 0.01), wz_d + rng.normal(0, 0.01)
            yaw += wz / rate_hz
            roll = TRUTH["roll"][0] * vy + TRUTH["roll"][1] + rng.normal(0, 0.001)
            b, d = TRUTH["periodic_pitch"]
            pitch = TRUTH["pitch"][0] * vx + TRUTH["pitch"][1] + (b * math.sin(4 * math.pi * phase + d) if vx_d > 0
                                                                  else 0.0) + rng.normal(0, 0.0005)
            a2, a1, a0 = TRUTH["height"]
            pz = height_des + a2 * vx ** 2 + a1 * vx + a0 + rng.normal(0, 0.001)
            R, Rz = rot_rpy(roll, pitch, yaw)
            p = np.array([10.0 + t, -3.0, pz])
            steps = []
            for leg in V.LEGS:
                hx, hy = hips[leg]
                hip_B = np.array([hx, hy, 0.0])
                step_H = np.array([TRUTH["a1"][0] * vx_d + TRUTH["a0"][0], TRUTH["a1"][1] * vy_d + TRUTH["a0"][1], 0.0])
                step_H += TRUTH["gain"] * wz_d * np.array([-hy, hx, 0.0])
                step_H += np.array([TRUTH["hs"][0] * vy_d * wz_d, -TRUTH["hs"][1] * vx_d * wz_d, 0.0])
                on_ground = R @ hip_B
                on_ground[2] = 0.0
                foot = p + on_ground + Rz @ step_H
                foot[2] = 0.0
                foot[:2] += rng.normal(0, 0.001, 2)
                hip_W = p + R @ hip_B
                steps.append({"k": 3, "t": 0.1, "r_hip_H": list(Rz.T @ (foot - hip_W))})
            v_W = Rz @ np.array([vx, vy, 0.0])
            lines.append({"t": t, "period": PERIOD, "phase": phase, "cmd": list(cmd), "steps_H": steps,
                          "truth": {"p_W": list(p), "rpy": [roll, pitch, yaw], "v_W": list(v_W),
                                    "omega_W": [0.0, 0.0, wz]}})
    return lines


def staircase(top, step):
    n = int(round(top / step))
    up = [i * step for i in range(n + 1)]
    return up + [top - i * step for i in range(1, 2 * n + 1)] + [-top + i * step for i in range(1, n + 1)]


GROUPS = {"forward": ("vx", 1.6, 0.4), "lateral": ("vy", 1.0, 0.25), "turning": ("wz", 2.0, 0.4)}
DEPS = {"forward": [f"r_{l}_x" for l in V.LEGS] + ["pz", "pitch", "roll"],
        "lateral": [f"r_{l}_y" for l in V.LEGS] + ["roll"],
        "turning": [f"r_{l}_{c}" for l in V.LEGS for c in "xy"],
        "combined": [f"r_{l}_{c}" for l in V.LEGS for c in "xy"]}


def holds_of(var, levels):
    i = {"vx": 0, "vy": 1, "wz": 2}[var]
    return [tuple(lv if j == i else 0.0 for j in range(3)) for lv in levels]


@pytest.fixture(scope="module")
def extraction():
    rng = np.random.default_rng(7)
    hips, height_des = embed.robot_geometry(MINI_ROBOT)
    results = {}
    for g in ("forward", "lateral", "turning", "combined"):
        if g == "combined":
            ex = [(rng.uniform(-1.2, 1.2), rng.uniform(-0.5, 0.5), rng.uniform(-1.2, 1.2)) for _ in range(20)]
            va = [(rng.uniform(-1.2, 1.2), rng.uniform(-0.5, 0.5), rng.uniform(-1.2, 1.2)) for _ in range(20)]
            ind = ["cross_x", "cross_y", "vx", "vy", "wz"]
        else:
            var, top, step = GROUPS[g]
            ex = holds_of(var, staircase(top, step))
            va = holds_of(var, list(rng.uniform(-top, top, len(ex))))
            ind = [var, "phase"]
        s_ex = V.samples_from_plans(fake_plans(ex, 4.0, rng, hips, height_des)).steady_only()
        s_val = V.samples_from_plans(fake_plans(va, 4.0, rng, hips, height_des)).steady_only()
        fits = analysis.fit_all(s_ex, DEPS[g] + ind, DEPS[g], sines=False)
        results[g] = {"fits": fits, "candidates": [], "s_ex": s_ex, "s_val": s_val}
    rows = thesis.check(results, analysis.DEFAULTS)
    info = {"embedded_turning": thesis.embedded_turning_check(results), "options": dict(analysis.DEFAULTS)}
    entries = embed.map_parameters(results, rows, info, hips, height_des, dict(analysis.DEFAULTS))
    return {e["block"] + "." + e["key"] + ("" if e["index"] is None else f"[{e['index']}]"): e for e in entries}


def test_hips_are_where_a_vertical_leg_stands():
    hips, height = embed.robot_geometry(MINI_ROBOT)
    assert hips["FR"] == pytest.approx((0.19, -0.115)) and hips["BL"] == pytest.approx((-0.19, 0.115))
    assert height == 0.29


def test_turning_gain_is_the_least_squares_fit_over_the_lever_arms():
    hips = {"FR": (0.19, -0.115), "FL": (0.19, 0.115)}
    slopes = {("FR", "x"): 0.115 * 0.1, ("FR", "y"): 0.19 * 0.1, ("FL", "x"): -0.115 * 0.1, ("FL", "y"): 0.19 * 0.1}
    gain, per_leg = embed.turning_gain(slopes, hips)
    assert gain == pytest.approx(0.1) and all(v == pytest.approx(0.1) for v in per_leg.values())


def test_footstep_parameters_are_recovered_from_the_feet_they_placed(extraction):
    e = extraction
    for name, want, tol in (("translational_stepping.a1[0]", TRUTH["a1"][0], 0.002),
                            ("translational_stepping.a1[1]", TRUTH["a1"][1], 0.002),
                            ("translational_stepping.a0[0]", TRUTH["a0"][0], 0.001),
                            ("translational_stepping.a0[1]", TRUTH["a0"][1], 0.001),
                            ("in_place_turning.gain", TRUTH["gain"], 0.002),
                            ("high_speed_turning.a1[0]", TRUTH["hs"][0], 0.003),
                            ("high_speed_turning.a1[1]", TRUTH["hs"][1], 0.003)):
        assert e[name]["accepted"], (name, e[name])
        assert e[name]["value"] == pytest.approx(want, abs=tol), (name, e[name]["value"], want)


def test_body_parameters_are_recovered_relative_to_the_commanded_height(extraction):
    e = extraction
    for name, want, tol in (("orientation_compensation.a1[0]", TRUTH["roll"][0], 0.002),
                            ("orientation_compensation.a0[0]", TRUTH["roll"][1], 0.001),
                            ("orientation_compensation.a1[1]", TRUTH["pitch"][0], 0.002),
                            ("orientation_compensation.a0[1]", TRUTH["pitch"][1], 0.001),
                            ("height_compensation.a2", TRUTH["height"][0], 0.001),
                            ("height_compensation.a1", TRUTH["height"][1], 0.001),
                            ("height_compensation.a0", TRUTH["height"][2], 0.001),
                            ("periodic_orientation.b1[1]", TRUTH["periodic_pitch"][0], 0.0005),
                            ("periodic_orientation.d1[1]", TRUTH["periodic_pitch"][1], 0.05),
                            ("periodic_orientation.c1[1]", 4 * math.pi, 1e-9)):
        assert e[name]["accepted"], (name, e[name])
        assert e[name]["value"] == pytest.approx(want, abs=tol), (name, e[name]["value"], want)
    # No periodic roll in the data: not accepted, so the base value stays.
    assert not e["periodic_orientation.b1[0]"]["accepted"]


def test_written_file_keeps_what_was_not_accepted_and_says_so(extraction, tmp_path):
    entries = list(extraction.values())
    # Reject the lateral stepping (as a validation that failed would): its values stay the base file's.
    for name in ("translational_stepping.a1[1]", "translational_stepping.a0[1]"):
        extraction[name] = dict(extraction[name], accepted=False, why="verdict not-general")
    entries = list(extraction.values())
    out = tmp_path / "heuristics.extracted.yaml"
    text, prov = embed.write_heuristics(str(out), MINI_HEUR, entries, {"out_dir": "synthetic"}, ROOT)
    doc = yaml.safe_load(text)
    base = yaml.safe_load(open(MINI_HEUR))
    assert set(doc) == set(base) | {"provenance"}
    assert doc["translational_stepping"]["a1"][0] == pytest.approx(TRUTH["a1"][0], abs=0.002)
    assert doc["translational_stepping"]["a1"][1] == base["translational_stepping"]["a1"][1]
    assert doc["translational_stepping"]["a1"][2] == base["translational_stepping"]["a1"][2]
    assert doc["capture_point"] == base["capture_point"]
    assert doc["periodic_orientation"]["b1"][0] == base["periodic_orientation"]["b1"][0]
    line = next(ln for ln in text.splitlines() if ln.startswith("  a1: [") and "x: 0.125 ->" in ln)
    assert "y: kept 0.125 (verdict not-general" in line and "forward" in line and "R² " in line, line
    p = doc["provenance"]
    assert p["commit"] and p["date"] and p["base_file"]["path"] == "config/heuristics/mini_cheetah.yaml"
    assert p["parameters"]["translational_stepping.a1[1]"]["replaced"] is False
    assert "translational_stepping.a1[0]" in p["replaced"]


def test_written_file_is_one_the_controller_loads(extraction, tmp_path):
    lib = os.path.join(BUILD, "lib", "libcheetahrpc.so.0")
    if not os.path.exists(lib):
        pytest.skip(f"needs {lib} (make)")
    os.environ.setdefault("CHEETAHRPC_LIB", lib)
    import cheetahrpc
    out = tmp_path / "extracted.yaml"
    embed.write_heuristics(str(out), MINI_HEUR, list(extraction.values()), {"out_dir": "synthetic"}, ROOT)
    cheetahrpc.Rpc(robot_file=MINI_ROBOT, heuristics_file=str(out)).close()
    bad = tmp_path / "bad.yaml"
    bad.write_text(out.read_text().replace("provenance:", "provenence:"))
    with pytest.raises(cheetahrpc.CheetahError, match="provenence"):
        cheetahrpc.Rpc(robot_file=MINI_ROBOT, heuristics_file=str(bad))
