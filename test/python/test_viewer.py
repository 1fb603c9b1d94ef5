"""cheetah-viewer (apps/viewer/, docs/viewer.md): the stream, the page in headless Chromium, the operator controls.

One lockstep simulation (run_sim.sh --log, a 5 s trot) makes the replay log the module's tests share; the live
test runs its own simulation afterwards, so at most one runs at a time.  Every server binds 127.0.0.1, every
LCM URL is a port of its own with ttl=0."""
import asyncio
import json
import math
import os
import random
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CHEETAH_BUILD", os.path.join(ROOT, "build"))
sys.path.insert(0, os.path.join(ROOT, "apps", "viewer"))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
sys.path.insert(0, os.path.join(BUILD, "lcmtypes", "python"))
sys.path.insert(0, os.path.join(ROOT, "python"))
os.environ.setdefault("CHEETAHRPC_LIB", os.path.join(BUILD, "lib", "libcheetahrpc.so.0"))

aiohttp = pytest.importorskip("aiohttp")
lcm = pytest.importorskip("lcm")
from cheetahviewer import control as control_mod  # noqa: E402
from cheetahviewer import robot as robot_mod  # noqa: E402
from cheetahviewer import snapshot, terrain  # noqa: E402

VIEWER = os.path.join(ROOT, "scripts", "cheetah-viewer")
TROT_SCRIPT = """description: viewer test, stand up and trot
duration: 5.0
timeline:
  - {t: 0.0, mode: stand_up}
  - {t: 1.5, mode: locomotion, gait: trot}
  - {t: 1.8, vx: 0.5, ramp: 0.5}
"""


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def lcm_url():
    return "udpm://239.255.76.67:%d?ttl=0" % random.randrange(20000, 59000, 2)


def env():
    return dict(os.environ, CHEETAH_BUILD=BUILD)


@pytest.fixture(scope="module")
def replay_log(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("viewer_log")
    script = tmp / "trot.yaml"
    script.write_text(TROT_SCRIPT)
    proc = subprocess.run(["bash", os.path.join(ROOT, "scripts", "run_sim.sh"), "--lockstep", "--log", "--script",
                           str(script), "--lcm-url", lcm_url(), "--run-dir", str(tmp / "run"), "--build", BUILD],
                          cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)
    log = tmp / "run" / "run.lcmlog"
    assert proc.returncode == 0 and log.exists(), proc.stdout.decode(errors="replace")[-2000:]
    return str(log)


@pytest.fixture(scope="module")
def trot_time(replay_log):
    """Log time [s from its first event] of the first truth sample trotting at over 0.3 m/s, plans flowing."""
    import cheetah_lcm
    t0, plan_seen = None, False
    for channel, data, t_s in cheetah_lcm.read_log(replay_log):
        t0 = t_s if t0 is None else t0
        plan_seen = plan_seen or channel == "RPC_PLAN"
        if channel == "SIM_TRUTH" and plan_seen and cheetah_lcm.decode(channel, data).v_W[0] > 0.3:
            return t_s - t0
    pytest.fail("the replay log never trots")


class Viewer:
    """cheetah-viewer as a process, up once it printed READY."""

    def __init__(self, *args):
        self.port = free_port()
        self.proc = subprocess.Popen([VIEWER, "--port", str(self.port), *args], cwd=ROOT, env=env(),
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        line = self.proc.stdout.readline()
        assert line.startswith("READY cheetah-viewer http://127.0.0.1:%d/" % self.port), line + self.proc.stdout.read()
        self.url = "http://127.0.0.1:%d/" % self.port

    def stop(self):
        self.proc.send_signal(signal.SIGTERM)
        try:
            return self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return self.proc.wait()


@pytest.fixture
def replay_viewer(replay_log):
    v = Viewer("--log", replay_log)
    yield v
    assert v.stop() == 0


async def collect(url, until, timeout_s=15.0, send=(), origin=None):
    """Frames from /ws until until(frames) or the timeout; `send` are requests sent after VIEWER_INFO."""
    frames = []
    async with aiohttp.ClientSession() as s:
        async with s.ws_connect(url + "ws", origin=origin) as ws:
            t_end = time.monotonic() + timeout_s
            sent = False
            while time.monotonic() < t_end and not until(frames):
                try:
                    msg = await ws.receive(timeout=max(0.1, t_end - time.monotonic()))
                except asyncio.TimeoutError:
                    break
                if msg.type != aiohttp.WSMsgType.TEXT:
                    break
                frames.append(json.loads(msg.data))
                if not sent and frames[-1]["channel"] == "VIEWER_INFO":
                    sent = True
                    for request in send:
                        await ws.send_str(json.dumps(request))
    return frames


def channels(frames):
    return {f["channel"] for f in frames}


# --- kinematics and terrain ------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["mini_cheetah", "cheetah3"])
def test_leg_points_end_at_the_librarys_foot(name):
    cheetahrpc = pytest.importorskip("cheetahrpc")
    robot = robot_mod.Robot(name)
    try:
        model = cheetahrpc.Model(os.path.join(ROOT, "config", "robots", name + ".yaml"))
    except OSError as e:  # the library not built here
        pytest.skip(f"cheetahrpc library unavailable: {e}")
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform([-0.8, -2.0, 0.4], [0.8, 2.0, 2.6], size=(4, 3))
        pts = robot.leg_points_B(q.ravel())
        for leg in range(4):
            np.testing.assert_allclose(pts[leg, 3], model.foot_position_body(leg, q[leg]), atol=1e-9)
            np.testing.assert_allclose(pts[leg, 0], robot.hip_B[leg])


def quat_to_matrix(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def test_drawn_feet_are_the_simulators_feet(replay_log):
    """The page places leg points R(quat) legs_B + p_W: they must land on SIM_TRUTH's own foot centres."""
    import cheetah_lcm
    robot = robot_mod.Robot("mini_cheetah")
    worst, n = 0.0, 0
    for channel, data, _ in cheetah_lcm.read_log(replay_log):
        if channel != "SIM_TRUTH":
            continue
        m = cheetah_lcm.decode(channel, data)
        pts = robot.leg_points_B(m.q)
        R = quat_to_matrix(m.quat_WB)
        for leg in range(4):
            foot_W = R @ pts[leg, 3] + np.array(m.p_W)
            worst = max(worst, np.linalg.norm(foot_W - np.array(m.p_foot_W[3 * leg:3 * leg + 3])))
        n += 1
    assert n > 100
    assert worst < 2e-3, worst   # the simulator's joint angles are those of the sample, within its noise-free truth


def test_trace_joint_angles_are_the_simulators(replay_log):
    """A --trace replay computes q from the feet (trace.JointAngles, the library's inverse kinematics): from the
    simulator's own truth it gives the simulator's joint angles back."""
    import cheetah_lcm
    pytest.importorskip("cheetahrpc")
    from cheetahviewer import trace
    try:
        joints = trace.JointAngles(robot_mod.Robot("mini_cheetah"))
    except RuntimeError as e:  # the library not built here
        pytest.skip(str(e))
    worst, n = 0.0, 0
    for channel, data, _ in cheetah_lcm.read_log(replay_log):
        if channel != "SIM_TRUTH":
            continue
        n += 1
        if n % 10:
            continue
        m = cheetah_lcm.decode(channel, data)
        feet = [np.array(m.p_foot_W[3 * leg:3 * leg + 3]) for leg in range(4)]
        q = joints.q(np.array(m.p_W), quat_to_matrix(m.quat_WB), feet)
        worst = max(worst, float(np.max(np.abs(np.array(q) - np.array(m.q)))))
    assert n > 100 and joints.unreachable == 0
    assert worst < 1e-3, worst   # rad (5e-5 in a trot)


def test_rough_terrain_uses_the_simulators_generator():
    rng = terrain.MT19937_64(5489)
    for _ in range(9999):
        rng()
    assert rng() == 9981545732273789042   # std::mt19937_64's required 10000th value
    rough = terrain.describe("rough")["rough"]
    assert rough["n"] == 81 and len(rough["heights"]) == 81 * 81
    assert 0.0 <= min(rough["heights"]) and max(rough["heights"]) <= 0.03
    stairs = terrain.describe("stairs")
    assert len(stairs["boxes"]) == 5 and stairs["boxes"][-1]["size_m"][0] == 1.0


# --- the stream ------------------------------------------------------------------------------------------------
def test_replay_streams_state_plan_and_truth_as_json(replay_viewer):
    url = replay_viewer.url

    async def run():
        async with aiohttp.ClientSession() as s:
            async with s.get(url) as r:
                page = await r.text()
                assert r.status == 200 and "/lib/three/build/three.module.js" in page and "/ws" not in page
            async with s.get(url + "lib/three/build/three.module.js") as r:
                assert r.status == 200
            async with s.get(url + "static/viewer.js") as r:
                assert r.status == 200 and "/ws" in await r.text()
        need = {"STATE_ESTIMATE", "RPC_PLAN", "SIM_TRUTH"}
        return await collect(url, lambda fr: need <= channels(fr))

    frames = asyncio.run(run())
    assert {"VIEWER_INFO", "STATE_ESTIMATE", "RPC_PLAN", "SIM_TRUTH"} <= channels(frames), channels(frames)
    assert frames[0]["channel"] == "VIEWER_INFO" and frames[0]["msg"]["mode"] == "replay"
    by = {f["channel"]: f for f in frames}
    assert len(by["STATE_ESTIMATE"]["msg"]["p_W"]) == 3
    plan = by["RPC_PLAN"]["msg"]
    assert plan["n"] > 0 and len(plan["x"]) == plan["n"] and len(plan["r_W"][0]) == 12
    assert len(by["SIM_TRUTH"]["msg"]["q"]) == 12 and np.array(by["SIM_TRUTH"]["legs_B"]).shape == (4, 4, 3)


def test_replay_pause_seek_speed_and_loop(replay_viewer, trot_time):
    def replay(fr):
        return [f["msg"] for f in fr if f["channel"] == "VIEWER_REPLAY"]

    frames = asyncio.run(collect(replay_viewer.url, lambda fr: any(r.get("seeked") for r in replay(fr)),
                                 send=[{"type": "replay", "action": "pause"},
                                       {"type": "replay", "action": "seek", "value": trot_time}]))
    seeked = [r for r in replay(frames) if r.get("seeked")]
    assert seeked and not seeked[0]["playing"] and abs(seeked[0]["t"] - trot_time) < 1e-6
    # The newest state at that moment went out before the acknowledgement, so a paused page shows that moment.
    assert {"SIM_TRUTH", "RPC_PLAN"} <= channels(frames[:frames.index(next(f for f in frames if f["msg"] is seeked[0]))])
    # 8x from near the end: it loops and goes on by itself.
    frames = asyncio.run(collect(replay_viewer.url, lambda fr: any(r.get("looped") for r in replay(fr)),
                                 timeout_s=20, send=[{"type": "replay", "action": "speed", "value": 8},
                                                     {"type": "replay", "action": "seek", "value": 1e9},
                                                     {"type": "replay", "action": "play"}]))
    assert any(r.get("looped") for r in replay(frames))
    assert any(r["speed"] == 8.0 for r in replay(frames))


def test_refuses_foreign_origin_and_host(replay_viewer):
    url = replay_viewer.url

    async def run():
        async with aiohttp.ClientSession() as s:
            async with s.get(url, headers={"Host": "attacker.example:%d" % replay_viewer.port}) as r:
                assert r.status == 403
            with pytest.raises(aiohttp.WSServerHandshakeError) as e:
                await s.ws_connect(url + "ws", origin="http://attacker.example")
            assert e.value.status == 403
            # The page's own origin is accepted.
            async with s.ws_connect(url + "ws", origin=url.rstrip("/")) as ws:
                first = json.loads((await ws.receive(timeout=5)).data)
                assert first["channel"] == "VIEWER_INFO"
    asyncio.run(run())


def test_controls_are_off_without_control(replay_viewer):
    frames = asyncio.run(collect(replay_viewer.url, lambda fr: "VIEWER_ERROR" in channels(fr),
                                 send=[{"type": "command", "estop": True}]))
    errors = [f["msg"]["error"] for f in frames if f["channel"] == "VIEWER_ERROR"]
    assert errors and "--control" in errors[0]
    assert frames[0]["msg"]["control"] is False
    r = subprocess.run([VIEWER, "--log", "x.lcmlog", "--control"], cwd=ROOT, env=env(), capture_output=True, text=True)
    assert r.returncode == 2 and "--control" in r.stderr


def test_undecodable_traffic_is_counted_and_survived(replay_log, tmp_path):
    """Garbage on RPC_PLAN among the real messages: counted in VIEWER_STATUS, the stream goes on, and a page
    that reconnects gets everything again."""
    import cheetah_lcm
    bad_log = tmp_path / "bad.lcmlog"
    out = lcm.EventLog(str(bad_log), "w", overwrite=True)
    for i, (channel, data, t_s) in enumerate(cheetah_lcm.read_log(replay_log)):
        if i > 12000:
            break
        out.write_event(int(t_s * 1e6), channel, data)
        if i % 500 == 0:
            out.write_event(int(t_s * 1e6), "RPC_PLAN", b"\x00garbage")
    out.close()
    v = Viewer("--log", str(bad_log))
    try:
        def counted(fr):
            st = [f["msg"] for f in fr if f["channel"] == "VIEWER_STATUS"]
            return bool(st) and st[-1]["undecodable"].get("RPC_PLAN", 0) >= 2 and "RPC_PLAN" in channels(fr)
        for _ in range(2):   # the second time is a reconnect
            frames = asyncio.run(collect(v.url, counted, timeout_s=20))
            assert counted(frames), [f["msg"] for f in frames if f["channel"] == "VIEWER_STATUS"][-1:]
    finally:
        assert v.stop() == 0


# --- operator controls -----------------------------------------------------------------------------------------
def test_operator_control_encodes_like_cheetah_operator():
    from cheetah import operator_command_t
    sent = []
    c = control_mod.OperatorControl(lambda ch, data: sent.append((ch, operator_command_t.decode(data))))
    c.tick(now_s=0.0)
    assert sent == []                                     # nothing before a page speaks
    c.update({"mode": "locomotion", "gait": "trot", "vx": 9.0, "vy": -0.2}, now_s=0.0)
    c.tick(now_s=0.01)
    ch, m = sent[-1]
    assert ch == "OPERATOR_CMD" and m.seq == 0 and m.mode == 3 and m.gait == "trot"
    assert m.v_des_B[0] == 1.5 and m.v_des_B[1] == -0.2   # clamped to config/operator/limits.yaml
    with pytest.raises(control_mod.CommandError):
        c.update({"vx": float("nan")}, now_s=0.02)
    with pytest.raises(control_mod.CommandError):
        c.update({"gait": "moonwalk"}, now_s=0.02)
    c.update({"estop": True}, now_s=0.03)
    c.update({"mode": "locomotion"}, now_s=0.04)           # latched: ignored until release
    c.tick(now_s=0.05)
    m = sent[-1][1]
    assert m.estop and m.mode == 4 and m.seq == 1
    c.update({"release": True}, now_s=0.06)
    c.tick(now_s=0.07)
    assert not sent[-1][1].estop and sent[-1][1].mode == 0
    # The page falls silent: ten stop-and-stand commands, then nothing.
    c.update({"mode": "stand_up"}, now_s=1.0)
    c.update({"mode": "locomotion", "gait": "trot", "vx": 0.5}, now_s=1.0)
    n = len(sent)
    for k in range(30):
        c.tick(now_s=1.6 + 0.02 * k)
    stops = [m for _, m in sent[n:]]
    assert len(stops) == 10 and all(m.mode == 2 and m.gait == "stand" and m.v_des_B[0] == 0.0 for m in stops)
    seqs = [m.seq for _, m in sent]
    assert seqs == list(range(len(seqs)))


# --- the page in a browser -------------------------------------------------------------------------------------
def blank(png_path):
    import matplotlib.image as mpimg
    img = mpimg.imread(png_path)[..., :3]
    colours = len(np.unique((img.reshape(-1, 3) * 255).astype(np.uint8), axis=0))
    return img.std() < 0.02 or colours < 50, colours


def test_page_in_headless_chromium(replay_viewer, trot_time, tmp_path):
    if snapshot.find_chromium() is None:
        pytest.skip("no chromium (scripts/setup.sh installs it)")
    out = str(tmp_path / "viewer.png")
    need = ["connected", "planReceived", "stateReceived", "truthReceived", "robotBuilt", "footstepMarkers",
            "comPathPoints", "terrainBuilt"]
    ok, state = asyncio.run(snapshot.snapshot(replay_viewer.url + "?t=%.2f" % trot_time, out, need, timeout_s=60, settle_s=1.5,
                                              width=900, height=600))
    assert ok, state
    assert state["received"]["RPC_PLAN"] > 0 and state["received"]["STATE_ESTIMATE"] > 0
    assert state["footstepMarkers"] >= 2 and state["renders"] > 0 and not state["errors"]
    is_blank, colours = blank(out)
    assert not is_blank, colours
    keep = os.environ.get("CHEETAH_VIEWER_SCREENSHOT")
    if keep:
        import shutil
        shutil.copy(out, keep)


def brief(state):
    keys = ("truthTime", "truthSpeed", "controllerMode", "controllerGait", "lastCommand", "errors", "status")
    return {k: (state or {}).get(k) for k in keys}


def test_live_estop_button_stops_the_robot(tmp_path):
    """run_sim.sh --viewer-control: the page in Chromium stands the robot up, trots it through its own buttons
    and slider, then its E-STOP button puts the controller in damping and the robot stops."""
    if snapshot.find_chromium() is None:
        pytest.skip("no chromium (scripts/setup.sh installs it)")
    port = free_port()
    run = subprocess.Popen(["bash", os.path.join(ROOT, "scripts", "run_sim.sh"), "--lockstep", "--viewer-control",
                            "--viewer-port", str(port), "--lcm-url", lcm_url(), "--run-dir", str(tmp_path / "run"),
                            "--build", BUILD, "--duration", "240"], cwd=ROOT, env=env(),
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log = []
    try:
        for line in run.stdout:
            log.append(line)
            if "viewer: http://127.0.0.1:%d/" % port in line:
                break
        else:
            pytest.fail("run_sim.sh did not start the viewer:\n" + "".join(log[-20:]))

        async def drive():
            async with snapshot.Browser(640, 400) as b:
                await b.goto("http://127.0.0.1:%d/" % port)

                async def wait(expr, timeout_s):
                    t_end = time.monotonic() + timeout_s
                    while time.monotonic() < t_end:
                        if await b.evaluate(expr):
                            return True
                        await asyncio.sleep(0.2)
                    return False

                assert await wait("viewerState.info && viewerState.info.control && viewerState.truthReceived", 30)
                await b.evaluate("document.querySelector('[data-mode=stand_up]').click()")
                assert await wait("viewerState.controllerMode === 1 || viewerState.controllerMode === 2", 30)
                # Lockstep runs as fast as the host lets it: wait in simulated time for the stand-up.
                t_up = await b.evaluate("viewerState.truthTime")
                assert await wait("viewerState.truthTime > %f" % (t_up + 2.5), 120), brief(await b.viewer_state())
                trot = ("(() => { const g = document.getElementById('gait'); g.value = 'trot'; g.onchange({target: g});"
                        " document.querySelector('[data-mode=locomotion]').click();"
                        " const v = document.getElementById('vx'); v.value = 0.5; v.oninput(); })()")
                silence = "(viewerState.status && viewerState.status.control ? viewerState.status.control.silence_stops : 0)"
                await b.evaluate(trot)
                stops = await b.evaluate(silence)
                t_end = time.monotonic() + 180
                trotting = False
                while not trotting and time.monotonic() < t_end:
                    trotting = await wait("viewerState.controllerMode === 3 && viewerState.truthSpeed > 0.25", 10)
                    now = await b.evaluate(silence)
                    if not trotting and now > stops:
                        # The page fell silent for over 0.5 s (headless Chromium renders on the CPU and can stall
                        # on a loaded host): the viewer stopped the robot, as it must.  Ask again, as a user would.
                        stops = now
                        await b.evaluate(trot)
                assert trotting, brief(await b.viewer_state())
                await b.evaluate("document.getElementById('estop').click()")
                assert await wait("viewerState.lastCommand && viewerState.lastCommand.estop"
                                  " && viewerState.controllerMode === 4", 30), brief(await b.viewer_state())
                assert await wait("viewerState.truthSpeed < 0.1", 60), brief(await b.viewer_state())
                return await b.viewer_state()

        state = asyncio.run(drive())
        assert state["lastCommand"]["mode"] == 4
    finally:
        run.send_signal(signal.SIGINT)
        try:
            rest, _ = run.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            run.kill()
            rest, _ = run.communicate()
        log.append(rest or "")
    out = "".join(log)
    assert "cheetah-viewer=0" in out, out[-3000:]
