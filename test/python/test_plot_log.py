"""scripts/plot_log.py and scripts/run_summary.py on a log synthesized with the generated Python types:
the plots are written and hold the logged values, and replaying the log with lcm-logplayer into the tools'
live mode gives the same series and the same summary as reading the file."""
import json
import math
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPTS = os.path.join(ROOT, "scripts")
DURATION_S = 2.0


def synthesize_log(path):
    """2 s of a trot at 0.5 m/s: truth 100 Hz, command 50 Hz, plans 25 Hz, status 10 Hz, plus other traffic."""
    import lcm
    from cheetah import (controller_status_t, imu_t, operator_command_t, rpc_plan_t, sim_truth_t)
    log = lcm.EventLog(path, "w", overwrite=True)
    t0_us = 1_700_000_000_000_000
    events = []
    for k in range(int(DURATION_S * 100)):
        t = k * 0.01
        m = sim_truth_t()
        m.utime = k * 10000
        vx = 0.5 if t >= 0.5 else 0.0
        m.p_W = [0.5 * max(0.0, t - 0.5), 0.0, 0.28]
        m.quat_WB = [1.0, 0.0, 0.0, 0.0]
        m.v_W = [vx + 0.02 * math.sin(20 * t), 0.0, 0.0]
        m.omega_B = [0.0, 0.0, 0.01]
        m.real_time_factor = 1.0
        events.append((t, "SIM_TRUTH", m.encode()))
        imu = imu_t()
        imu.utime, imu.quat_WB = m.utime, [1.0, 0.0, 0.0, 0.0]
        events.append((t + 0.001, "SIM_IMU", imu.encode()))
    for k in range(int(DURATION_S * 50)):
        t = k * 0.02
        c = operator_command_t()
        c.utime, c.seq, c.gait = t0_us + int(t * 1e6), k, "trot"
        c.mode = 3 if t >= 0.2 else 1
        c.v_des_B = [0.5 if t >= 0.5 else 0.0, 0.0]
        events.append((t + 0.002, "OPERATOR_CMD", c.encode()))
    for k in range(int(DURATION_S * 25)):
        t = k * 0.04
        p = rpc_plan_t()
        p.utime, p.n = k * 40000, 2
        p.dt = [0.03, 0.03]
        p.x = [[0.0] * 12 for _ in range(2)]
        p.contact = [[1, 0, 0, 1], [0, 1, 1, 0]]
        p.r_W = [[0.0] * 12 for _ in range(2)]
        fz = [40.0 + k, 0.0, 0.0, 40.0 + k]
        p.f_W = [[v for leg in range(4) for v in (3.0, 4.0, fz[leg])], [0.0] * 12]
        p.solve_time_ms, p.iterations = 5.0 + k % 3, 7 + k % 2
        events.append((t + 0.003, "RPC_PLAN", p.encode()))
    for k in range(int(DURATION_S * 10)):
        t = k * 0.1
        s = controller_status_t()
        s.utime, s.mode, s.gait = k * 100000, 3 if t >= 0.2 else 1, "trot"
        s.loop_period_us_mean, s.rpc_rate_hz, s.solve_ms_median = 1000.0, 25.0, 6.0
        s.deadline_misses, s.leg_ok, s.message = k // 5, [1, 1, 1, 1], "ok"
        events.append((t + 0.004, "CONTROLLER_STATUS", s.encode()))
    events.append((1.0, "SIM_TRUTH", b"corrupt"))  # one undecodable message, counted and skipped
    for t, ch, data in sorted(events, key=lambda e: e[0]):
        log.write_event(t0_us + int(t * 1e6), ch, data)
    log.close()
    return 25 * DURATION_S


def run_tool(*args, **kw):
    return subprocess.run([sys.executable] + list(args), cwd=ROOT, capture_output=True, text=True, timeout=120, **kw)


def is_png(path):
    with open(path, "rb") as f:
        return f.read(8) == b"\x89PNG\r\n\x1a\n" and os.path.getsize(path) > 5000


@pytest.fixture
def log_file(tmp_path):
    path = str(tmp_path / "run.lcmlog")
    synthesize_log(path)
    return path


def test_plots_from_log_hold_the_logged_values(log_file, tmp_path):
    out = run_tool(os.path.join(SCRIPTS, "plot_log.py"), log_file, "--out", str(tmp_path / "plots"),
                   "--dump-json", str(tmp_path / "series.json"))
    assert out.returncode == 0, out.stderr
    for name in ("forces.png", "tracking.png", "solve_times.png"):
        assert is_png(str(tmp_path / "plots" / name)), name
    s = json.load(open(tmp_path / "series.json"))
    assert len(s["plan_t"]) == 50 and len(s["truth_t"]) == 200 and len(s["cmd_t"]) == 100
    assert len(s["status_t"]) == 20
    assert [f[0] for f in s["plan_fz"]] == [40.0 + k for k in range(50)]
    assert all(abs(f[1] - 5.0) < 1e-12 for f in s["plan_fxy"])  # hypot(3, 4) on every leg
    assert s["plan_solve_ms"][:3] == [5.0, 6.0, 7.0]
    assert max(s["cmd_vx"]) == 0.5
    assert abs(s["truth_t"][100] - 1.0) < 0.02  # receive times relative to the first message
    assert "skipped 1" in out.stderr


def test_summary_from_log(log_file, tmp_path):
    out = run_tool(os.path.join(SCRIPTS, "run_summary.py"), "log", log_file, "--out", str(tmp_path / "m.json"))
    assert out.returncode == 0, out.stderr
    m = json.load(open(tmp_path / "m.json"))
    assert m["fell"] is False
    assert abs(m["distance_m"] - 0.5 * 1.49) < 0.02
    assert m["vx_rmse"] is not None and m["vx_rmse"] < 0.1
    assert m["rpc_rate_hz_median"] == 25.0
    assert m["deadline_misses"] == 3
    assert m["solve_ms_median"] == 6.0
    assert m["bad_messages"] == 1 and m["nan_messages"] == 0 and m["operator_seq_gaps"] == 0
    rep = run_tool(os.path.join(SCRIPTS, "run_summary.py"), "report", str(tmp_path / "m.json"),
                   "--process", "cheetah-sim=0", "--process", "cheetah-ctrl=0", "--json")
    assert rep.returncode == 0, rep.stderr
    j = json.loads(rep.stdout)
    for key in ("fell", "distance_m", "vx_rmse", "rpc_rate_hz_median", "deadline_misses", "processes_ok"):
        assert key in j
    assert j["processes_ok"] is True
    bad = run_tool(os.path.join(SCRIPTS, "run_summary.py"), "report", str(tmp_path / "m.json"),
                   "--process", "cheetah-sim=0", "--process", "cheetah-ctrl=143", "--json")
    assert bad.returncode == 1 and json.loads(bad.stdout)["processes_ok"] is False


def logplayer():
    for p in ("/usr/bin/lcm-logplayer", shutil.which("lcm-logplayer")):
        if p and os.access(p, os.X_OK):
            return p
    return None


@pytest.mark.skipif(logplayer() is None, reason="lcm-logplayer not installed")
def test_replay_with_logplayer_drives_the_same_tools(log_file, tmp_path):
    url = "udpm://239.255.76.67:%d?ttl=0" % random.randint(20000, 40000)
    plot = subprocess.Popen([sys.executable, os.path.join(SCRIPTS, "plot_log.py"), "--listen", "--lcm-url", url,
                             "--out", str(tmp_path / "live"), "--dump-json", str(tmp_path / "live.json")],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    summ = subprocess.Popen([sys.executable, os.path.join(SCRIPTS, "run_summary.py"), "listen", "--lcm-url", url,
                             "--out", str(tmp_path / "live_m.json")],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        for p in (plot, summ):
            assert p.stdout.readline().startswith("READY"), p.stderr.read() if p.poll() is not None else ""
        play = subprocess.run([logplayer(), "--lcm-url=" + url, log_file], capture_output=True, text=True, timeout=60)
        assert play.returncode == 0, play.stderr
        time.sleep(0.5)
    finally:
        for p in (plot, summ):
            p.send_signal(signal.SIGTERM)
        outs = [p.communicate(timeout=60) for p in (plot, summ)]
    assert plot.returncode == 0, outs[0]
    assert summ.returncode == 0, outs[1]
    for name in ("forces.png", "tracking.png", "solve_times.png"):
        assert is_png(str(tmp_path / "live" / name))

    ref = run_tool(os.path.join(SCRIPTS, "plot_log.py"), log_file, "--out", str(tmp_path / "file"),
                   "--dump-json", str(tmp_path / "file.json"))
    assert ref.returncode == 0
    live, fromfile = json.load(open(tmp_path / "live.json")), json.load(open(tmp_path / "file.json"))
    for key in fromfile:
        if key.endswith("_t"):
            assert len(live[key]) == len(fromfile[key]), key
            # replayed in real time: receive times agree to scheduling jitter
            assert all(abs(a - b) < 0.25 for a, b in zip(live[key], fromfile[key])), key
        else:
            assert live[key] == fromfile[key], key

    ref_m = run_tool(os.path.join(SCRIPTS, "run_summary.py"), "log", log_file, "--out", str(tmp_path / "file_m.json"))
    assert ref_m.returncode == 0
    a, b = json.load(open(tmp_path / "live_m.json")), json.load(open(tmp_path / "file_m.json"))
    for key in ("fell", "distance_m", "rpc_rate_hz_median", "deadline_misses", "solve_ms_median", "tracking_samples",
                "nan_messages", "operator_seq_gaps"):
        assert a[key] == b[key], key
    assert abs(a["vx_rmse"] - b["vx_rmse"]) < 1e-9
    # live mode listens to the summary channels only; the file has SIM_IMU and the corrupt message too
    assert {k: v for k, v in b["counts"].items() if k != "SIM_IMU"} == a["counts"]


def test_bad_log_refused(tmp_path):
    bad = tmp_path / "bad.lcmlog"
    bad.write_bytes(b"this is not an lcm log")
    out = run_tool(os.path.join(SCRIPTS, "plot_log.py"), str(bad), "--out", str(tmp_path / "p"))
    assert out.returncode != 0
    assert "plot_log:" in out.stderr or "not" in out.stderr
    missing = run_tool(os.path.join(SCRIPTS, "plot_log.py"), str(tmp_path / "none.lcmlog"), "--out", str(tmp_path / "p"))
    assert missing.returncode != 0 and "no log file" in missing.stderr
