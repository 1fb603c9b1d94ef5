"""The viable-region sweep's logic (python/cheetahrpc/regions.py) on a made-up robot: the grid, the growth from
standing ring by ring, a cell's verdict over seeds, the maximum commands, the areas and their gain, the recheck
of the boundary, the JSON document and the maps.  No simulation: the runs are a function of the command."""
import json
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
from cheetahrpc import regions, sweep  # noqa: E402

STEPS = {"vx": 0.5, "vy": 0.6, "yaw_rate": 0.9}
OPTS = dict(regions.DEFAULTS, seeds=(1, 2, 3))
LIMITS = (1.0, 4.0, 3.5, 4.5)


def arg(args, name):
    return float(args[args.index(name) + 1])


def fake_robot(reach, unlucky=()):
    """A run stays upright when its command is inside an ellipsoid of semi-axes reach[set] (vx, vy, yaw rate);
    `unlucky` lists (set heuristics, vx, seed) that fall anyway.  Records every run asked for."""
    asked = []

    def run_stage(stage):
        out = {}
        for key, args in stage:
            asked.append(key)
            h = args[args.index("--heuristics") + 1]
            rx, ry, rw = reach[h]
            vx, vy, w = arg(args, "--vx"), arg(args, "--vy"), arg(args, "--yaw-rate")
            seed = int(args[args.index("--seed") + 1])
            inside = (vx / rx) ** 2 + (vy / ry) ** 2 + (w / rw) ** 2 <= 1.0 + 1e-9
            out[key] = inside and (h, vx, seed) not in unlucky
        return out
    return run_stage, asked


def make(full=False, sets=None, planes=regions.PLANES):
    sets = sets or [regions.SETS[0], regions.SETS[-1]]
    return regions.Sweep("mini_cheetah", regions.Grid(STEPS), sets, OPTS, LIMITS, full=full, planes=planes)


FULL = ",".join(regions.HEURISTICS)
REACH = {"none": (1.5, 1.2, 1.8), FULL: (3.0, 1.8, 3.6)}


def test_axis_values_reach_the_limit_exactly():
    assert regions.axis_values(3.5, 0.5) == [0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5]
    assert regions.axis_values(2.4, 1.0) == [0, 1.0, 2.0, 2.4]
    assert regions.axis_values(0.0, 1.0) == [0]
    with pytest.raises(ValueError):
        regions.axis_values(1.0, 0.0)


def test_grid_has_no_negative_zero_and_the_thesis_ranges():
    g = regions.Grid(STEPS)
    assert g.values["vy"][0] == 0.0 and str(g.values["vy"][0]) == "0.0"
    assert max(g.values["vx"].values()) == 3.5 and min(g.values["vx"].values()) == -3.5
    assert max(g.values["vy"].values()) == 2.4 and max(g.values["yaw_rate"].values()) == 4.5
    assert len(g.cells(("vx", "vy"))) == 15 * 9


def test_run_arguments_ramp_then_hold():
    cmd = {"vx": 2.0, "vy": 0.0, "yaw_rate": 4.0}
    a = regions.run_args("mini_cheetah", cmd, (), 7, OPTS, 1.0, 4.0)
    # the ramp: 2 m/s at 1 m/s^2 (longer than 4 rad/s at 4 rad/s^2), after the 1.5 s start, then the hold
    assert arg(a, "--duration") == pytest.approx(1.5 + 2.0 + OPTS["hold_s"])
    assert a[a.index("--heuristics") + 1] == "none" and a[a.index("--seed") + 1] == "7"
    assert "--rpc-solve-model" in a and "--json" in a


def test_growth_runs_only_inside_and_one_ring_beyond():
    sw = make()
    run, asked = fake_robot(REACH)
    regions.grow(sw, run)
    doc = regions.summarize(sw)
    naive, full = doc["sets"]
    assert (naive["vx_max"], naive["vy_max"], naive["yaw_rate_max"]) == (1.5, 1.2, 1.8)
    assert (full["vx_max"], full["vy_max"], full["yaw_rate_max"]) == (3.0, 1.8, 3.6)
    assert full["area_gain"]["vx-vy"] > 2.0 and naive["area_gain"]["vx-vy"] == 1.0
    # nothing asked twice; no cell of the naive set two rings beyond its boundary
    assert len(asked) == len(set(asked))
    naive_cmds = {k[1] for k in asked if k[0] == "naive"}
    assert (3.5, 0.0, 0.0) not in naive_cmds and (2.0, 0.0, 0.0) in naive_cmds
    # a fallen cell got its first seed only
    fallen = [c for c in naive["cells"] if c["runs"] and not c["upright"]]
    assert fallen and all(c["runs"] == 1 for c in fallen)
    viable = [c for c in naive["cells"] if c["runs"] == 3 and c["upright"] == 3]
    assert {"vx": 1.5, "vy": 0.0, "yaw_rate": 0.0} in [{k: c[k] for k in ("vx", "vy", "yaw_rate")} for c in viable]
    # the full grid run asks every cell with every seed
    sw2 = make(full=True)
    run2, asked2 = fake_robot(REACH)
    regions.grow(sw2, run2)
    n_cmd = len({(c["vx"], c["vy"], c["yaw_rate"]) for s in regions.summarize(sw2)["sets"][:1] for c in s["cells"]})
    assert len(asked2) == 2 * 3 * n_cmd
    assert regions.summarize(sw2)["sets"][0]["vx_max"] == 1.5


def test_one_unlucky_seed_makes_a_cell_not_viable_and_stops_the_axis():
    sw = make()
    run, _ = fake_robot(REACH, unlucky={(FULL, 1.0, 2)})   # every cell at vx 1.0 falls in seed 2
    regions.grow(sw, run)
    full = regions.summarize(sw)["sets"][1]
    assert full["vx_max_pos"] == 0.5 and full["vx_max_neg"] == 3.0 and full["vx_max"] == 3.0
    cell = next(c for c in full["cells"] if (c["vx"], c["vy"], c["yaw_rate"]) == (1.0, 0.0, 0.0))
    assert cell["runs"] == 3 and cell["upright"] == 2


def test_area_is_the_boxes_of_the_viable_cells():
    g = regions.Grid(STEPS)
    assert g.cell_width("vx", 0) == pytest.approx(0.5)
    assert g.cell_width("vx", 7) == pytest.approx(0.5)        # the outermost value: half a step either side
    sw = make(sets=[regions.SETS[0]], planes=[("vx", "vy")])
    run, _ = fake_robot({"none": (0.5, 0.6, 1.0)})
    regions.grow(sw, run)
    # viable: the origin and its 4 axis neighbours (the diagonals are outside the ellipse)
    assert regions.summarize(sw)["sets"][0]["areas"]["vx-vy"] == pytest.approx(5 * 0.5 * 0.6)


def test_recheck_reruns_the_boundary_with_a_new_seed():
    sw = make(sets=[regions.SETS[0]])
    run, _ = fake_robot({"none": (1.0, 0.6, 0.9)})
    regions.grow(sw, run)
    jobs = regions.recheck_jobs(sw, 101)
    assert jobs and all(j[2][j[2].index("--seed") + 1] == "101" for j in jobs)
    cmds = [(j[1]["vx"], j[1]["vy"], j[1]["yaw_rate"]) for j in jobs]
    assert (1.0, 0.0, 0.0) in cmds and (0.0, 0.0, 0.0) not in cmds   # the standing cell is inside
    results = {tuple(sweep.job_args(j[2])): j[1]["vx"] < 1.0 for j in jobs}   # the cells at vx 1.0 fall now
    rc = regions.recheck_summary(jobs, results, 101)["naive"]
    assert rc["runs"] == len(jobs) and rc["fell"] and rc["upright"] == len(jobs) - len(rc["fell"])
    with pytest.raises(ValueError):
        regions.recheck_jobs(sw, 2)


def test_document_report_and_maps(tmp_path):
    sw = make()
    run, _ = fake_robot(REACH)
    regions.grow(sw, run)
    doc = regions.summarize(sw)
    doc["recheck"] = {}
    text = json.dumps(doc)
    back = json.loads(text)
    for s in back["sets"]:
        assert {"name", "heuristics", "cells", "vx_max", "vy_max", "yaw_rate_max", "area"} <= set(s)
        assert all({"vx", "vy", "yaw_rate", "runs", "upright"} <= set(c) for c in s["cells"])
    md = regions.report_md(doc, {"runs": 10, "host": "h", "wall_s": 60, "commit": "abc"})
    assert "| naive | none (4.20) | 1.5 (1.5/1.5) |" in md and "thesis full" in md
    png = tmp_path / "m.png"
    regions.plot_maps(doc, str(png))
    assert png.stat().st_size > 10000
