"""cheetah-viewer --trace FILE.csv --plan-trace FILE.jsonl (apps/viewer/cheetahviewer/trace.py, docs/viewer.md):
a cheetah-run's trace pair replayed through the log player.  One in-process run (cheetah-run, 3 s, about 2 s
of wall time) makes the pair the module's tests share."""
import asyncio
import csv
import json
import os
import signal
import subprocess

import numpy as np
import pytest

from test_viewer import BUILD, ROOT, VIEWER, Viewer, blank, channels, collect, env, quat_to_matrix

from cheetahviewer import robot as robot_mod  # noqa: E402  (test_viewer put apps/viewer on the path)
from cheetahviewer import snapshot  # noqa: E402

CHEETAH_RUN = os.path.join(BUILD, "bin", "cheetah-run")


@pytest.fixture(scope="module")
def run_trace(tmp_path_factory):
    if not os.access(CHEETAH_RUN, os.X_OK):
        pytest.skip("no build/bin/cheetah-run")
    tmp = tmp_path_factory.mktemp("viewer_trace")
    trace, plans = str(tmp / "run.csv"), str(tmp / "plans.jsonl")
    proc = subprocess.run([CHEETAH_RUN, "--vx", "0.5", "--duration", "3", "--trace", trace, "--plan-trace", plans],
                          cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    with open(trace, newline="") as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    with open(plans) as f:
        plan_lines = [json.loads(line) for line in f if line.strip()]
    assert len(rows) > 100 and len(plan_lines) > 20
    return {"trace": trace, "plans": plans, "rows": rows, "plan_lines": plan_lines, "dir": tmp}


@pytest.fixture
def trace_viewer(run_trace):
    v = Viewer("--trace", run_trace["trace"], "--plan-trace", run_trace["plans"])
    yield v
    assert v.stop() == 0


def replay_msgs(frames):
    return [f["msg"] for f in frames if f["channel"] == "VIEWER_REPLAY"]


def seeked_frames(frames):
    """The frames a seek sent before its acknowledgement; the last of each channel is its newest at that time."""
    end = next(i for i, f in enumerate(frames) if f["channel"] == "VIEWER_REPLAY" and f["msg"].get("seeked"))
    start = max(i for i, f in enumerate(frames[:end]) if f["channel"] == "VIEWER_REPLAY" and f["msg"].get("seeking"))
    return {f["channel"]: f for f in frames[start:end]}


def test_trace_frames_carry_the_rows_and_plans(trace_viewer, run_trace):
    rows, plans = run_trace["rows"], run_trace["plan_lines"]
    t0 = rows[0]["t"]
    # A trotting row on which a plan arrived (the trace writes those besides every 5th tick).
    row = next(r for r in rows if r["t"] > 2.5 and r["solve_ms"] > 0)
    t_seek = row["t"] - t0
    frames = asyncio.run(collect(trace_viewer.url, lambda fr: any(r.get("seeked") for r in replay_msgs(fr)),
                                 send=[{"type": "replay", "action": "pause"},
                                       {"type": "replay", "action": "seek", "value": t_seek}]))
    info = frames[0]["msg"]
    assert frames[0]["channel"] == "VIEWER_INFO" and info["mode"] == "replay"
    assert info["robot"]["name"] == "mini_cheetah" and info["terrain"]["type"] == "flat"
    assert info["duration"] == pytest.approx(rows[-1]["t"] - t0)
    by = seeked_frames(frames)
    assert {"SIM_TRUTH", "STATE_ESTIMATE", "RPC_PLAN", "OPERATOR_CMD", "CONTROLLER_STATUS"} <= set(by), set(by)

    truth = by["SIM_TRUTH"]
    m = truth["msg"]
    assert truth["t"] == pytest.approx(t_seek, abs=1e-9) and m["utime"] == round(row["t"] * 1e6)
    assert m["p_W"] == [row["x"], row["y"], row["z"]] and m["v_W"] == [row["vx"], row["vy"], row["vz"]]
    assert m["contact"] == [int(row[f"contact{i}"]) for i in range(4)]
    feet = [[row[f"foot_x{i}"], row[f"foot_y{i}"], row[f"foot_z{i}"]] for i in range(4)]
    assert m["p_foot_W"] == [v for foot in feet for v in foot]
    assert m["f_foot_W"] == [row[f"{c}_true{i}"] for i in range(4) for c in ("fx", "fy", "fz")]
    # The orientation from roll, pitch, yaw; the legs from the library's inverse kinematics end on the feet.
    R = quat_to_matrix(m["quat_WB"])
    assert np.arcsin(-R[2, 0]) == pytest.approx(row["pitch"], abs=1e-9)
    assert np.arctan2(R[1, 0], R[0, 0]) == pytest.approx(row["yaw"], abs=1e-9)
    legs = np.array(truth["legs_B"])
    robot = robot_mod.Robot("mini_cheetah")
    np.testing.assert_allclose(legs, robot.leg_points_B(m["q"]), atol=1e-5)
    for leg in range(4):
        np.testing.assert_allclose(R @ legs[leg, 3] + np.array(m["p_W"]), feet[leg], atol=2e-5)
        assert m["q"][3 * leg + 2] > 0.3       # the knee bent backwards, as the robot's

    est = by["STATE_ESTIMATE"]["msg"]
    assert est["p_W"] == [row["x_est"], row["y_est"], row["z_est"]]
    assert est["rpy"] == [row["roll_est"], row["pitch_est"], row["yaw_est"]]
    cmd = by["OPERATOR_CMD"]["msg"]
    assert cmd["v_des_B"] == [row["vx_cmd"], row["vy_cmd"]] and cmd["mode"] == 3 and cmd["gait"] == "trot"

    plan = next(p for p in reversed(plans) if p["t"] <= row["t"])
    # The row's new plan is the one shown: a plan line's t is its tick's controller time, the row's the
    # simulator's after that tick's step (1 ms later).
    assert 0 <= row["t"] - plan["t"] < 2e-3 and plan["solve_ms"] == row["solve_ms"]
    pm = by["RPC_PLAN"]["msg"]
    assert by["RPC_PLAN"]["t"] == pytest.approx(plan["t"] - t0, abs=1e-9)
    assert pm["n"] == len(plan["segments"]) and pm["solve_time_ms"] == plan["solve_ms"] == row["solve_ms"]
    for k in range(pm["n"]):
        assert pm["x"][k] == plan["com_W"][k] + plan["theta"][k] + plan["v_W"][k] + plan["thetadot"][k]
        seg = plan["segments"][k]
        assert pm["dt"][k] == seg["dt"] and pm["contact"][k] == seg["contact"]
        assert pm["r_W"][k] == [v for r in seg["r_W"] for v in r] and pm["f_W"][k] == [v for f in seg["f_W"] for v in f]
        # the page draws footstep p_W = x + r_W: the plan trace's own p_W
        for leg in range(4):
            np.testing.assert_allclose(np.array(pm["x"][k][:3]) + pm["r_W"][k][3 * leg:3 * leg + 3],
                                       seg["p_W"][leg], atol=1e-5)
    status = by["CONTROLLER_STATUS"]["msg"]
    assert status["mode"] == 3 and status["gait"] == "trot" and 50 < status["rpc_rate_hz"] < 150


def test_trace_replay_plays_and_loops(trace_viewer, run_trace):
    frames = asyncio.run(collect(trace_viewer.url, lambda fr: any(r.get("looped") for r in replay_msgs(fr))
                                 and fr[-1]["channel"] == "SIM_TRUTH",
                                 timeout_s=20, send=[{"type": "replay", "action": "speed", "value": 8},
                                                     {"type": "replay", "action": "seek", "value": 2.0}]))
    reps = replay_msgs(frames)
    assert any(r.get("looped") for r in reps) and any(r["speed"] == 8.0 for r in reps)
    looped = next(i for i, f in enumerate(frames) if f["channel"] == "VIEWER_REPLAY" and f["msg"].get("looped"))
    before = [f["t"] for f in frames[:looped] if f["channel"] == "SIM_TRUTH"]
    after = [f["t"] for f in frames[looped:] if f["channel"] == "SIM_TRUTH"]
    assert before and max(before) > 2.5 and after and after[-1] < 1.0   # played to the end, then from the start


def run_viewer(*args):
    return subprocess.run([VIEWER, "--port", "0", *args], cwd=ROOT, env=env(), capture_output=True, text=True,
                          timeout=60)


def test_bad_trace_files_are_refused(run_trace, tmp_path):
    good_trace, good_plans = run_trace["trace"], run_trace["plans"]
    lines = open(good_trace).read().splitlines()
    header = lines[0].split(",")
    i = header.index("foot_x2")
    no_column = tmp_path / "no_column.csv"
    no_column.write_text("\n".join(",".join(f for j, f in enumerate(l.split(",")) if j != i) for l in lines[:50]) + "\n")
    header_only = tmp_path / "header_only.csv"
    header_only.write_text(lines[0] + "\n")
    not_number = tmp_path / "not_number.csv"
    not_number.write_text("\n".join(lines[:3] + ["x" + lines[3]]) + "\n")   # its t is "x0.016"
    fields = lines[3].split(",")
    fields[header.index("contact1")] = "nan"
    nan_flag = tmp_path / "nan_flag.csv"
    nan_flag.write_text("\n".join(lines[:3] + [",".join(fields)]) + "\n")
    plan_lines = open(good_plans).read().splitlines()
    bad_json = tmp_path / "bad.jsonl"
    bad_json.write_text("\n".join(plan_lines[:3] + ['{"t": 1.0, "segments": [', *plan_lines[3:6]]) + "\n")
    not_a_plan = tmp_path / "not_a_plan.jsonl"
    not_a_plan.write_text('{"t": 2.0}\n')
    cases = [
        (["--trace", str(no_column)], "missing column foot_x2"),
        (["--trace", str(header_only)], "no rows"),
        (["--trace", str(not_number)], "line 4"),
        (["--trace", str(nan_flag)], "line 4: contact1 not a whole number"),
        (["--trace", str(tmp_path / "absent.csv")], "absent.csv"),
        (["--trace", good_trace, "--plan-trace", str(bad_json)], "line 4 is not JSON"),
        (["--trace", good_trace, "--plan-trace", str(not_a_plan)], "line 1 is not a cheetah-run plan"),
        (["--trace", good_trace, "--plan-trace", str(header_only)], "line 1 is not JSON"),
        (["--plan-trace", good_plans], "--plan-trace goes with --trace"),
        (["--trace", good_trace, "--log", "x.lcmlog"], "one replay at a time"),
        (["--trace", good_trace, "--control"], "--control"),
    ]
    for args, message in cases:
        r = run_viewer(*args)
        assert r.returncode == 2 and message in r.stderr and "READY" not in r.stdout, (args, r.returncode, r.stderr)


def test_trace_terrain_and_robot_options(run_trace):
    """--terrain NAME as cheetah-run takes it, --scenario overriding it; the wrong robot is said."""
    async def info(v):
        return (await collect(v.url, lambda fr: bool(fr)))[0]["msg"]
    for args, kind in ((["--terrain", "stairs"], "stairs"), (["--terrain", "stairs", "--scenario", "slope"], "slope")):
        v = Viewer("--trace", run_trace["trace"], *args)
        try:
            assert asyncio.run(info(v))["terrain"]["type"] == kind
        finally:
            assert v.stop() == 0
    r = run_viewer("--trace", run_trace["trace"], "--robot", "no_such_robot")
    assert r.returncode == 1 and "no_such_robot" in r.stderr
    # The Mini Cheetah's trace drawn as the Cheetah 3: served, with a note on the mismatch.
    p = subprocess.Popen([VIEWER, "--port", "0", "--trace", run_trace["trace"], "--robot", "cheetah3"], cwd=ROOT,
                         env=env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().startswith("READY cheetah-viewer")
    finally:
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=10)
    assert p.returncode == 0 and "not look like cheetah3's" in err and "Is --robot the run's robot?" in err, err


def test_trace_page_in_headless_chromium(trace_viewer, run_trace, tmp_path):
    if snapshot.find_chromium() is None:
        pytest.skip("no chromium (scripts/setup.sh installs it)")
    out = str(tmp_path / "trace.png")
    need = ["connected", "planReceived", "stateReceived", "truthReceived", "robotBuilt", "legsDrawn",
            "footstepMarkers", "comPathPoints", "terrainBuilt"]
    t = next(r["t"] for r in run_trace["rows"] if r["t"] > 2.5) - run_trace["rows"][0]["t"]
    ok, state = asyncio.run(snapshot.snapshot(trace_viewer.url + "?t=%.3f&paused=1" % t, out, need, timeout_s=40,
                                              settle_s=1.0, width=900, height=600))
    assert ok, state
    assert state["footstepMarkers"] >= 2 and state["controllerGait"] == "trot" and not state["errors"]
    assert not blank(out)[0]
