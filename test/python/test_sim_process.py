"""cheetah-sim as a process: a small LCM client in lockstep answers torques and checks the protocol.

Each test uses its own LCM port so parallel runs on the host do not hear each other.
"""
import os
import random
import select
import signal
import subprocess
import sys
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CHEETAH_BUILD", os.path.join(ROOT, "build"))
SIM = os.path.join(BUILD, "bin", "cheetah-sim")
sys.path.insert(0, os.path.join(BUILD, "lcmtypes", "python"))

lcm = pytest.importorskip("lcm")
from cheetah import motor_state_t, motor_torque_t, sim_control_t, sim_truth_t  # noqa: E402

LEGS = ("FR", "FL", "BR", "BL")


def lcm_url():
    return "udpm://239.255.76.67:%d?ttl=0" % random.randint(20000, 60000)


def start_sim(url, *args):
    assert os.path.exists(SIM), "build cheetah-sim first: " + SIM
    proc = subprocess.Popen([SIM, "--lcm-url", url] + list(args), cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 20
    while time.time() < deadline:
        r, _, _ = select.select([proc.stdout], [], [], 0.5)
        if r:
            line = proc.stdout.readline()
            if line.startswith("READY"):
                return proc
            if line == "" and proc.poll() is not None:
                break
    proc.kill()
    raise AssertionError("cheetah-sim did not print READY: " + proc.stderr.read())


def finish(proc, timeout=10):
    out, err = proc.communicate(timeout=timeout)
    stats = [l for l in out.splitlines() if l.startswith("STATS ")]
    assert stats, "no STATS line; stderr: " + err
    import json
    return proc.returncode, json.loads(stats[-1][6:]), err


class Client:
    """Collects SIM_LEG_* states by step and answers LEG_TORQUE_* for a step."""

    def __init__(self, url):
        self.lc = lcm.LCM(url)
        self.states = {}  # step -> set of legs seen
        for leg in LEGS:
            self.lc.subscribe("SIM_LEG_" + leg, self._on_state)

    def _on_state(self, channel, data):
        m = motor_state_t.decode(data)
        self.states.setdefault(m.step, set()).add(channel[len("SIM_LEG_"):])

    def pump(self, seconds):
        end = time.time() + seconds
        while time.time() < end:
            self.lc.handle_timeout(max(1, int((end - time.time()) * 1000)))

    def wait_step(self, step, seconds=5.0):
        end = time.time() + seconds
        while time.time() < end:
            if len(self.states.get(step, ())) == 4:
                return True
            self.lc.handle_timeout(50)
        return False

    def latest(self):
        return max(self.states) if self.states else None

    def answer(self, step, legs=LEGS, tau=(0.1, -0.2, 0.3)):
        for leg in legs:
            m = motor_torque_t()
            m.utime = step * 1000
            m.step = step
            m.tau = list(tau)
            self.lc.publish("LEG_TORQUE_" + leg, m.encode())

    def control(self, command, impulse=(0, 0, 0)):
        c = sim_control_t()
        c.command = command
        c.impulse_W = list(impulse)
        c.point_B = [0.0, 0.0, 0.0]
        self.lc.publish("SIM_CONTROL", c.encode())


def test_lockstep_advances_only_on_answers_counts_timeouts_and_quits():
    url = lcm_url()
    proc = start_sim(url, "--lockstep", "--lockstep-timeout-ms", "300")
    try:
        c = Client(url)
        # Until all four legs answered once, step 0 is re-sent and nothing advances.
        assert c.wait_step(0), "no state for step 0"
        c.pump(0.4)
        assert c.latest() == 0
        answered = 12
        for k in range(answered):
            assert c.wait_step(k), "no state for step %d" % k
            if k < 3:  # without an answer the step does not advance
                c.pump(0.1)
                assert c.latest() == k
            c.answer(k)
        assert c.wait_step(answered)
        # Stale answers (another step) and malformed ones are ignored and counted.
        c.answer(answered + 5)
        c.lc.publish("LEG_TORQUE_FR", b"\x00\x01garbage")
        c.answer(answered, legs=("FL",), tau=(float("nan"), 0.0, 0.0))
        # Three legs only: the step advances after the timeout, holding FR's last torques.
        c.answer(answered, legs=("FL", "BR", "BL"))
        c.pump(0.1)
        assert c.latest() == answered, "advanced before the timeout"
        assert c.wait_step(answered + 1, seconds=3.0), "no advance after the timeout"
        c.answer(answered + 1)
        assert c.wait_step(answered + 2)
        c.control(sim_control_t.CMD_QUIT)
        rc, stats, err = finish(proc)
        assert rc == 0, err
        assert stats["steps"] == answered + 2
        assert stats["timeouts"] == 1
        assert stats["stale"] >= 1
        assert stats["malformed"] == 2
    finally:
        if proc.poll() is None:
            proc.kill()


def test_lockstep_truth_rate_push_and_reset():
    url = lcm_url()
    proc = start_sim(url, "--lockstep", "--lockstep-timeout-ms", "1500", "--truth-rate-hz", "100")
    try:
        c = Client(url)
        truth = {}

        def on_truth(channel, data):
            m = sim_truth_t.decode(data)
            truth[m.step] = m
        c.lc.subscribe("SIM_TRUTH", on_truth)
        n = 30
        for k in range(n):
            assert c.wait_step(k), "no state for step %d" % k
            c.answer(k, tau=(0.0, 0.0, 0.0))
        assert c.wait_step(n)
        c.pump(0.1)
        # 100 Hz at a 1 ms step: every tenth step, with the state of that step.
        assert sorted(truth) == [0, 10, 20, 30], sorted(truth)
        # Contact truth comes from a step's collisions: none yet at step 0.
        assert all(sum(truth[k].contact) == 4 for k in (10, 20, 30))
        weight = sum(truth[30].f_foot_W[3 * l + 2] for l in range(4))
        assert weight > 1.0, weight  # zero torques: the robot sags, the feet still carry part of it
        vx0 = truth[30].v_W[0]
        # A run-time push along +x acts on the next step (2 N s on an 8.3 kg robot whose feet grip).
        c.control(sim_control_t.CMD_PUSH, impulse=(2.0, 0.0, 0.0))
        c.pump(0.1)
        for k in range(n, n + 11):
            assert c.wait_step(k), "no state for step %d" % k
            c.answer(k, tau=(0.0, 0.0, 0.0))
        assert c.wait_step(n + 11)
        c.pump(0.1)
        assert 40 in truth
        assert truth[40].v_W[0] - vx0 > 0.05, (vx0, truth[40].v_W[0])
        # Reset: back to step 0 and the initial pose.
        c.control(sim_control_t.CMD_RESET)
        c.states.clear()
        truth.clear()
        assert c.wait_step(0), "no state for step 0 after the reset"
        c.pump(0.2)
        assert 0 in truth and abs(truth[0].v_W[0]) < 1e-9
        c.control(sim_control_t.CMD_QUIT)
        rc, stats, err = finish(proc)
        assert rc == 0, err
        assert stats["steps"] == n + 11
    finally:
        if proc.poll() is None:
            proc.kill()


def test_lockstep_torques_reach_the_joints():
    """Answered torques drive the joints (fixed base: knee +6 N m on every leg spins every knee up)."""
    url = lcm_url()
    proc = start_sim(url, "--lockstep", "--lockstep-timeout-ms", "1500", "--fixed-base", "--truth-rate-hz", "1000")
    try:
        c = Client(url)
        truth = {}
        c.lc.subscribe("SIM_TRUTH", lambda ch, data: truth.__setitem__(sim_truth_t.decode(data).step,
                                                                        sim_truth_t.decode(data)))
        n = 20
        for k in range(n):
            assert c.wait_step(k), "no state for step %d" % k
            c.answer(k, tau=(0.0, 0.0, 6.0))
        assert c.wait_step(n)
        c.pump(0.1)
        assert n in truth
        # About tau / I_knee * t = 6 / 0.0065 * 0.02 s: tens of rad/s; gravity alone gives well under 1.
        knee_rates = [truth[n].qd[3 * leg + 2] for leg in range(4)]
        assert all(qd > 3.0 for qd in knee_rates), knee_rates
        c.control(sim_control_t.CMD_QUIT)
        rc, _, err = finish(proc)
        assert rc == 0, err
    finally:
        if proc.poll() is None:
            proc.kill()


def test_realtime_runs_pushes_and_stops_cleanly_on_sigterm():
    url = lcm_url()
    proc = start_sim(url, "--realtime")
    try:
        c = Client(url)
        c.pump(0.5)
        assert c.latest() is not None and c.latest() > 50, "realtime mode does not advance by itself"
        c.control(sim_control_t.CMD_PUSH, impulse=(1.0, 0.0, 0.0))
        c.control(sim_control_t.CMD_PAUSE)
        c.pump(0.2)
        paused_at = c.latest()
        c.pump(0.3)
        assert c.latest() == paused_at, "steps advanced while paused"
        c.control(sim_control_t.CMD_RESUME)
        c.pump(0.3)
        assert c.latest() > paused_at
        proc.send_signal(signal.SIGTERM)
        rc, stats, err = finish(proc)
        assert rc == 0, err
        assert stats["steps"] > 50
    finally:
        if proc.poll() is None:
            proc.kill()


def test_sigint_stops_cleanly():
    proc = start_sim(lcm_url(), "--lockstep")
    proc.send_signal(signal.SIGINT)
    rc, stats, _ = finish(proc)
    assert rc == 0
    assert stats["steps"] == 0


@pytest.mark.parametrize("args, needle", [
    (["--bogus"], "unknown argument '--bogus'"),
    (["--scenario", "config/scenarios/nope.yaml"], "cannot open"),
    (["--dt", "abc"], "--dt"),
    (["--robot", "config/scenarios/flat.yaml"], "config/scenarios/flat.yaml"),
])
def test_bad_input_is_one_clear_line_and_nonzero(args, needle):
    """One line naming the problem; a bad option (exit 2) is followed by the usage, a bad file (exit 2) is not."""
    p = subprocess.run([SIM] + args, cwd=ROOT, capture_output=True, text=True, timeout=20)
    assert p.returncode != 0
    lines = p.stderr.strip().splitlines()
    assert needle in lines[0] and lines[0].startswith("cheetah-sim: "), p.stderr
    assert len(lines) == 1 or lines[1].startswith("usage: cheetah-sim"), p.stderr


def test_stand_test_holds_height():
    import json
    p = subprocess.run([SIM, "--stand-test", "3"], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    r = json.loads(p.stdout.strip().splitlines()[-1])
    assert abs(r["trunk_height_m"] - r["nominal_height_m"]) < 0.01
    assert r["max_penetration_m"] < 0.005
    assert r["force_balance_error"] < 0.02
    # Real-time factor: measured in `make bench` and printed here, not asserted (shared, loaded machines).
    assert r["real_time_factor"] > 0 and r["cpu_real_time_factor"] > 0


def test_plant_url_carries_the_leg_channels_and_the_bus_the_rest():
    """With --plant-url the leg states and torques travel there (the motors' link), SIM_IMU, SIM_TRUTH and
    SIM_CONTROL on --lcm-url; a client on the bus alone hears no leg state, and lockstep advances on torques
    answered on the plant URL."""
    port = random.randint(20000, 59000)
    bus, plant = "udpm://239.255.76.67:%d?ttl=0" % port, "udpm://239.255.76.67:%d?ttl=0" % (port + 1)
    on_bus = Client(bus)
    heard = set()
    on_bus.lc.subscribe(".*", lambda channel, data: heard.add(channel))
    c = Client(plant)  # both listening before the first state goes out
    proc = start_sim(bus, "--plant-url", plant, "--lockstep", "--lockstep-timeout-ms", "5000")
    try:
        for k in range(5):
            assert c.wait_step(k), "no state for step %d on the plant URL" % k
            c.answer(k)
        assert c.wait_step(5)
        on_bus.pump(0.3)
        assert "SIM_IMU" in heard and "SIM_TRUTH" in heard, heard
        assert not any(ch.startswith(("SIM_LEG_", "LEG_TORQUE_")) for ch in heard), heard
        assert not on_bus.states, "leg states reached the bus"
        on_bus.control(sim_control_t.CMD_QUIT)
        rc, stats, err = finish(proc)
        assert rc == 0, err
        assert stats["steps"] == 5 and stats["timeouts"] == 0
    finally:
        if proc.poll() is None:
            proc.kill()
