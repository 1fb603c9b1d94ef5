"""A tiny gain tuning end to end (scripts/gains.py on the real cheetah-run): the yaw-rate weight alone, the
forward setpoint, one seed, one log step each way; the document, the report and the weights block; a rerun runs
nothing and --report-only gives the same document; bad usage refused.  About 20 s."""
import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CHEETAH_BUILD", os.path.join(ROOT, "build"))
CHEETAH_RUN = os.path.join(BUILD, "bin", "cheetah-run")
SCRIPT = os.path.join(ROOT, "scripts", "gains.py")
TINY = ["--only", "Q_thetadot[yaw]", "--setpoints", "forward", "--seeds", "1", "--held-out-seeds", "2",
        "--steps", "1", "--passes", "1", "--duration", "2.5", "--bounds-decades", "1", "--no-fig56", "--quiet"]


def tune(out, *extra):
    return subprocess.run([sys.executable, SCRIPT, "--build", BUILD, "--out", out, *TINY, *extra],
                          capture_output=True, text=True, timeout=600)


@pytest.mark.skipif(not os.path.exists(CHEETAH_RUN), reason="no cheetah-run (make -j2 all)")
def test_tiny_tuning(tmp_path):
    out = str(tmp_path / "gains")
    p = tune(out)
    assert p.returncode == 0, p.stderr
    with open(os.path.join(out, "gains.json")) as f:
        doc = json.load(f)
    rec = doc["passes"][0]["weights"]
    assert [r["weight"] for r in rec] == ["Q_thetadot[yaw]"]
    # shipped 50, one step of sqrt(10) each way: three values scored, all upright at 1 m/s
    assert sorted(float(v) for v in rec[0]["tried"]) == pytest.approx([15.8114, 50.0, 158.114])
    assert all(0.0 < s < 1.0 for s in rec[0]["tried"].values())
    assert 0.0 < doc["score_tuned"] <= doc["score_shipped"] < 1.0
    assert doc["held_out"]["seeds"] == [2] and doc["held_out"]["score_shipped"] > 0
    assert doc["weights"]["Q_thetadot"][2] in (15.8114, 50.0, 158.114)
    assert all(doc["weights"][b] == doc["shipped"][b] for b in doc["weights"] if b != "Q_thetadot")
    for f in ("report.md", "weights.yaml", "runs/results.csv"):
        assert os.path.getsize(os.path.join(out, f)) > 0, f
    with open(os.path.join(out, "weights.yaml")) as f:
        assert f.read().startswith("weights:\n  Q_p: [")
    again = tune(out)
    assert again.returncode == 0, again.stderr
    ro = tune(out, "--report-only")
    assert ro.returncode == 0, ro.stderr
    with open(os.path.join(out, "gains.json")) as f:
        doc2 = json.load(f)
    assert doc2["passes"] == doc["passes"] and doc2["held_out"] == doc["held_out"]
    assert doc2["stability_bounds"] == doc["stability_bounds"]
    # the stability bounds: the tuned value x10 and /10, seed 1 (upright at 1 m/s both)
    tuned = doc["weights"]["Q_thetadot"][2]
    b = doc["stability_bounds"]["weights"]["Q_thetadot[yaw]"]
    assert b["down"] == [pytest.approx(tuned / 10, rel=1e-5), None] and b["up"] == [pytest.approx(tuned * 10, rel=1e-5), None]
    # every distinct run once: seed 1 at the values tried and the bounds' values, seed 2 at shipped and tuned
    seed1 = {float(v) for v in rec[0]["tried"]} | {float(f"{tuned / 10:.6g}"), float(f"{tuned * 10:.6g}")}
    held = {50.0, tuned}
    assert len([f for f in os.listdir(os.path.join(out, "runs", "jobs")) if f.endswith(".json")]) == len(seed1) + len(held)


def test_bad_usage_is_refused(tmp_path):
    for bad, msg in ((["--only", "Q_x[y]"], "unknown ['Q_x[y]']"), (["--setpoints", "sideways"], "unknown ['sideways']"),
                     (["--seeds", "1,x"], "integers"), (["--factor", "1"], "--factor > 1"),
                     (["--duration", "1.5"], "--duration")):
        p = subprocess.run([sys.executable, SCRIPT, "--build", BUILD, "--out", str(tmp_path), *bad],
                           capture_output=True, text=True, timeout=60)
        assert p.returncode == 2 and msg in p.stderr, (bad, p.stderr)
