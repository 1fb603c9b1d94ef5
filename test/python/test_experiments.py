"""scripts/experiments.py on canned data (no simulation): the experiment files load and cover the must-show
list of issue 6, bad files are refused naming file and key, criteria, verdicts, metrics derived from a trace,
the statistics over seeds and azimuths (k/K, a row with one failing run fails, median and worst run by the
row's criteria), the report and its plots from canned runs in the sweep engine's store, and the whole path
on the engine (a local Dask cluster) against a stand-in cheetah-run, with its resume."""
import json
import math
import os
import stat
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import experiments as ex  # noqa: E402

TRACE_COLS = ["t", "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "yaw_rate", "vx_cmd", "vy_cmd",
              "yaw_rate_cmd", "mode", "fallback", "solve_ms"] + [
    f"{c}{i}" for i in range(4) for c in ("fx", "fy", "fz", "stance")]
GOOD = {"fell": False, "time_to_fall_s": -1, "vx_rmse": 0.05, "vy_rmse": 0.02, "yaw_rate_rmse": 0.1,
        "max_abs_roll_deg": 1.0, "max_abs_pitch_deg": 1.5, "mean_abs_roll_deg": 0.4, "mean_abs_pitch_deg": 0.5,
        "recovered": True, "recovery_time_s": 0.8, "rpc_solves": 500, "rpc_rate_hz_median": 90.0,
        "solve_ms_median": 9.0, "solve_ms_p99": 20.0, "fallback_fraction": 0.02, "est_pos_err_m": 0.03,
        "est_vel_rmse": 0.02, "real_time_factor": 1.5, "distance_m": 4.0, "duration_s": 10.0}


def write_trace(path, rows):
    with open(path, "w") as f:
        f.write(",".join(TRACE_COLS) + "\n")
        for r in rows:
            f.write(",".join(str(r.get(c, 0.0)) for c in TRACE_COLS) + "\n")


def trot_rows(duration=6.0, dt=0.005, vx_cmd=0.0, yaw_rate_cmd=0.0):
    rows = []
    for k in range(int(duration / dt)):
        t = k * dt
        phase = (t % 0.5) < 0.25
        r = {"t": t, "z": 0.29, "vx": vx_cmd, "vx_cmd": vx_cmd, "yaw_rate_cmd": yaw_rate_cmd,
             "yaw_rate": yaw_rate_cmd, "roll": 0.01 * math.sin(20 * t), "pitch": 0.005, "mode": 3,
             "solve_ms": 8.0 + 4 * math.sin(t) if k % 2 == 0 else 0.0}
        for leg in range(4):
            st = phase if leg in (0, 3) else not phase
            r[f"stance{leg}"] = int(st)
            r[f"fz{leg}"] = 45.0 if st else 0.0
        rows.append(r)
    return rows


def drop_rows(t_touch=0.38, t_still=1.2, duration=4.0, dt=0.005):
    rows = []
    for k in range(int(duration / dt)):
        t = k * dt
        if t < t_touch:
            vz, z = -9.81 * t, 1.0 - 0.5 * 9.81 * t * t
        elif t < t_still:
            vz, z = 0.4 * math.sin(30 * t), 0.27
        else:
            vz, z = 0.0, 0.29
        rows.append({"t": t, "z": z, "vz": vz, "roll": 0.02 if t > t_still else 0.3})
    return rows


def cfg_file(tmp_path, text, name="e.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


# ----------------------------------------------------------------------------------------- the real files
def test_experiment_set_covers_the_issue():
    cfg = ex.Config(os.path.join(ROOT, ex.DEFAULT_CONFIG))
    args = {e.name: " ".join(e.args) for e in cfg.experiments}
    gaits = {e.args[e.args.index("--gait") + 1] for e in cfg.experiments if e.group == "gaits"}
    assert gaits == {"stand", "amble", "walking_trot", "trot", "running_trot", "pace", "bound", "rotary_gallop",
                     "pronk"}
    rates = {e.rate_hz for e in cfg.experiments if e.group == "rate"}
    assert {10, 20, 40, 80, "free"} <= rates
    joined = "\n".join(args.values())
    for needle in ("--timeline 0:0.5", "1.4:0:0", ":0:0:2,", "--vy 1.0", "13.5", "--drop 0.71",
                   "rough_6cm", "slippery_ramp_drop", "--terrain compliant", "--terrain shaking",
                   "--model-scale 2.0", "--model-scale 0.1", "--robot cheetah3 --gait stand",
                   "--robot cheetah3 --gait trot --vx 1.0"):
        assert needle in joined, needle
    for e in cfg.experiments:  # every scenario file exists and every gait row runs 10 s
        if "--scenario" in e.args:
            assert os.path.exists(os.path.join(ROOT, e.args[e.args.index("--scenario") + 1])), e.name
        if e.group == "gaits":  # 10 s of the gait, counted from the switch when it is entered from another
            start = float(e.args[e.args.index("--gait-at") + 1].split(":")[0]) if "--gait-at" in e.args else 0.0
            assert float(e.args[e.args.index("--duration") + 1]) - start == 10.0, e.name
            assert ("--vx 0.5" in args[e.name]) != (e.name == "gait_stand")
    turn = cfg.get("turn_2rad")
    assert {c.text for c in turn.criteria} >= {"mean_abs_roll_deg < 1", "mean_abs_pitch_deg < 1"}
    assert {"max_abs_roll_deg <= 5", "max_abs_pitch_deg <= 5"} <= {c.text for c in cfg.get("velocity_steps").criteria}
    assert "recovery_time_s <= 2.5" in {c.text for c in cfg.get("push_13.5_hip_lateral").criteria}
    for name in ("push_13.5_azimuths", "push_13.5_azimuths_10ms"):   # the standing 13.5 N s push, 8 directions
        assert cfg.get(name).azimuths == [0, 45, 90, 135, 180, 225, 270, 315], name
        assert "--push 2:13.5:" in " ".join(cfg.get(name).args)
    assert "settled_s <= 2.0" in {c.text for c in cfg.get("drop_1m").criteria}
    tests = ex.Config(os.path.join(ROOT, "config", "experiments", "closed_loop.yaml"))
    assert len(tests.experiments) >= 5


@pytest.mark.parametrize("text, key", [
    ("experiments: [{name: a, args: --gait stand, colour: red}]", "experiments[0].colour"),
    ("experiments: [{name: a, pass: ['speed > 1']}]", "experiments[0].pass[0]"),
    ("experiments: [{name: a, pass: [\"__import__('os')\"]}]", "experiments[0].pass[0]"),
    ("experiments: [{name: a, pass: ['fell.real']}]", "experiments[0].pass[0]"),
    ("experiments: [{name: a, pass: ['not fell ==']}]", "experiments[0].pass[0]"),
    ("experiments: [{name: a}, {name: a}]", "experiments[1].name"),
    ("experiments: [{name: a, args: --json}]", "experiments[0].args"),
    ("experiments: [{name: a, args: --seed 3}]", "experiments[0].args"),
    ("experiments: [{name: a, args: --gait stand, azimuths: [0, 90]}]", "experiments[0].azimuths"),
    ("experiments: [{name: a, args: --push 2:13.5:0, azimuths: [east]}]", "experiments[0].azimuths"),
    ("experiments: [{name: a, args: --push 2:13.5:0 --push 3:1:0, azimuths: [0]}]", "experiments[0].azimuths"),
    ("experiments: [{name: a, show: [speed]}]", "experiments[0].show[0]"),
    ("experiments: [{name: a, pass: not-a-list}]", "experiments[0].pass"),
    ("experiments: [{name: a, rate_hz: fast}]", "experiments[0].rate_hz"),
    ("experiments: [{name: a, settle_from_s: soon}]", "experiments[0].settle_from_s"),
    ("groups: {g: G}\nexperiments: [{name: a, group: h}]", "experiments[0].group"),
    ("experiments: [{name: a}]\nplots: {grf: {experiment: b}}", "plots.grf.experiment"),
    ("experiments: [{name: a}]\nplots: {gfr: {}}", "plots.gfr"),
    ("experiments: [{name: a, measured: yes-please}]", "experiments[0].measured"),
    ("solve_model: {base_ms: 1}\nexperiments: [{name: a}]", "solve_model"),
    ("solve_model: {base_ms: 1, per_iteration_ms: -2}\nexperiments: [{name: a}]", "solve_model"),
    ("experiment: []", "experiment"),
    ("experiments: []", "experiments"),
])
def test_bad_files_name_file_and_key(tmp_path, text, key):
    path = cfg_file(tmp_path, text)
    with pytest.raises(ex.ConfigError) as e:
        ex.Config(path)
    assert str(e.value).startswith(f"{path}: key '{key}'"), str(e.value)


def test_missing_or_broken_file(tmp_path):
    with pytest.raises(ex.ConfigError, match="cannot read"):
        ex.Config(str(tmp_path / "nope.yaml"))
    with pytest.raises(ex.ConfigError, match="not valid YAML"):
        ex.Config(cfg_file(tmp_path, "experiments: [a, {"))
    assert ex.main(["--config", str(tmp_path / "nope.yaml"), "--list"]) == 2


# ---------------------------------------------------------------------------------------------- criteria
def test_criteria():
    m = dict(GOOD, fell=True, time_to_fall_s=3.5)
    assert ex.Criterion("not fell", "k").evaluate(GOOD) == (True, "")
    ok, why = ex.Criterion("not fell", "k").evaluate(m)
    assert not ok and "fell at 3.50 s" in why
    assert ex.Criterion("max(max_abs_roll_deg, max_abs_pitch_deg) <= 1.5", "k").evaluate(GOOD)[0]
    assert not ex.Criterion("max(max_abs_roll_deg, max_abs_pitch_deg) < 1.5", "k").evaluate(GOOD)[0]
    assert ex.Criterion("est_pos_err_m <= 0.05 * distance_m", "k").evaluate(GOOD)[0]
    assert not ex.Criterion("est_pos_err_m <= 0.005 * distance_m", "k").evaluate(GOOD)[0]
    assert ex.Criterion("recovered and recovery_time_s <= 2.5", "k").evaluate(GOOD)[0]
    assert ex.Criterion("0 < abs(-vx_rmse) / 2 < 0.03 or fell", "k").evaluate(GOOD)[0]
    ok, why = ex.Criterion("settled_s <= 2", "k").evaluate(dict(GOOD, settled_s=None))
    assert not ok and "settled_s not measured" in why
    ok, why = ex.Criterion("vx_rmse <= 0.01", "k").evaluate(GOOD)
    assert "vx_rmse = 0.050 m/s" in why


# ---------------------------------------------------------------------------------------------- verdicts
def test_verdicts(tmp_path):
    cfg = ex.Config(cfg_file(tmp_path, """
experiments:
  - {name: a, pass: ["not fell", "vx_rmse <= 0.1"]}
  - {name: b, pass: []}
  - {name: c, pass: ["settled_s <= 2"]}
"""))
    a, b, c = cfg.experiments
    assert ex.evaluate(a, {"rc": 0, "metrics": GOOD})[0] == "PASS"
    status, why, m = ex.evaluate(a, {"rc": 3, "metrics": dict(GOOD, fell=True, time_to_fall_s=2.0)})
    assert status == "FAIL" and why == ["not fell (fell at 2.00 s)"]
    # A run that could not be carried out fails even though its (empty) metrics say "not fallen".
    status, why, _ = ex.evaluate(a, {"rc": 1, "metrics": dict(GOOD), "stderr": ["cheetah-run: no such robot"]})
    assert status == "FAIL" and "run error: cheetah-run: no such robot" in why[0]
    assert ex.evaluate(a, {"rc": -1, "metrics": None, "stderr": ["timed out"]})[0] == "FAIL"
    assert ex.evaluate(b, {"rc": 3, "metrics": dict(GOOD, fell=True)})[0] == "INFO"
    assert ex.evaluate(a, {"name": "a", "skipped": "needs cheetah-run --x"})[:2] == ("SKIP", ["needs cheetah-run --x"])
    assert ex.evaluate(a, None)[0] == "NOT RUN"
    trace = tmp_path / "c.csv"
    write_trace(trace, drop_rows())
    assert ex.evaluate(c, {"rc": 0, "metrics": GOOD, "trace": str(trace)})[0] == "PASS"
    write_trace(trace, drop_rows(t_still=3.5))
    assert ex.evaluate(c, {"rc": 0, "metrics": GOOD, "trace": str(trace)})[0] == "FAIL"


def test_derived_metrics_of_a_drop(tmp_path):
    path = tmp_path / "d.csv"
    write_trace(path, drop_rows(t_touch=0.38, t_still=1.2))
    d = ex.derive_metrics(ex.read_trace(str(path)))
    assert d["touchdown_s"] == pytest.approx(0.38, abs=0.01)
    assert d["settled_s"] == pytest.approx(1.2, abs=0.01)
    # Still in the air at rest is not "standing again": the height must hold for the whole window.
    write_trace(path, [r for r in drop_rows(t_touch=0.38, t_still=3.5) if r["t"] < 4.0])
    assert ex.derive_metrics(ex.read_trace(str(path)))["settled_s"] is None
    assert ex.derive_metrics(None) == {"settled_s": None, "touchdown_s": None, "max_abs_yaw_rate": None}
    assert ex.read_trace(str(tmp_path / "absent.csv")) is None


def test_max_yaw_rate_stops_at_the_fall(tmp_path):
    rows = trot_rows(duration=3.0)
    for r in rows:
        r["yaw_rate"] = -6.0 if 1.0 <= r["t"] < 1.01 else (9.0 if r["t"] >= 2.5 else 0.1)
    path = tmp_path / "y.csv"
    write_trace(path, rows)
    tr = ex.read_trace(str(path))
    assert ex.derive_metrics(tr)["max_abs_yaw_rate"] == pytest.approx(9.0)
    assert ex.derive_metrics(tr, fell_at=2.0)["max_abs_yaw_rate"] == pytest.approx(6.0)   # traced past the fall
    cfg = ex.Config(cfg_file(tmp_path, """
experiments:
  - {name: spin, args: --gait trot, pass: ["not fell"], show: [max_abs_yaw_rate]}
"""))
    plan = ex.plan_runs(cfg, cfg.experiments, str(tmp_path / "w"), 2, "usage: cheetah-run")
    assert all(r["trace"] for r in plan["spin"]["runs"])   # a derived metric shown: every run writes a trace


def test_weights_reach_every_mini_cheetah_run_only(tmp_path):
    cfg = ex.Config(cfg_file(tmp_path, """
experiments:
  - {name: mc, args: --gait trot, pass: ["not fell"]}
  - {name: mc_named, args: --robot mini_cheetah --gait trot, pass: ["not fell"]}
  - {name: c3, args: --robot cheetah3 --gait trot, pass: ["not fell"]}
"""))
    w = ex.gains.load_weights(os.path.join(ex.ROOT, "config", "rpc", "rpc.yaml"))
    w["Q_thetadot"][2] = 1.0
    plan = ex.plan_runs(cfg, cfg.experiments, str(tmp_path / "w"), 2, "usage: cheetah-run", w)
    for name in ("mc", "mc_named"):
        for r in plan[name]["runs"]:
            assert r["args"].count("--weight") == 6 and "Q_thetadot=100,100,1" in r["args"], r["args"]
    assert all("--weight" not in r["args"] for r in plan["c3"]["runs"])   # Cheetah 3 keeps its own RPC file
    plain = ex.plan_runs(cfg, cfg.experiments, str(tmp_path / "w"), 2, "usage: cheetah-run")
    assert all("--weight" not in r["args"] for p in plain.values() for r in p["runs"])
    bad = tmp_path / "bad.yaml"
    bad.write_text("weights:\n  Q_p: [1, 1, 1]\n")
    assert ex.main(["--weights", str(bad), "--list"]) == 2


def test_disturbance_times_from_flags_and_scenario(tmp_path):
    scen = tmp_path / "s.yaml"
    scen.write_text("disturbances:\n  - {time_s: 4.125, type: impulse, impulse_W: [0, 10, 0], point_B: [0.19, 0, 0]}\n")
    cfg = ex.Config(cfg_file(tmp_path, f"""
experiments:
  - {{name: a, args: --push 3:10:90 --hit 2:BL:1.5:270}}
  - {{name: b, args: --scenario {scen}}}
  - {{name: c, args: --gait trot}}
"""))
    a, b, c = cfg.experiments
    assert ex.disturbance_times(a) == [(2.0, "hit 1.5 N s on the BL shank, az 270 deg"),
                                       (3.0, "push 10 N s at the CoM, az 90 deg")]
    assert ex.disturbance_times(b) == [(4.125, "impulse [0, 10, 0] N s (world) at body point [0.19, 0, 0] m")]
    assert ex.disturbance_times(c) == []
    made, missing = ex.make_plots(ex.Config(cfg_file(tmp_path, """
experiments: [{name: c, args: --gait trot}]
plots: {push_states: {experiment: c}}
""", "p.yaml")), {}, str(tmp_path / "p"))
    assert made == [] and "no --push, --hit or scenario disturbance" in missing[0][1]


# ------------------------------------------------------------------------------------------------ report
def store_runs(work, runs_by_row):
    """Canned runs through the new path: records in the sweep engine's store (work/jobs/<key>.json) and the
    index of the rows' runs, as run_plan leaves them.  runs_by_row: {name: [run]}; a run is a dict with
    metrics (None: a failed job, with error), seed, azimuth, trace, plan_trace, load."""
    store = ex.sweep.ResultStore(str(work))
    index = {}
    for name, runs in runs_by_row.items():
        planned = []
        for i, r in enumerate(runs):
            key = f"{name}-{i}"
            failed = r.get("metrics") is None
            rc = r.get("rc", 1 if failed else (3 if r["metrics"].get("fell") else 0))
            store.save({"key": key, "kind": "cheetah-run", "args": ["--seed", str(r.get("seed", i + 1))],
                        "status": "failed" if failed else "done", "metrics": r.get("metrics"),
                        "error": r.get("error"), "version": {},
                        "attempts": [{"attempt": 1, "rc": rc, "stderr_tail": [], "wall_s": 1.0,
                                      "load_1m_start": r.get("load", 1.0)}]})
            planned.append({"seed": r.get("seed", i + 1), "azimuth": r.get("azimuth"), "key": key, "args": [],
                            "trace": r.get("trace"), "plan_trace": r.get("plan_trace")})
        index[name] = {"runs": planned}
    ex.sweep.write_json(os.path.join(str(work), ex.INDEX_NAME), index)


def canned_set(tmp_path, with_plans=False):
    cfg_path = cfg_file(tmp_path, """
groups: {basic: Basic, rate: Rates}
experiments:
  - {name: trot, group: basic, args: --gait trot --duration 6 --push 3:10:90, pass: ["not fell"], show: [vx_rmse],
     thesis: "GRFs Fig. 5-8"}
  - {name: turn, group: basic, args: --gait trot --duration 6, pass: ["mean_abs_roll_deg < 0.1"],
     show: [mean_abs_roll_deg], thesis: "0.47 deg"}
  - {name: r10, group: rate, args: --rpc-rate-hz 10 --duration 10, pass: [], show: [fell], rate_hz: 10,
     thesis: "unstable"}
  - {name: rfree, group: rate, args: --duration 10, pass: ["not fell"], show: [rpc_rate_hz_median],
     rate_hz: free}
  - {name: never, group: basic, pass: ["not fell"]}
plots:
  grf: {experiment: trot, from_s: 2.0, cycles: 3, period_s: 0.5}
  footsteps: {experiment: trot, at_vx: 0.0}
  velocity: {experiment: trot}
  turn_rate: {experiment: turn}
  solve_time: {standing: trot, trotting: turn}
  solve_rate: {group: rate}
  push_states: {experiment: trot, before_s: 0.5, after_s: 2.0}
""")
    work = tmp_path / "work"
    work.mkdir()
    runs = {}
    for name, metrics, rows in (("trot", GOOD, trot_rows()), ("turn", GOOD, trot_rows(yaw_rate_cmd=2.0)),
                                ("r10", dict(GOOD, fell=True, time_to_fall_s=2.6), None),
                                ("rfree", GOOD, None)):
        run = {"metrics": metrics, "load": 1.5}
        if rows:
            write_trace(work / f"{name}.csv", rows)
            run["trace"] = str(work / f"{name}.csv")
        if with_plans and name == "trot":
            with open(work / "trot.plans.jsonl", "w") as f:
                for k, t in enumerate((2.0, 2.1, 2.3)):
                    st = [1, 0, 0, 1] if k < 2 else [0, 1, 1, 0]
                    f.write(json.dumps({
                        "t": t, "feet_W": [[0.2, -0.1, 0], [0.2, 0.1, 0], [-0.2, -0.1, 0], [-0.2, 0.1, 0]],
                        "stance": st, "com_W": [[0.01 * j, 0, 0.29] for j in range(4)],
                        "segments": [{"dt": 0.05, "contact": [1, 1, 1, 1],
                                      "r_W": [[0.2 + 0.02 * j, -0.1, -0.29], [0.2, 0.1, -0.29],
                                              [-0.2, -0.1, -0.29], [-0.2, 0.1, -0.29]],
                                      "p_W": [[0.2 + 0.02 * j, -0.1, 0], [0.2, 0.1, 0], [-0.2, -0.1, 0],
                                              [-0.2, 0.1, 0]]} for j in range(3)]}) + "\n")
            run["plan_trace"] = str(work / "trot.plans.jsonl")
        runs[name] = [run]
    store_runs(work, runs)
    return cfg_path, work


def test_report_from_canned_runs(tmp_path):
    cfg_path, work = canned_set(tmp_path, with_plans=True)
    out, plots = tmp_path / "docs" / "results.md", tmp_path / "docs" / "plots"
    rc = ex.main(["--config", cfg_path, "--work", str(work), "--report-only", "--out", str(out),
                  "--plots", str(plots)])
    assert rc == 0
    md = out.read_text()
    assert "**2 PASS, 1 FAIL, 1 INFO, 1 NOT RUN of 5 rows.**" in md
    assert "## Basic" in md and "## Rates" in md
    row = next(line for line in md.splitlines() if line.startswith("| turn "))
    assert "0.47 deg" in row and "**FAIL** 0/1" in row and "mean roll 0.40 deg" in row
    assert "90 Hz, 9.0 ms median solve, 2% heuristics; load 1.5-1.5" in row
    assert "fell at 2.60 s" in next(line for line in md.splitlines() if line.startswith("| r10 "))
    for png in ("grf_trot.png", "footsteps.png", "velocity_tracking.png", "turn_rate_tracking.png",
                "solve_time.png", "solve_rate_stability.png", "push_states.png"):
        data = (plots / png).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", png
        assert f"](plots/{png})" in md
    assert "Not drawn" not in md
    assert ex.main(["--config", cfg_path, "--work", str(work), "--report-only", "--strict", "--out", str(out),
                    "--plots", str(plots), "--only", "turn", "--no-report"]) == 1


def test_missing_plot_data_is_named(tmp_path):
    cfg = ex.Config(cfg_file(tmp_path, """
experiments: [{name: a}]
plots: {footsteps: {experiment: a}, grf: {experiment: a}}
"""))
    made, missing = ex.make_plots(cfg, {"a": {"rc": 0, "metrics": GOOD}}, str(tmp_path / "p"))
    assert made == []
    assert dict(missing) == {
        "Predicted footsteps and CoM (Fig. 5-9)": "needs `cheetah-run --plan-trace FILE` (predicted CoM and "
                                                  "footsteps of every plan); not available in this cheetah-run",
        "Ground reaction forces over three trot cycles (Fig. 5-8)": "trace lacks data (no trace of a)"}


# -------------------------------------------------------------------------------------------------- runs
STANDIN = r"""#!/usr/bin/env python3
import os, sys
a = sys.argv[1:]
if "--help" in a:
    sys.stderr.write("usage: cheetah-run [--gait NAME] [--seed N] [--json] [--trace FILE.csv]\n")
    sys.exit(2)
with open(os.environ["STANDIN_LOG"], "a") as f:   # one line per run: what a resumed sweep must not repeat
    f.write(" ".join(a) + "\n")
if "--robot" in a:
    sys.stderr.write("cheetah-run: config/controller/x.yaml: cannot open controller file\n")
    print('{"fell": false}')
    sys.exit(1)
if "--trace" in a:
    with open(a[a.index("--trace") + 1], "w") as f:
        f.write("t,z\n0,0.29\n")
seed = int(a[a.index("--seed") + 1])
fell = "--vx" in a or ("pace" in a and seed == 2)      # the pace falls with seed 2 only
push = a[a.index("--push") + 1] if "--push" in a else "0:0:0"
az = float(push.split(":")[2])
print("starting")
print('{"fell": %s, "time_to_fall_s": %s, "vx_rmse": %g, "distance_m": 0.01, "rpc_solves": 10, '
      '"recovered": %s, "recovery_time_s": %g}'
      % ("true" if fell else "false", "2.5" if fell else "-1", 0.01 * seed, "false" if az == 90 else "true",
         -1 if az == 90 else 0.1 * seed))
sys.exit(3 if fell else 0)
"""


def test_runs_against_a_standin(tmp_path, capsys, monkeypatch):
    """The whole path on the sweep engine (a local Dask cluster): K seeds per row, azimuths, k/K verdicts,
    the stored runs and the report from them, and a rerun that runs nothing."""
    build = tmp_path / "build"
    (build / "bin").mkdir(parents=True)
    binary = build / "bin" / "cheetah-run"
    binary.write_text(STANDIN)
    binary.chmod(binary.stat().st_mode | stat.S_IXUSR)
    log = tmp_path / "runs.log"
    monkeypatch.setenv("STANDIN_LOG", str(log))
    cfg_path = cfg_file(tmp_path, """
experiments:
  - {name: stands, args: --gait stand --duration 1, pass: ["not fell", "distance_m <= 0.05"]}
  - {name: falls, args: --gait trot --vx 0.5 --duration 1, pass: ["not fell"]}
  - {name: unlucky, args: --gait pace --duration 1, pass: ["not fell"], show: [vx_rmse]}
  - {name: broken, args: --robot x --duration 1, pass: ["not fell"]}
  - {name: later, args: --gait-at 1:pace, requires: --gait-at, pass: ["not fell"]}
  - {name: pushed, args: --gait stand --duration 1 --push 1:5:0, azimuths: [0, 90], pass: ["recovered"],
     show: [recovery_time_s]}
""")
    work = tmp_path / "work"
    args = ["--build", str(build), "--config", cfg_path, "--work", str(work), "--seeds", "3"]
    rc = ex.main(args + ["--pass-lines", "--no-report"])
    assert rc == 0
    lines = sorted(capsys.readouterr().out.splitlines())
    err = "run error: exit status 1 (error): cheetah-run: config/controller/x.yaml: cannot open controller file"
    assert lines == [f"FAIL broken: 0/3 runs passed; seeds 1, 2, 3: {err}",
                     "FAIL falls: 0/3 runs passed; seeds 1, 2, 3: not fell (fell at 2.50 s)",
                     "FAIL pushed: 3/6 runs passed; az 90 seeds 1, 2, 3: recovered "
                     "(recovered = no)",
                     "FAIL unlucky: 2/3 runs passed; seed 2: not fell (fell at 2.50 s)",
                     "PASS stands",
                     "SKIP later: needs cheetah-run --gait-at"]
    ran = log.read_text().splitlines()
    # 3 seeds of 4 rows, 2 azimuths x 3 seeds of the push row, the broken row's 3 jobs retried once each.
    assert len(ran) == 3 * 4 + 6 + 3
    assert "--gait stand --duration 1 --push 1:5:90 --seed 2 --json" in ran
    assert "--gait pace --duration 1 --seed 3 --json" in ran
    # A rerun resumes: the finished jobs are taken from the store; only the failed ones run again (twice).
    assert ex.main(args + ["--pass-lines", "--no-report"]) == 0
    capsys.readouterr()
    again = log.read_text().splitlines()[len(ran):]
    assert sorted(again) == sorted(2 * [f"--robot x --duration 1 --seed {k} --json" for k in (1, 2, 3)])
    # The stored runs rebuild the report; a missing binary is one clear error.
    out = tmp_path / "r.md"
    assert ex.main(args + ["--report-only", "--out", str(out), "--plots", str(tmp_path / "p")]) == 0
    md = out.read_text()
    assert "1 PASS, 4 FAIL, 1 SKIP of 6 rows" in md
    row = next(line for line in md.splitlines() if line.startswith("| unlucky "))
    assert "vx rmse 0.020 m/s (worst 0.030 m/s)" in row and "fell 1/3 (first at 2.50 s)" in row
    assert "**FAIL** 2/3" in row
    row = next(line for line in md.splitlines() if line.startswith("| pushed "))
    assert "(az 0 3/3, az 90 0/3)" in row and "recovery 0.20 s (worst never)" in row
    assert ex.main(["--build", str(tmp_path / "none"), "--config", cfg_path, "--work", str(work)]) == 2
    assert "cheetah-run is missing" in capsys.readouterr().err


# ------------------------------------------------------------------------------------------- statistics
def test_worst_direction_follows_the_criteria(tmp_path):
    cfg = ex.Config(cfg_file(tmp_path, """
experiments:
  - {name: walk, args: --gait trot --vx 0.5, pass: ["distance_m >= 2.5", "est_pos_err_m <= 0.05 * distance_m"]}
  - {name: stand, args: --gait stand, pass: ["max(max_abs_roll_deg, max_abs_pitch_deg) <= 2", "distance_m <= 0.05"]}
  - {name: push, args: --gait stand --push 2:13.5:0, pass: ["not fell", "recovered"]}
  - {name: trot, args: --gait trot --vx 0.5, pass: ["not (vx_rmse > 0.2)", "2 >= -rpc_rate_hz_median + 50"]}
  - {name: both, args: --gait trot, pass: ["distance_m >= 1", "distance_m <= 3"]}
"""))
    walk, stand, push, trot, both = cfg.experiments
    assert ex.worse_direction(walk, "distance_m") == -1        # walked less is worse
    assert ex.worse_direction(walk, "est_pos_err_m") == +1
    assert ex.worse_direction(stand, "distance_m") == +1       # drifted more is worse
    assert ex.worse_direction(stand, "max_abs_pitch_deg") == +1
    assert ex.worse_direction(push, "distance_m") == +1        # no criterion: a robot told to stand drifts
    assert ex.worse_direction(trot, "distance_m") == -1        # no criterion: a trot walks
    assert ex.worse_direction(trot, "vx_rmse") == +1
    assert ex.worse_direction(trot, "rpc_rate_hz_median") == -1
    assert ex.worse_direction(both, "distance_m") == -1        # criteria both ways: the metric's default
    assert ex.worse_direction(push, "recovery_time_s") == +1
    assert ex.worse_direction(push, "solve_ms_p99") == +1
    assert ex.median_and_worst(walk, "distance_m", [4.0, 2.0, 3.0, 5.0]) == (3.5, 2.0)
    assert ex.median_and_worst(stand, "distance_m", [0.01, 0.04, 0.02]) == (0.02, 0.04)
    # Not recovered (None) is the worst recovery time; it is left out of the median.
    assert ex.median_and_worst(push, "recovery_time_s", [0.5, None, 0.7]) == (0.6, None)
    assert ex.median_and_worst(push, "recovery_time_s", [0.5, 0.9, 0.7]) == (0.7, 0.9)
    assert ex.median_and_worst(push, "touchdown_s", [None, None]) == (None, None)


def test_plan_over_seeds_and_azimuths(tmp_path):
    cfg = ex.Config(cfg_file(tmp_path, """
experiments:
  - {name: p, args: --gait stand --push 2:13.5:0 --duration 8, azimuths: [0, 45, 270], pass: ["not fell"]}
  - {name: d, args: --drop 0.71, pass: ["settled_s <= 2"]}
  - {name: f, args: --gait trot, pass: ["not fell"]}
  - {name: s, args: --gait-at 1:pace, requires: --gait-at}
plots: {velocity: {experiment: f}, footsteps: {experiment: f}}
"""))
    work = str(tmp_path / "w")
    plan = ex.plan_runs(cfg, cfg.experiments, work, 2, "usage: cheetah-run --plan-trace FILE")
    p = plan["p"]["runs"]
    assert [(r["seed"], r["azimuth"]) for r in p] == [(1, 0), (2, 0), (1, 45), (2, 45), (1, 270), (2, 270)]
    assert p[3]["args"] == ["--gait", "stand", "--push", "2:13.5:45", "--duration", "8", "--seed", "2", "--json"]
    assert all(r["trace"] is None for r in p)
    # A criterion on a metric derived from the trace: every run writes one.
    assert all(r["trace"] and r["args"][-3:-1] == ["--trace", r["trace"]] for r in plan["d"]["runs"])
    # A plotted row: its first run (seed 1) writes the trace and, for the footsteps, the plans.
    f1, f2 = plan["f"]["runs"]
    assert f1["trace"].endswith("f.s1.csv") and f1["plan_trace"].endswith("f.s1.plans.jsonl")
    assert "--plan-trace" in f1["args"] and f2["trace"] is None and "--trace" not in f2["args"]
    assert plan["s"] == {"skipped": "needs cheetah-run --gait-at"}
    assert len({json.dumps(r["args"]) for v in plan.values() for r in v.get("runs", [])}) == 6 + 2 + 2


def test_a_row_holds_only_when_every_run_holds(tmp_path):
    cfg_path = cfg_file(tmp_path, """
experiments:
  - {name: ok, args: --gait trot --vx 0.5, pass: ["not fell", "vx_rmse <= 0.1"], show: [vx_rmse, distance_m]}
  - {name: one_bad, args: --gait trot --vx 0.5, pass: ["not fell", "vx_rmse <= 0.1"], show: [vx_rmse]}
  - {name: one_error, args: --gait trot, pass: ["not fell"]}
  - {name: info, args: --rpc-rate-hz 10, pass: [], show: [fell]}
  - {name: partial, args: --gait trot, pass: ["not fell"]}
  - {name: same, args: --gait trot --rpc-latency-ms 10, pass: ["not fell"], show: [vx_rmse]}
""")
    cfg = ex.Config(cfg_path)
    work = tmp_path / "work"
    work.mkdir()
    runs = {
        "ok": [{"metrics": dict(GOOD, vx_rmse=v, distance_m=d)} for v, d in ((0.05, 4.0), (0.08, 3.0), (0.06, 3.5))],
        "one_bad": [{"metrics": dict(GOOD, vx_rmse=v)} for v in (0.05, 0.3, 0.06)],
        "one_error": [{"metrics": GOOD}, {"metrics": None, "error": "timed out after 260 s (killed)"},
                      {"metrics": GOOD}],
        "info": [{"metrics": dict(GOOD, fell=True, time_to_fall_s=t)} for t in (3.0, 2.2)] + [{"metrics": GOOD}],
        "partial": [{"metrics": GOOD}, {"metrics": GOOD}],
        "same": [{"metrics": GOOD}, {"metrics": dict(GOOD, solve_ms_median=3.0)}],   # solve times vary
    }
    store_runs(work, runs)
    os.remove(work / "jobs" / "partial-1.json")   # a sweep interrupted before this run finished
    index = ex.load_index(str(work))
    rows = {e.name: ex.evaluate_row(e, ex.load_runs(str(work), index, e.name)) for e in cfg.experiments}
    assert (rows["ok"]["status"], rows["ok"]["passed"], rows["ok"]["total"]) == ("PASS", 3, 3)
    assert (rows["one_bad"]["status"], rows["one_bad"]["passed"]) == ("FAIL", 2)
    assert rows["one_bad"]["reasons"] == ["seed 2: vx_rmse <= 0.1 (vx_rmse = 0.300 m/s)"]
    assert rows["one_error"]["status"] == "FAIL" and len(rows["one_error"]["carried"]) == 2
    assert rows["one_error"]["reasons"] == ["seed 2: run error: timed out after 260 s (killed)"]
    assert rows["info"]["status"] == "INFO"
    assert rows["partial"]["status"] == "NOT RUN"
    assert rows["partial"]["reasons"] == ["1 of 2 runs stored, not run: seed 2"]
    assert ex.evaluate_row(cfg.get("ok"), None)["status"] == "NOT RUN"
    out = tmp_path / "r.md"
    assert ex.main(["--config", cfg_path, "--work", str(work), "--report-only", "--out", str(out),
                    "--plots", str(tmp_path / "p")]) == 0
    md = out.read_text()
    assert "**2 PASS, 2 FAIL, 1 INFO, 1 NOT RUN of 6 rows.**" in md
    assert "vx rmse 0.050 m/s (the same in all 2 runs)" in next(r for r in md.splitlines() if r.startswith("| same "))
    line = {r.split(" | ")[0][2:]: r for r in md.splitlines() if r.startswith("| ")}
    assert "vx rmse 0.060 m/s (worst 0.080 m/s), distance 3.50 m (worst 3.00 m)" in line["ok"]
    assert "**PASS** 3/3" in line["ok"]
    assert "vx rmse 0.060 m/s (worst 0.300 m/s)" in line["one_bad"] and "**FAIL** 2/3" in line["one_bad"]
    assert "fell 2/3 (first at 2.20 s)" in line["info"] and "INFO (3 runs)" in line["info"]
    assert ex.main(["--config", cfg_path, "--work", str(work), "--report-only", "--strict", "--no-report",
                    "--only", "ok"]) == 0
    assert ex.main(["--config", cfg_path, "--work", str(work), "--report-only", "--strict", "--no-report",
                    "--only", "one_bad"]) == 1


def test_solve_model_goes_to_rows_that_neither_force_nor_measure(tmp_path):
    cfg = ex.Config(cfg_file(tmp_path, """
solve_model: {base_ms: 1.5, per_iteration_ms: 0.75}
experiments:
  - {name: m, args: --gait trot}
  - {name: f, args: --gait trot --rpc-latency-ms 20}
  - {name: r, args: --gait trot --rpc-rate-hz 0, measured: true}
"""))
    plan = ex.plan_runs(cfg, cfg.experiments, str(tmp_path / "w"), 1, "usage: cheetah-run")
    args = {k: v["runs"][0]["args"] for k, v in plan.items()}
    assert args["m"][args["m"].index("--rpc-solve-model") + 1] == "1.5:0.75"
    assert "--rpc-solve-model" not in args["f"] and "--rpc-solve-model" not in args["r"]
    text = ex.solve_time_text(cfg, "0.5-1.0")
    assert "1.5 ms + 0.75 ms per IPOPT iteration" in text and "0.5-1.0" in text
