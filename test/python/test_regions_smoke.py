"""A tiny viable-region sweep end to end (scripts/regions.py on the real cheetah-run): the naive and the full
heuristic sets, forward commands -1, 0, 1 m/s, two seeds each, then a recheck of the boundary with a third
seed; the JSON document, the report and the maps; a rerun runs nothing and --report-only gives the same
document.  About 30 s."""
import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CHEETAH_BUILD", os.path.join(ROOT, "build"))
CHEETAH_RUN = os.path.join(BUILD, "bin", "cheetah-run")
SCRIPT = os.path.join(ROOT, "scripts", "regions.py")
TINY = ["--sets", "naive,full", "--seeds", "1,2", "--planes", "vx-vy", "--max-vx", "1", "--step-vx", "1",
        "--max-vy", "0", "--max-yaw-rate", "0", "--hold", "0.5", "--recheck-seed", "3", "--quiet"]


def regions(out, *extra):
    return subprocess.run([sys.executable, SCRIPT, "--build", BUILD, "--out", out, *TINY, *extra],
                          capture_output=True, text=True, timeout=600)


@pytest.mark.skipif(not os.path.exists(CHEETAH_RUN), reason="no cheetah-run (make -j2 all)")
def test_tiny_region_sweep(tmp_path):
    out = str(tmp_path / "regions")
    p = regions(out)
    assert p.returncode == 0, p.stderr
    with open(os.path.join(out, "regions.json")) as f:
        doc = json.load(f)
    assert [s["name"] for s in doc["sets"]] == ["naive", "full"]
    for s in doc["sets"]:
        cells = {c["vx"]: c for c in s["cells"]}
        assert set(cells) == {-1.0, 0.0, 1.0}
        # trotting at 1 m/s either way is well inside both regions: every seed upright
        assert all(c["runs"] == 2 and c["upright"] == 2 for c in cells.values()), s
        assert s["vx_max"] == 1.0 and s["vy_max"] == 0 and s["area"] == 0   # a line of cells has no area
        assert doc["recheck"][s["name"]]["runs"] == 3 and doc["recheck"][s["name"]]["upright"] == 3
    assert doc["sets"][1]["heuristics"][0] == "translational_stepping" and doc["sets"][0]["heuristics"] == []
    for f in ("report.md", "regions.png", "runs/results.csv"):
        assert os.path.getsize(os.path.join(out, f)) > 0, f
    # resume: nothing left to run; the stored runs give the same document
    again = regions(out)
    assert again.returncode == 0 and "to run" not in again.stderr.replace("0 to run", ""), again.stderr
    ro = regions(out, "--report-only")
    assert ro.returncode == 0, ro.stderr
    with open(os.path.join(out, "regions.json")) as f:
        doc2 = json.load(f)
    assert [s["cells"] for s in doc2["sets"]] == [s["cells"] for s in doc["sets"]]
    assert doc2["recheck"] == doc["recheck"]


def test_bad_usage_is_refused(tmp_path):
    for bad, msg in ((["--sets", "naive,bogus"], "unknown ['bogus']"), (["--planes", "vx-vz"], "unknown ['vx-vz']"),
                     (["--seeds", "1,x"], "integers")):
        p = subprocess.run([sys.executable, SCRIPT, "--build", BUILD, "--out", str(tmp_path), *bad],
                           capture_output=True, text=True, timeout=60)
        assert p.returncode == 2 and msg in p.stderr, (bad, p.stderr)
