"""The CAN protocol seen by three independent readers: the project's C code (cheetah-can-frame, the code the
leg boards run), the DBC through cantools, and scripts/can_decode.py.  Every field at and beyond its range
ends, both firmware generations, 6- and 7-byte replies; recorded candump logs; python-can's log reader; and
a live run over the UDP fallback bus watched by can_decode.py --live."""
import os
import random
import re
import signal
import subprocess
import sys
import time

import pytest

cantools = pytest.importorskip("cantools")

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CHEETAH_BUILD", os.path.join(ROOT, "build"))
BIN = os.path.join(BUILD, "bin")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import can_decode  # noqa: E402

DBC = {"v2": os.path.join(ROOT, "docs", "mini_cheetah_motor.dbc"),
       "v1": os.path.join(ROOT, "docs", "mini_cheetah_motor_v1.dbc")}
LOGS = {"v2": os.path.join(ROOT, "test", "data", "can_sample.log"),      # firmware v2, 6-byte replies
        "v1": os.path.join(ROOT, "test", "data", "can_sample_v1_dlc7.log")}  # firmware v1, 7-byte replies
CMD_FIELDS = [("p_des", "p"), ("v_des", "v"), ("kp", "kp"), ("kd", "kd"), ("t_ff", "t")]
REPLY_FIELDS = [("p", "p"), ("v", "v"), ("t", "t")]


def tool(name):
    path = os.path.join(BIN, name)
    if not os.access(path, os.X_OK):
        pytest.skip("%s is not built" % path)
    return path


def c_batch(requests, firmware):
    """Runs cheetah-can-frame --batch: one answer line per request line."""
    out = subprocess.run([tool("cheetah-can-frame"), "--firmware", firmware, "--batch"], input="\n".join(requests) + "\n",
                         capture_output=True, text=True, timeout=60)
    lines = out.stdout.splitlines()
    assert len(lines) == len(requests), out.stderr
    return lines


def c_decoded(line):
    """'command id=1 p_des=... ...' -> (kind, {field: float})"""
    kind, *rest = line.split()
    fields = {}
    for kv in rest:
        k, v = kv.split("=", 1)
        try:
            fields[k] = float(v) if k not in ("code",) else int(v, 16)
        except ValueError:
            fields[k] = v
    return kind, fields


def frame_bytes(text):
    ident, body = text.split("#")
    return int(ident, 16), bytes.fromhex(body)


def probe_values(lo, hi, bits, rng):
    q = (hi - lo) / ((1 << bits) - 1)
    vals = [lo, hi, lo + q, hi - q, lo - 1e-3, hi + 1e-3, lo - 10 * (hi - lo), hi + 10 * (hi - lo), (lo + hi) / 2,
            lo + 0.5 * q, hi - 0.5 * q, 0.0 if lo <= 0.0 <= hi else lo]
    vals += [rng.uniform(lo, hi) for _ in range(8)]
    return vals


def clamp(x, lo, hi):
    return min(max(x, lo), hi)


@pytest.fixture(scope="module")
def dbs():
    return {fw: cantools.database.load_file(path) for fw, path in DBC.items()}


def test_dbc_describes_the_protocol(dbs):
    for fw, db in dbs.items():
        r = can_decode.RANGES[fw]
        assert sorted(m.frame_id for m in db.messages) == [0, 1, 2, 3]
        for mid in (1, 2, 3):
            m = db.get_message_by_frame_id(mid)
            assert m.length == 8
            for sig, key in CMD_FIELDS:
                s = m.get_signal_by_name(sig)
                lo, hi, bits = r[key]
                assert s.byte_order == "big_endian" and not s.is_signed and s.length == bits
                assert s.scale == pytest.approx((hi - lo) / ((1 << bits) - 1), rel=1e-12)
                assert s.offset == pytest.approx(lo) and s.minimum == pytest.approx(lo) and s.maximum == pytest.approx(hi)
        rep = db.get_message_by_frame_id(0)
        assert rep.length == 7
        assert rep.get_signal_by_name("headroom").scale == pytest.approx(can_decode.HEADROOM_V_PER_COUNT)
    # The two files differ in the velocity signals and the comment only.
    a = open(DBC["v2"]).read().splitlines()
    b = open(DBC["v1"]).read().splitlines()
    assert len(a) == len(b)
    diff = [(x, y) for x, y in zip(a, b) if x != y]
    assert len(diff) == 5
    for x, y in diff:
        assert re.match(r"^ SG_ v(_des)? :", x) or x.startswith("CM_ \"")
        assert x.replace("0.0317460317460317,-65) [-65|65]", "0.021978021978022,-45) [-45|45]") == y or x.startswith("CM_")


@pytest.mark.parametrize("firmware", ["v2", "v1"])
def test_commands_packed_by_c_decode_identically_everywhere(dbs, firmware):
    """Every command field at, inside and beyond its range ends: C pack -> C, cantools and can_decode.py agree;
    each decodes within one quantum of the clamped value; cantools re-encodes the decoded values to the same bytes."""
    r = can_decode.RANGES[firmware]
    rng = random.Random(7)
    db = dbs[firmware]
    cases = []
    for motor in (1, 2, 3):
        for field, key in CMD_FIELDS:
            for x in probe_values(*r[key], rng):
                vals = {f: rng.uniform(r[k][0], r[k][1]) for f, k in CMD_FIELDS}
                vals[field] = x
                cases.append((motor, vals))
    reqs = ["command %d %r %r %r %r %r" % ((m,) + tuple(v[f] for f, _ in CMD_FIELDS)) for m, v in cases]
    frames = c_batch(reqs, firmware)
    decoded = c_batch(["decode " + f for f in frames], firmware)
    for (motor, vals), text, cdec in zip(cases, frames, decoded):
        fid, data = frame_bytes(text)
        assert fid == motor and len(data) == 8
        kind, c = c_decoded(cdec)
        assert kind == "command", (text, cdec)
        d = db.decode_message(fid, data, decode_choices=False)
        py = can_decode.decode(can_decode.Frame(fid, data), firmware)
        assert py["kind"] == "command"
        for field, key in CMD_FIELDS:
            lo, hi, bits = r[key]
            q = (hi - lo) / ((1 << bits) - 1)
            assert d[field] == pytest.approx(py[field], abs=1e-9 * q + 1e-12), (field, text)
            assert c[field] == pytest.approx(d[field], abs=0.01 * q), (field, text, "C decodes in float")
            want = clamp(vals[field], lo, hi)
            assert abs(d[field] - want) <= q * 1.0001, (field, vals[field], d[field])
        enc = db.encode_message(fid, {f: py[f] for f, _ in CMD_FIELDS}, scaling=True, strict=False)
        assert enc == data, "cantools re-encodes the decoded values to the C bytes: %s" % text


@pytest.mark.parametrize("firmware", ["v2", "v1"])
@pytest.mark.parametrize("dlc", [6, 7])
def test_replies_packed_by_c_decode_identically_everywhere(dbs, firmware, dlc):
    r = can_decode.RANGES[firmware]
    rng = random.Random(11 + dlc)
    db = dbs[firmware]
    msg = db.get_message_by_frame_id(0)
    cases = []
    for motor in (1, 2, 3):
        for field, key in REPLY_FIELDS:
            for x in probe_values(*r[key], rng):
                vals = {f: rng.uniform(r[k][0], r[k][1]) for f, k in REPLY_FIELDS}
                vals[field] = x
                vals["headroom"] = rng.choice([0.0, 40.0, 51.0, -3.0, rng.uniform(0, 40)])
                cases.append((motor, vals))
    extra = lambda v: " %r" % v["headroom"] if dlc == 7 else ""
    reqs = ["reply %d %r %r %r%s" % (m, v["p"], v["v"], v["t"], extra(v)) for m, v in cases]
    frames = c_batch(reqs, firmware)
    decoded = c_batch(["decode " + f for f in frames], firmware)
    for (motor, vals), text, cdec in zip(cases, frames, decoded):
        fid, data = frame_bytes(text)
        assert fid == 0 and len(data) == dlc and data[0] == motor
        kind, c = c_decoded(cdec)
        assert kind == "reply" and c["id"] == motor
        d = msg.decode(data, decode_choices=False, allow_truncated=True)
        py = can_decode.decode(can_decode.Frame(fid, data), firmware)
        assert d["motor_id"] == py["motor_id"] == motor
        for field, key in REPLY_FIELDS:
            lo, hi, bits = r[key]
            q = (hi - lo) / ((1 << bits) - 1)
            assert d[field] == pytest.approx(py[field], abs=1e-9 * q + 1e-12)
            assert c[field] == pytest.approx(d[field], abs=0.01 * q)
            want = clamp(vals[field], lo, hi)
            assert abs(d[field] - want) <= q * 1.0001, (field, vals[field], d[field])
        if dlc == 7:
            h = clamp(vals["headroom"], 0.0, 40.0)
            assert d["headroom"] == pytest.approx(py["headroom"]) == pytest.approx(c["headroom"], abs=1e-5)
            assert abs(d["headroom"] - h) <= 40.0 / 255 * 1.0001
        else:
            assert "headroom" not in d and "headroom" not in py and "headroom" not in c
        sig = {f: py[f] for f, _ in REPLY_FIELDS}
        sig.update(motor_id=motor, headroom=py.get("headroom", 0.0))
        assert msg.encode(sig, scaling=True, strict=False)[:dlc] == data


def test_special_frames_and_the_top_command(dbs):
    frames = c_batch(["special 1 enter", "special 2 exit", "special 3 zero", "special 1 0xA0",
                      "command 3 99 99 999 99 99"], "v2")
    assert frames[:4] == ["001#FFFFFFFFFFFFFFFC", "002#FFFFFFFFFFFFFFFD", "003#FFFFFFFFFFFFFFFE", "001#FFFFFFFFFFFFFFA0"]
    names = [can_decode.decode(can_decode.Frame(*frame_bytes(f)))["name"] for f in frames[:4]]
    assert names == ["enter", "exit", "zero", "unknown"]
    # Every field at its top would read as a special frame: the C packer sends kd one count lower.
    fid, data = frame_bytes(frames[4])
    py = can_decode.decode(can_decode.Frame(fid, data))
    assert py["kind"] == "command"
    assert py["kd"] == pytest.approx(5.0 - 5.0 / 4095)
    d = dbs["v2"].decode_message(fid, data)
    assert d["p_des"] == pytest.approx(12.5) and d["kp"] == pytest.approx(500.0) and d["t_ff"] == pytest.approx(18.0)
    # Malformed frames are reported as such by both decoders.
    assert c_batch(["decode 001#FFFF", "decode 000#0102", "decode 000#0102030405060708"], "v2") == [
        "malformed id=1 dlc=2 why=command-dlc", "malformed id=0 dlc=2 why=reply-dlc", "malformed id=0 dlc=8 why=reply-dlc"]
    for text in ("001#FFFF", "000#0102", "000#0102030405060708"):
        assert can_decode.decode(can_decode.Frame(*frame_bytes(text)))["kind"] == "malformed"


@pytest.mark.parametrize("firmware", ["v2", "v1"])
def test_recorded_log_decodes_identically(firmware):
    """The recorded cheetah-can-check run (test/data) through cantools and our decoder, every field compared,
    and through the C decoder; every command answered by exactly one reply."""
    path = LOGS[firmware]
    out = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "can_decode.py"), "--firmware", firmware,
                          "--summary", "--quiet", "--compare-dbc", path], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stdout + out.stderr
    m = re.search(r"cantools: (\d+) frames compared field by field, 0 mismatches", out.stdout)
    assert m and int(m.group(1)) > 100, out.stdout
    assert "# unanswered: 0, replies without a request: 0" in out.stdout
    errors = []
    frames = list(can_decode.frames_from_files([path], errors))
    assert not errors
    assert {len(f.data) for f in frames if f.can_id == 0 and len(f.data) in (6, 7)} == {6 if firmware == "v2" else 7}
    cdec = c_batch(["decode %03X#%s" % (f.can_id, f.data.hex().upper()) for f in frames], firmware)
    for f, line in zip(frames, cdec):
        py = can_decode.decode(f, firmware)
        kind, c = c_decoded(line)
        assert kind == py["kind"], (f.candump_line(), line)
        r = can_decode.RANGES[firmware]
        fields = CMD_FIELDS if kind == "command" else REPLY_FIELDS if kind == "reply" else []
        for field, key in fields:
            assert c[field] == pytest.approx(py[field], abs=0.01 * can_decode.quantum(*r[key])), (f.candump_line(), line)


def test_python_can_reads_the_logs_like_our_parser():
    can = pytest.importorskip("can")
    for path in LOGS.values():
        errors = []
        ours = list(can_decode.frames_from_files([path], errors))
        theirs = list(can.CanutilsLogReader(path))
        assert not errors and len(ours) == len(theirs) > 0
        for a, b in zip(ours, theirs):
            assert (a.can_id, a.data, a.iface) == (b.arbitration_id, bytes(b.data), b.channel)
            assert a.ts == pytest.approx(b.timestamp, abs=1e-6)


def test_decoder_input_forms_and_errors(tmp_path):
    forms = ["(1.000001) vcan0 001#FFFFFFFFFFFFFFFC", "  vcan0  000   [6]  01 7F FF 7F F7 FF",
             " (2.5) vcan1  002   [8]  7F FF 7F F0 00 00 07 FF", "003#7FFF7FF0000007FF", "# a comment", "",
             "(3.0) vcan0 12345678#00", "(3.1) vcan0 001#R", "(3.2) vcan0 20000004#0000000000000000"]
    kinds = [can_decode.decode(f)["kind"] for f in (can_decode.parse_line(x) for x in forms) if f is not None]
    assert kinds == ["special", "reply", "command", "command", "other", "other", "other"]
    bad = tmp_path / "bad.log"
    bad.write_text("(1.0) vcan0 001#FFFFFFFFFFFFFFFC\nthis is not a frame\n(1.1) vcan0 001#ABC\n")
    out = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "can_decode.py"), str(bad)],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 1
    assert "bad.log:2: not a candump line" in out.stderr and "bad.log:3: odd number of hex digits" in out.stderr
    out = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "can_decode.py"), str(tmp_path / "missing.log")],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "no such file" in out.stderr
    assert can_decode.udp_bus_port("can2") == 17602 and can_decode.udp_bus_port("can0@19000") == 19000


def test_live_run_over_the_udp_fallback(tmp_path):
    """cheetah-legboard and cheetah-can-check on a UDP fallback bus; can_decode.py --live watches the same bus.
    Both logs hold the same frames, every one decodes, and the DBC agrees on every field."""
    legboard, check = tool("cheetah-legboard"), tool("cheetah-can-check")
    port = 20000 + os.getpid() % 9000
    addr = "udp:can0@%d" % port
    live_log, check_log = tmp_path / "live.log", tmp_path / "check.log"
    board = subprocess.Popen([legboard, "--leg", "FR", "--can", addr, "--lcm-url", "none"], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
    watcher = None
    try:
        assert board.stdout.readline().startswith("READY"), "cheetah-legboard did not start"
        watcher = subprocess.Popen([sys.executable, os.path.join(ROOT, "scripts", "can_decode.py"), "--live", addr,
                                    "--seconds", "60", "--quiet", "--summary", "--log", str(live_log)],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(1.0)  # the watcher joins the group (python start-up)
        run = subprocess.run([check, "--can", addr, "--sweep", "3", "--log", str(check_log)], capture_output=True,
                             text=True, timeout=120)
        assert run.returncode == 0, run.stdout + run.stderr
        time.sleep(0.5)
        watcher.send_signal(signal.SIGINT)
        wout, werr = watcher.communicate(timeout=30)
    finally:
        board.terminate()
        board.wait(timeout=10)
        if watcher and watcher.poll() is None:
            watcher.kill()
    assert watcher.returncode == 0, werr
    errors = []
    seen = [(f.can_id, f.data) for f in can_decode.frames_from_files([str(live_log)], errors)]
    sent = [(f.can_id, f.data) for f in can_decode.frames_from_files([str(check_log)], errors)]
    assert not errors and len(sent) > 50
    assert seen == sent, "the watcher saw exactly the frames of the run"
    assert "# unanswered: 0, replies without a request: 0" in wout
    out = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "can_decode.py"), "--quiet", "--compare-dbc",
                          str(live_log)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and ", 0 mismatches" in out.stdout, out.stdout + out.stderr


@pytest.mark.parametrize("firmware", ["v2", "v1"])
def test_cantools_command_line_decodes_the_recorded_log(firmware):
    """`candump -L ... | python3 -m cantools decode --no-strict DBC` (docs/can.md): every command and reply of
    the motors decodes; the 6-byte replies need --no-strict as the DBC's reply carries the 7th byte."""
    with open(LOGS[firmware]) as f:
        lines = f.read().splitlines()
    out = subprocess.run([sys.executable, "-m", "cantools", "decode", "--no-strict", "-s", DBC[firmware]],
                         input="\n".join(lines) + "\n", capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    decoded = out.stdout.splitlines()
    assert len(decoded) == len(lines)
    for line, dec in zip(lines, decoded):
        f = can_decode.parse_line(line)
        kind = can_decode.decode(f, firmware)["kind"]
        if kind in ("command", "special") and f.can_id in (1, 2, 3):
            assert ":: MOTOR_CMD_%d_" % f.can_id in dec, dec
        elif kind == "reply":
            assert ":: MOTOR_REPLY(motor_id: %d," % f.data[0] in dec, dec
            assert ("headroom:" in dec) == (len(f.data) == 7), dec
