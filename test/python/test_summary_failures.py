"""scripts/run_summary.py judges the run, not only the processes: a robot that never stood up, legs that never
answered (a CAN timeout on every tick) or a stalled lockstep simulator fail the report with a reason and
exit status 1, never "ok"; the solve rate counts the plans applied (RPC_PLAN), so a lockstep run far slower
than real time does not read 0 Hz where the controller's wall-clock reports do."""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SUMMARY = os.path.join(ROOT, "scripts", "run_summary.py")
PROCESSES = ["--process", "cheetah-sim=0", "--process", "cheetah-legboard=0", "--process", "cheetah-ctrl=0",
             "--process", "cheetah-operator=0"]


def write_log(path, sim_s=2.0, wall_per_sim=1.0, height=0.28, leg_ok=(1, 1, 1, 1), can_timeouts=0,
              stall_after_sim_s=None, truth=True, plans=True, status_rate=0.0):
    """A stand then a trot on the simulator clock: truth every 10 ms and a plan every 40 ms of simulator time,
    received wall_per_sim wall seconds per simulator second (50: a lockstep run at 0.02x real time); the
    controller reports at 10 Hz of wall time with rpc_rate_hz = status_rate, the operator commands at 50 Hz
    of wall time.  stall_after_sim_s: the simulator stops stepping there while the rest goes on."""
    import lcm
    from cheetah import controller_status_t, operator_command_t, rpc_plan_t, sim_truth_t
    wall_s = sim_s * wall_per_sim
    mode_at = lambda tw: 1 if tw < 0.2 * wall_s else 3  # noqa: E731  stand-up, then locomotion
    events = []
    if truth:
        for k in range(int(sim_s * 100)):
            ts = k * 0.01
            if stall_after_sim_s is not None and ts > stall_after_sim_s:
                break
            m = sim_truth_t()
            m.utime, m.step = int(ts * 1e6), 10 * k
            m.p_W, m.quat_WB, m.real_time_factor = [0.0, 0.0, height], [1.0, 0.0, 0.0, 0.0], 1.0 / wall_per_sim
            events.append((ts * wall_per_sim + 0.001, "SIM_TRUTH", m.encode()))
    if plans:
        for k in range(int(sim_s * 25)):
            ts = k * 0.04
            if stall_after_sim_s is not None and ts > stall_after_sim_s:
                break
            p = rpc_plan_t()
            p.utime, p.n, p.solve_time_ms = int(ts * 1e6), 0, 8.0
            events.append((ts * wall_per_sim + 0.002, "RPC_PLAN", p.encode()))
    for k in range(int(wall_s * 50)):
        tw = k * 0.02
        c = operator_command_t()
        c.utime, c.seq, c.gait, c.mode = int(tw * 1e6), k, "trot", mode_at(tw)
        events.append((tw + 0.003, "OPERATOR_CMD", c.encode()))
    for k in range(int(wall_s * 10)):
        tw = k * 0.1 + 0.004
        s = controller_status_t()
        s.utime, s.mode, s.gait, s.rpc_rate_hz = int(tw * 1e6), mode_at(tw), "trot", status_rate
        s.leg_ok, s.can_timeouts = list(leg_ok), int(can_timeouts * tw / wall_s)
        s.message = "waiting for it" if not any(leg_ok) else "ok"
        events.append((tw, "CONTROLLER_STATUS", s.encode()))
    log = lcm.EventLog(path, "w", overwrite=True)
    t0_us = 1_700_000_000_000_000
    for t, ch, data in sorted(events, key=lambda e: e[0]):
        log.write_event(t0_us + int(t * 1e6), ch, data)
    log.close()


def summarize(tmp_path, name, processes=PROCESSES, extra=(), **kw):
    path = str(tmp_path / (name + ".lcmlog"))
    write_log(path, **kw)
    out = str(tmp_path / (name + ".json"))
    r = subprocess.run([sys.executable, SUMMARY, "log", path, "--out", out], cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    text = subprocess.run([sys.executable, SUMMARY, "report", out] + processes + list(extra), cwd=ROOT,
                          capture_output=True, text=True, timeout=120)
    js = subprocess.run([sys.executable, SUMMARY, "report", out, "--json"] + processes + list(extra), cwd=ROOT,
                        capture_output=True, text=True, timeout=120)
    assert text.returncode == js.returncode
    return json.loads(js.stdout), text, js


def test_a_good_run_is_ok(tmp_path):
    m, text, js = summarize(tmp_path, "good", status_rate=25.0)
    assert text.returncode == 0, text.stdout
    assert m["ok"] is True and m["failures"] == [] and m["stood_up"] is True
    assert m["legs_never_answered"] == [] and m["sim_stall_s"] < 0.1
    assert abs(m["rpc_rate_hz"] - 25.0) < 1e-6 and m["rpc_plans_applied"] == 50
    assert "result:             ok" in text.stdout and "25.0 Hz of applied plans (50 plans)" in text.stdout
    assert js.stderr == ""


def test_slow_lockstep_counts_the_applied_plans(tmp_path):
    # 0.02x real time: 2 s of simulator time over 100 s of wall time, a plan every 2 s of wall time; the
    # controller's per-interval reports read 0 Hz, the applied plans say 25 per simulator second
    m, text, _ = summarize(tmp_path, "slow", wall_per_sim=50.0, status_rate=0.0, extra=["--lockstep"])
    assert text.returncode == 0, text.stdout
    assert m["rpc_rate_hz_median"] == 0.0
    assert abs(m["rpc_rate_hz"] - 25.0) < 1e-6
    assert m["ok"] is True and m["sim_stall_s"] < 1.0  # a truth every 0.5 s of wall time is slow, not stalled


def test_never_stood_up_fails(tmp_path):
    m, text, js = summarize(tmp_path, "flat", height=0.06)
    assert text.returncode == 1 and m["ok"] is False and m["stood_up"] is False
    assert m["fell"] is False  # lying there from the start is not a fall, and still not a good run
    assert any("never stood up" in f for f in m["failures"]), m["failures"]
    assert "result:             FAILED" in text.stdout and "never stood up" in text.stdout
    assert "processes:          cheetah-sim=0 cheetah-legboard=0 cheetah-ctrl=0 cheetah-operator=0 -> ok" in text.stdout
    assert "run FAILED: the robot never stood up" in js.stderr


def test_legs_that_never_answer_fail(tmp_path):
    # the boards on another host behind a loopback-only bus: a CAN timeout on every tick
    m, text, _ = summarize(tmp_path, "nolegs", height=0.06, leg_ok=(0, 0, 0, 0), can_timeouts=25224)
    assert text.returncode == 1 and m["legs_never_answered"] == ["FR", "FL", "BR", "BL"]
    assert any(f.startswith("leg(s) FR FL BR BL never answered (CAN timeouts 2") for f in m["failures"]), m["failures"]
    assert "never answered" in text.stdout and "result:             FAILED" in text.stdout
    one, text1, _ = summarize(tmp_path, "oneleg", leg_ok=(1, 1, 0, 1), can_timeouts=9000)
    assert text1.returncode == 1 and one["legs_never_answered"] == ["BR"]


def test_stalled_lockstep_fails(tmp_path):
    # the simulator stops after 0.5 s of simulator time while the controller and operator go on for 20 s
    m, text, _ = summarize(tmp_path, "stall", sim_s=2.0, wall_per_sim=10.0, stall_after_sim_s=0.5,
                           extra=["--lockstep"])
    assert text.returncode == 1 and m["sim_stall_s"] > 14.0
    assert any("simulator stalled" in f for f in m["failures"]), m["failures"]
    # the threshold is an option
    m2, text2, _ = summarize(tmp_path, "stall2", sim_s=2.0, wall_per_sim=10.0, stall_after_sim_s=0.5,
                             extra=["--lockstep", "--stall-s", "30"])
    assert text2.returncode == 0 and m2["ok"], m2["failures"]


def test_no_simulator_messages_fail(tmp_path):
    m, text, _ = summarize(tmp_path, "notruth", truth=False, plans=False)
    assert text.returncode == 1
    assert any("no SIM_TRUTH" in f for f in m["failures"]), m["failures"]
    # without a simulator in the run (a real robot) no SIM_TRUTH is expected
    m2, text2, _ = summarize(tmp_path, "hw", truth=False, plans=False,
                             processes=["--process", "cheetah-ctrl=0", "--process", "cheetah-operator=0"])
    assert text2.returncode == 0 and m2["ok"], m2["failures"]


def test_a_failed_process_is_still_a_failure_with_its_name(tmp_path):
    m, text, _ = summarize(tmp_path, "crash", processes=PROCESSES[:-2] + ["--process", "cheetah-operator=3"])
    assert text.returncode == 1 and m["failures"] == ["process(es) not ok: cheetah-operator=3"]


def test_old_metrics_without_the_new_keys_are_judged_on_what_they_have(tmp_path):
    old = {"fell": False, "fall_reason": "", "distance_m": 1.0, "displacement_m": 1.0, "sim_time_s": 2.0,
           "vx_rmse": 0.05, "vx_rmse_steady": 0.04, "yaw_rate_rmse": 0.01, "tracking_samples": 10,
           "rpc_rate_hz_median": 30.0, "solve_ms_median": 5.0, "deadline_misses": 0, "nan_messages": 0,
           "nan_channels": [], "bad_messages": 0, "operator_seq_gaps": 0,
           "counts": {"SIM_TRUTH": 200, "CONTROLLER_STATUS": 20}}
    path = tmp_path / "old.json"
    path.write_text(json.dumps(old))
    r = subprocess.run([sys.executable, SUMMARY, "report", str(path)] + PROCESSES, cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "result:             ok" in r.stdout


def test_a_run_too_short_to_stand_up_is_not_judged_on_it(tmp_path):
    # stopped 1 s after the stand-up command (the stand-up takes 1 s): not yet a robot that never stood up
    m, text, _ = summarize(tmp_path, "short", sim_s=1.0, height=0.06)
    assert m["stood_up"] is None and text.returncode == 0, m["failures"]
