"""Every channel of the multi-process simulation decodes with the generated types:

* a Python listener using the channel table of scripts/cheetah_lcm.py receives one populated message per
  channel over UDP multicast and decodes each to the same bytes;
* the real cheetah-operator's OPERATOR_CMD decodes the same way;
* lcm-spy's own decoder path (lcm.spy.LCMTypeDatabase finds the class by fingerprint on the classpath of
  scripts/lcm-spy.sh, the class's byte[] constructor decodes) accepts every message, and re-encodes it to
  the same bytes; javap sees every type class in the jar.
"""
import os
import random
import select
import shutil
import subprocess
import time

import pytest

import cheetah_lcm

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CHEETAH_BUILD", os.path.join(ROOT, "build"))
JAR = os.path.join(BUILD, "lcmtypes", "cheetah_lcmtypes.jar")
LCM_JAR = "/usr/share/java/lcm.jar"
LCM_TYPES = sorted(f[:-4] for f in os.listdir(os.path.join(ROOT, "lcmtypes")) if f.endswith(".lcm"))


def unique_url():
    return "udpm://239.255.76.67:%d?ttl=0" % random.randint(20000, 40000)


def filled(value, k):
    """A distinct non-default value of the same shape as `value`."""
    if isinstance(value, bool):
        return True
    if isinstance(value, int):
        return 1 + k % 3
    if isinstance(value, float):
        return 0.125 + 0.5 * k
    if isinstance(value, str):
        return "trot"
    if isinstance(value, list):
        return [filled(v, k + i) for i, v in enumerate(value)]
    raise TypeError(type(value))


def populated(cls, k):
    m = cls()
    for i, name in enumerate(cls.__slots__):
        setattr(m, name, filled(getattr(m, name), k + i))
    if cls.__name__ == "rpc_plan_t":  # the one variable-length type
        m.n = 3
        m.dt = [0.02, 0.03, 0.04]
        m.x = [[0.1 * j + i for j in range(12)] for i in range(3)]
        m.contact = [[1, 0, 0, 1] for _ in range(3)]
        m.r_W = [[0.01 * j for j in range(12)] for _ in range(3)]
        m.f_W = [[10.0 + j for j in range(12)] for _ in range(3)]
    return m


def sample_messages():
    return {ch: populated(cls, k).encode() for k, (ch, cls) in enumerate(sorted(cheetah_lcm.channel_types().items()))}


def test_channel_table_covers_every_type_and_channel():
    table = cheetah_lcm.channel_types()
    expected = {"OPERATOR_CMD", "SIM_IMU", "SIM_TRUTH", "SIM_CONTROL", "STATE_ESTIMATE", "CONTACT_ESTIMATE",
                "RPC_PLAN", "CONTROLLER_STATUS"}
    for leg in ("FR", "FL", "BR", "BL"):
        expected |= {"SIM_LEG_" + leg, "LEG_TORQUE_" + leg, "LEGBOARD_STATUS_" + leg}
    assert set(table) == expected
    used = {cls.__name__ for cls in table.values()}
    # leg_command_t / leg_data_t are in-process types, not published on a channel
    assert used == set(LCM_TYPES) - {"leg_command_t", "leg_data_t"}


def test_python_listener_decodes_every_channel():
    import lcm
    url = unique_url()
    sent = sample_messages()
    rx = lcm.LCM(url)
    got = {}
    rx.subscribe(".*", lambda c, d: got.setdefault(c, d))
    tx = lcm.LCM(url)
    deadline = time.monotonic() + 5.0
    while len(got) < len(sent) and time.monotonic() < deadline:
        for ch, data in sent.items():
            if ch not in got:
                tx.publish(ch, data)
        t_end = time.monotonic() + 0.2
        while time.monotonic() < t_end:
            r, _, _ = select.select([rx.fileno()], [], [], 0.05)
            if r:
                rx.handle()
    assert set(got) == set(sent)
    for ch, data in got.items():
        msg = cheetah_lcm.decode(ch, data)
        assert msg is not None, ch
        assert msg.encode() == sent[ch], ch
        assert not cheetah_lcm.non_finite(msg)
    # garbage and the wrong type on a channel decode to None, not an exception
    assert cheetah_lcm.decode("SIM_IMU", b"garbage bytes") is None
    assert cheetah_lcm.decode("SIM_IMU", sent["SIM_TRUTH"]) is None


def test_real_operator_messages_decode():
    import lcm
    op = os.path.join(BUILD, "bin", "cheetah-operator")
    if not os.access(op, os.X_OK):
        pytest.skip("cheetah-operator not built in %s" % BUILD)
    url = unique_url()
    rx = lcm.LCM(url)
    got = []
    rx.subscribe("OPERATOR_CMD", lambda c, d: got.append(cheetah_lcm.decode(c, d)))
    proc = subprocess.Popen([op, "--script", "config/operator/test.yaml", "--lcm-url", url], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        t_end = time.monotonic() + 5.0
        while len(got) < 20 and time.monotonic() < t_end:
            r, _, _ = select.select([rx.fileno()], [], [], 0.1)
            if r:
                rx.handle()
    finally:
        proc.terminate()
        proc.communicate(timeout=10)
    assert len(got) >= 20
    assert all(m is not None and m.gait in ("stand", "trot") for m in got)
    assert proc.returncode == 0


def have_java():
    return shutil.which("java") and shutil.which("javac") and shutil.which("javap") and os.path.isfile(JAR) \
        and os.path.isfile(LCM_JAR)


@pytest.mark.skipif(not have_java(), reason="needs java, javac, javap, lcm.jar and the types jar (make lcmtypes)")
def test_java_jar_has_every_type_class():
    out = subprocess.run(["javap", "-cp", JAR] + ["cheetah." + t for t in LCM_TYPES], capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    for t in LCM_TYPES:
        assert "class cheetah.%s implements lcm.lcm.LCMEncodable" % t in out.stdout


JAVA_CHECK = r"""
import java.io.*;
import java.nio.file.*;
import java.util.*;
import lcm.lcm.*;
import lcm.spy.LCMTypeDatabase;

public class SpyDecodeCheck {
    public static void main(String[] args) throws Exception {
        LCMTypeDatabase db = new LCMTypeDatabase();   // what lcm-spy builds from its classpath
        int bad = 0;
        for (String line : Files.readAllLines(Paths.get(args[0]))) {
            String[] parts = line.split(" ");
            byte[] data = new byte[parts[1].length() / 2];
            for (int i = 0; i < data.length; i++)
                data[i] = (byte) Integer.parseInt(parts[1].substring(2 * i, 2 * i + 2), 16);
            long fp = new DataInputStream(new ByteArrayInputStream(data)).readLong();
            Class<?> cls = db.getClassByFingerprint(fp);
            if (cls == null) { System.out.println("UNKNOWN " + parts[0]); bad++; continue; }
            Object msg = cls.getConstructor(byte[].class).newInstance((Object) data);
            ByteArrayOutputStream bos = new ByteArrayOutputStream();
            ((LCMEncodable) msg).encode(new DataOutputStream(bos));
            boolean same = Arrays.equals(bos.toByteArray(), data);
            System.out.println((same ? "OK " : "DIFFERENT ") + parts[0] + " " + cls.getName());
            if (!same) bad++;
        }
        System.exit(bad == 0 ? 0 : 1);
    }
}
"""


@pytest.mark.skipif(not have_java(), reason="needs java, javac, javap, lcm.jar and the types jar (make lcmtypes)")
def test_lcm_spy_decoder_decodes_every_channel(tmp_path):
    src = tmp_path / "SpyDecodeCheck.java"
    src.write_text(JAVA_CHECK)
    cp = ":".join([LCM_JAR, "/usr/share/java/jchart2d.jar", JAR])
    comp = subprocess.run(["javac", "-nowarn", "-cp", cp, "-d", str(tmp_path), str(src)], capture_output=True,
                          text=True, timeout=120)
    assert comp.returncode == 0, comp.stderr
    sent = sample_messages()
    (tmp_path / "msgs.txt").write_text("".join("%s %s\n" % (ch, data.hex()) for ch, data in sent.items()))
    run = subprocess.run(["java", "-cp", cp + ":" + str(tmp_path), "SpyDecodeCheck", str(tmp_path / "msgs.txt")],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    for ch, cls in cheetah_lcm.channel_types().items():
        assert "OK %s cheetah.%s" % (ch, cls.__name__) in run.stdout


def test_lcm_spy_script_check_mode():
    if not have_java():
        pytest.skip("needs java and the jars")
    out = subprocess.run(["bash", "scripts/lcm-spy.sh", "--build", BUILD, "--check"], cwd=ROOT,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    for t in LCM_TYPES:
        assert "found cheetah.%s" % t in out.stdout
