"""The heuristic extraction end to end on a small exploration (scripts/extract.py's pipeline): two short
cheetah-run runs on the sweep engine (a forward staircase and randomized holds, 13.5 s each), a handful of
variables of V fitted, the report, its JSON and PNGs; the footstep's dependency on the forward speed is found
and validated, the speed's dependency on time is flagged; a rerun runs nothing and reuses the fits.  About 60 s."""
import json
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CHEETAH_BUILD", os.path.join(ROOT, "build"))
CHEETAH_RUN = os.path.join(BUILD, "bin", "cheetah-run")
sys.path.insert(0, os.path.join(ROOT, "python"))
from cheetahrpc.extraction import patterns, pipeline  # noqa: E402

VARS = ["vx", "pitch", "roll", "pz", "r_FR_x", "r_FL_x", "vx_d", "phase", "t"]
KEYS = {"dependent", "independent", "model", "degree", "params", "r2_explore", "r2_validate", "verdict"}


def small_plan():
    ex = patterns.staircase("vx", -1.0, 1.0, 0.5, 1.5)
    T = patterns.duration(ex, 1.5)
    return {"forward": {"explore": ex, "validate": patterns.random_holds({"vx": (-1.0, 1.0)}, T, (1.0, 2.5), seed=3),
                        "duration": T, "varied": ["vx"]}}


@pytest.mark.skipif(not os.path.exists(CHEETAH_RUN), reason="no cheetah-run (make -j2 all)")
def test_small_extraction_end_to_end(tmp_path):
    out = str(tmp_path / "extract")
    kw = dict(names=VARS, settle_s=0.6, jobs=1, procs=1, progress=False, plan=small_plan())
    res = pipeline.extract("mini_cheetah", out, CHEETAH_RUN, ROOT, **kw)
    assert res["summary"]["executed"] == 2 and res["summary"]["failed"] == 0
    for f in ("report.md", "candidates.json", "png/heatmap_forward_linear.png", "png/heatmap_forward_selected.png",
              "png/heatmap_forward_truncated.png", "png/relationships_forward.png", "png/relation_step_x_vx.png",
              "png/relation_false_dep.png", "png/relation_overfit.png"):
        assert os.path.getsize(os.path.join(out, f)) > 0, f
    with open(os.path.join(out, "candidates.json")) as f:
        doc = json.load(f)
    assert doc["candidates"] and all(KEYS <= set(c) for c in doc["candidates"])
    by = {(c["dependent"], c["independent"], c["role"]): c for c in doc["candidates"]}
    step = by[("r_FR_x", "vx", "selected")]
    assert step["model"] == "poly" and step["degree"] == 1 and step["verdict"] == "accept"
    assert step["r2_explore"] > 0.9 and step["r2_validate"] > 0.9
    assert 0.05 < step["params"]["a"][1] < 0.2          # [s]: about T_stance / 2 = 0.125
    assert all(c["verdict"] in ("false-dependency", "suspect-time") for c in doc["candidates"]
               if c["independent"] == "t")
    rows = {r["key"]: r for r in res["rows"]}
    assert rows["false_dep"]["r2_explore"] > 0.9 and rows["false_dep"]["verdict"] == "false-dependency"
    with open(os.path.join(out, "report.md")) as f:
        md = f.read()
    assert "## Table 4.1 relations" in md and "| `r_FR_x` | `vx` | selected | poly | 1 |" in md
    # Resume: the runs come from the engine's store, the fits from the cache (no fit file written again; a
    # count, not a timing: this machine's wall time swings 2-3x).
    fits_dir = os.path.join(out, "fits")
    cached = {f: os.stat(os.path.join(fits_dir, f)).st_mtime_ns for f in os.listdir(fits_dir)}
    assert cached
    again = pipeline.extract("mini_cheetah", out, CHEETAH_RUN, ROOT, **kw)
    assert again["summary"]["executed"] == 0 and again["summary"]["skipped"] == 2
    assert {f: os.stat(os.path.join(fits_dir, f)).st_mtime_ns for f in os.listdir(fits_dir)} == cached
    assert {r["key"]: r["r2_explore"] for r in again["rows"]} == {r["key"]: r["r2_explore"] for r in res["rows"]}
