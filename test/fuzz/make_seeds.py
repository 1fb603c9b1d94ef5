#!/usr/bin/env python3
"""Writes the committed seed corpora of the fuzz targets into test/fuzz/corpus/<target>/ (docs/reliability.md).

  python3 test/fuzz/make_seeds.py [--build build]

Seeds are real inputs: LCM messages as the processes publish them (the generated Python types; values of a
robot standing and trotting), the CAN frames of test/data/can_sample.log (a recorded stand-up and trot), and
the RPC instances rpc-bench writes (--write-instances).  The YAML targets are seeded by scripts/fuzz.py with
the files under config/ at run time, so they have no copies here.  Rerun after a message type changes.
"""
import argparse
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CORPUS = os.path.join(ROOT, "test", "fuzz", "corpus")


def write(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def lcm_seeds():
    from cheetah import imu_t, motor_state_t, motor_torque_t, operator_command_t, sim_control_t, sim_truth_t
    q_stand = [0.0, -0.8, 1.6] * 4
    imu = imu_t()
    imu.utime, imu.accel_B, imu.gyro_B, imu.quat_WB = 1000, [0.0, 0.0, 9.81], [0.0, 0.0, 0.01], [1.0, 0.0, 0.0, 0.0]
    write("lcm_ctrl", "imu_at_rest", bytes([0]) + imu.encode())
    for name, gait, mode, vx, seq in (("stand_up", "stand", 1, 0.0, 1), ("trot_1mps", "trot", 3, 1.0, 250),
                                      ("estop", "stand", 4, 0.0, 900)):
        c = operator_command_t()
        c.utime, c.seq, c.v_des_B, c.yaw_rate_des, c.body_height = 20000 * seq, seq, [vx, 0.0], 0.2, 0.0
        c.gait, c.mode, c.estop = gait, mode, name == "estop"
        write("lcm_ctrl", "operator_" + name, bytes([1]) + c.encode())
    t = sim_truth_t()
    t.utime, t.step = 2000000, 4000
    t.p_W, t.quat_WB, t.v_W, t.omega_B = [0.1, 0.0, 0.29], [1.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.0, 0.1]
    t.q, t.qd = q_stand, [0.0] * 12
    t.p_foot_W = [0.19, -0.11, 0.0, 0.19, 0.11, 0.0, -0.19, -0.11, 0.0, -0.19, 0.11, 0.0]
    t.f_foot_W = [0.0, 0.0, 22.0] * 4
    t.real_time_factor = 1.0
    write("lcm_operator", "truth_standing", bytes([0]) + t.encode())
    for leg in range(4):
        m = motor_state_t()
        m.utime, m.step, m.q, m.qd = 1000 * (leg + 1), leg + 1, q_stand[:3], [0.0, 0.3, -0.3]
        write("lcm_legboard", "state_leg%d" % leg, bytes([leg]) + m.encode())
        tq = motor_torque_t()
        tq.utime, tq.step, tq.tau = 1000 * (leg + 1), leg + 1, [0.5, -3.0, 6.0]
        write("lcm_sim", "torque_leg%d" % leg, bytes([leg]) + tq.encode())
    for name, cmd, impulse in (("pause", 0, [0.0] * 3), ("push", 3, [0.0, 4.0, 0.0]), ("quit", 4, [0.0] * 3)):
        c = sim_control_t()
        c.utime, c.command, c.impulse_W, c.point_B = 5000, cmd, impulse, [0.0, 0.0, 0.0]
        write("lcm_sim", "control_" + name, bytes([4]) + c.encode())


def can_frames(path):
    pat = re.compile(r"^\(\S+\)\s+\S+\s+([0-9A-Fa-f]+)#([0-9A-Fa-f]*)\s*$")
    with open(path) as f:
        for line in f:
            m = pat.match(line)
            if m:
                data = bytes.fromhex(m.group(2))
                yield int(m.group(1), 16), data


def record(can_id, data):
    return struct.pack("<IB", can_id, len(data)) + data.ljust(8, b"\0")


def can_seeds():
    for log in ("can_sample.log", "can_sample_v1_dlc7.log"):
        frames = list(can_frames(os.path.join(ROOT, "test", "data", log)))
        to_board = [record(i, d) for i, d in frames if i != 0]
        to_host = [record(i, d) for i, d in frames if i == 0]
        stem = os.path.splitext(log)[0]
        for k in range(0, len(to_board), 24):
            write("can_legboard", "%s_%03d" % (stem, k // 24), b"".join(to_board[k:k + 24]))
        for k in range(0, len(to_host), 24):
            write("can_host", "%s_%03d" % (stem, k // 24), (b"\1" if "v1" in stem else b"\0") + b"".join(to_host[k:k + 24]))


def rpc_seeds(build):
    bench = os.path.join(ROOT, build, "bin", "rpc-bench")
    with tempfile.TemporaryDirectory() as td:
        subprocess.run([bench, "--write-instances", td], check=True, stdout=subprocess.DEVNULL)
        for name in sorted(os.listdir(td)):
            d = os.path.join(CORPUS, "rpc_instance_json")
            os.makedirs(d, exist_ok=True)
            shutil.copy(os.path.join(td, name), os.path.join(d, name))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    a = ap.parse_args()
    sys.path.insert(0, os.path.join(ROOT, a.build, "lcmtypes", "python"))
    lcm_seeds()
    can_seeds()
    rpc_seeds(a.build)
    for t in sorted(os.listdir(CORPUS)):
        print("%-20s %d seeds" % (t, len(os.listdir(os.path.join(CORPUS, t)))))


if __name__ == "__main__":
    main()
