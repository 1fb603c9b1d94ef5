"""scripts/run_summary.py on a lossy log: when the recording itself dropped messages (every channel silent at
once, SIM_TRUTH steps missing from the simulator's stride, operator gaps the controller's own counter did not
see), the summary says the loss is the log's and reports the robot's operator gaps from the controller."""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SUMMARY = os.path.join(ROOT, "scripts", "run_summary.py")


def write_log(path, log_drop=None, robot_lost=()):
    """2 s standing: truth every 5 sim steps at 200 Hz, operator 50 Hz, status 10 Hz.  log_drop = (t0, t1): the
    logger records nothing in that window.  robot_lost: operator sequence numbers the controller never
    received (and so neither did the logger: the operator's datagram was lost for everyone)."""
    import lcm
    from cheetah import controller_status_t, operator_command_t, sim_truth_t
    log = lcm.EventLog(path, "w", overwrite=True)
    t0_us = 1_700_000_000_000_000
    events = []
    for k in range(400):
        m = sim_truth_t()
        m.utime, m.step = k * 5000, 5 * k
        m.p_W, m.quat_WB, m.real_time_factor = [0.0, 0.0, 0.28], [1.0, 0.0, 0.0, 0.0], 1.0
        events.append((k * 0.005, "SIM_TRUTH", m.encode()))
    received = 0
    gaps_at = []  # (t, operator gaps the controller has counted by then)
    last = None
    for k in range(100):
        t = k * 0.02
        if k in robot_lost:
            continue
        if last is not None and k > last + 1:
            gaps_at.append((t, k - last - 1))
        last = k
        c = operator_command_t()
        c.utime, c.seq, c.gait, c.mode = t0_us + int(t * 1e6), k, "stand", 2
        events.append((t + 0.001, "OPERATOR_CMD", c.encode()))
        received += 1
    for k in range(20):
        t = k * 0.1 + 0.003
        s = controller_status_t()
        s.utime, s.mode, s.gait, s.leg_ok, s.message = k * 100000, 2, "stand", [1, 1, 1, 1], "ok"
        s.operator_messages = int(t / 0.02)
        s.operator_seq_gaps = sum(n for tg, n in gaps_at if tg <= t)
        events.append((t, "CONTROLLER_STATUS", s.encode()))
    for t, ch, data in sorted(events, key=lambda e: e[0]):
        if log_drop and log_drop[0] <= t < log_drop[1]:
            continue
        log.write_event(t0_us + int(t * 1e6), ch, data)
    log.close()


def summarize(tmp_path, name, **kw):
    path = str(tmp_path / (name + ".lcmlog"))
    write_log(path, **kw)
    out = str(tmp_path / (name + ".json"))
    r = subprocess.run([sys.executable, SUMMARY, "log", path, "--out", out], cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    rep = subprocess.run([sys.executable, SUMMARY, "report", out, "--process", "x=0"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert rep.returncode == 0, rep.stderr
    return json.load(open(out)), rep.stdout


def test_log_side_drop_is_not_reported_as_the_robots(tmp_path):
    m, text = summarize(tmp_path, "lossy", log_drop=(0.5, 0.61))
    assert m["operator_seq_gaps"] == 6  # what the file is missing: seq 25..30
    assert m["operator_seq_gaps_robot"] == 0  # the controller received every one
    loss = m["log_loss"]
    assert loss["lossy"] and loss["operator_seq_missing"] == 6 and loss["sim_truth_missing"] == 22
    assert loss["drop_windows"] == 1
    assert "LOSSY" in text and "operator seq gaps 0 at the controller (the log misses 6" in text


def test_robot_side_loss_is_the_robots(tmp_path):
    m, text = summarize(tmp_path, "robot", robot_lost=(40, 41, 42))
    assert m["operator_seq_gaps"] == 3 and m["operator_seq_gaps_robot"] == 3
    assert m["log_loss"] == {"sim_truth_missing": 0, "operator_seq_missing": 0, "drop_windows": 0, "lossy": False}
    assert "LOSSY" not in text and "operator seq gaps 3 (as the controller counted)" in text


def test_clean_log_is_not_lossy(tmp_path):
    m, text = summarize(tmp_path, "clean")
    assert m["operator_seq_gaps"] == 0 and m["operator_seq_gaps_robot"] == 0
    assert not m["log_loss"]["lossy"] and "LOSSY" not in text
