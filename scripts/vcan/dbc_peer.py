#!/usr/bin/env python3
"""An independent peer of a running leg board on a SocketCAN bus: python-can sends frames encoded with
cantools and the DBC, the board's replies are decoded with the DBC, and scripts/can_decode.py --live
watches the same bus through python-can.  Nothing here uses the project's C code.  With --decode-log,
a candump log of the whole run is then decoded by scripts/can_decode.py and compared field by field with
cantools (in this process: under emulation every python start and cantools import costs seconds).

Run inside the test guest with cheetah-legboard on the bus.  Prints `PASS name` / `FAIL name: why` /
`SKIP name: why` lines and exits with the number of failures.
Usage: dbc_peer.py <ifname> <dbc> [--motor ID] [--decode-log CANDUMP_LOG]
"""
import os
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
import can_decode  # noqa: E402  (scripts/)

SPECIAL = b"\xff" * 7


PEER_TESTS = ("python_can_enter_motor_mode", "python_can_dbc_command", "python_can_one_reply_each",
              "can_decode_live_socketcan")


def decode_log(path, with_dbc, dbc_path):
    """candump_log_decodes: every line decodes; with the DBC, cantools agrees on every field."""
    import contextlib
    import io
    out = io.StringIO()
    args = ["--summary", "--quiet"] + (["--compare-dbc", "--dbc", dbc_path] if with_dbc else []) + [path]
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        rc = can_decode.main(args)
    text = out.getvalue()
    for line in text.splitlines():
        print("  " + line)
    ok = rc == 0 and "frames: none" not in text and (not with_dbc or ", 0 mismatches" in text)
    return ok, "decoder exit %d: %s" % (rc, " ".join(text.splitlines()[-3:]))


def main():
    import argparse
    ap = argparse.ArgumentParser()
    ap.add_argument("iface")
    ap.add_argument("dbc")
    ap.add_argument("--motor", type=int, default=2)
    ap.add_argument("--decode-log")
    a = ap.parse_args()
    try:
        import can  # noqa: F401  (python-can, used by can_decode's live reader too)
        import cantools
    except ImportError as e:
        for t in PEER_TESTS:
            print("SKIP %s: %s has no python-can or cantools (%s)" % (t, sys.executable, e))
        if a.decode_log:
            ok, why = decode_log(a.decode_log, False, a.dbc)
            print(("PASS candump_log_decodes" if ok else "FAIL candump_log_decodes: " + why) +
                  " (without cantools: not compared with the DBC)")
            return 0 if ok else 1
        return 0
    iface, dbc_path, motor = a.iface, a.dbc, a.motor
    t_start = time.monotonic()
    db = cantools.database.load_file(dbc_path)
    cmd_msg, reply_msg = db.get_message_by_frame_id(motor), db.get_message_by_frame_id(0)
    t_sig = reply_msg.get_signal_by_name("t")
    fails = 0

    def report(ok, name, why=""):
        nonlocal fails
        print(("PASS %s" % name) if ok else ("FAIL %s: %s" % (name, why)))
        print("  (%.1f s)" % (time.monotonic() - t_start))
        sys.stdout.flush()
        fails += 0 if ok else 1

    # The watcher: can_decode.py's live reader on its own socket, started first.
    watched, stop_at = [], [time.monotonic() + 120.0]

    def watch():
        for fr in can_decode.frames_live("socketcan:" + iface, 120.0, None):
            watched.append(fr)
            if time.monotonic() > stop_at[0]:
                break
    watcher = threading.Thread(target=watch, daemon=True)
    watcher.start()

    bus = can.Bus(interface="socketcan", channel=iface, can_filters=[{"can_id": 0, "can_mask": 0x7FF}])
    sent = replies = 0

    def send(data):
        nonlocal sent
        bus.send(can.Message(arbitration_id=motor, data=data, is_extended_id=False))
        sent += 1

    def reply(timeout):
        """The next reply of our motor, decoded with the DBC (other motors' replies are skipped)."""
        nonlocal replies
        end = time.monotonic() + timeout
        while True:
            msg = bus.recv(timeout=max(0.0, end - time.monotonic()))
            if msg is None:
                return None
            d = reply_msg.decode(bytes(msg.data), decode_choices=False, allow_truncated=True)
            if d["motor_id"] == motor:
                replies += 1
                return d

    try:
        time.sleep(1.0)  # the watcher's socket is bound
        entered = None
        for _ in range(20):
            send(SPECIAL + b"\xfc")
            entered = reply(1.0)
            if entered:
                break
        report(entered is not None, "python_can_enter_motor_mode", "no reply to the enter frame from motor %d" % motor)
        t_ff = 4.0
        data = cmd_msg.encode({"p_des": 0.0, "v_des": 0.0, "kp": 0.0, "kd": 0.0, "t_ff": t_ff})
        want = cmd_msg.decode(data)["t_ff"]  # what the motor unpacks
        got, d, misses = None, None, 0
        for _ in range(200 if entered else 0):  # the feed-forward filter settles; repeats feed the watchdog
            send(data)
            d = reply(2.0)
            misses += d is None
            if d is not None and abs(d["t"] - want) <= 2 * t_sig.scale:
                got = d
                break
            if misses > 5:
                break
            time.sleep(0.002)
        report(got is not None, "python_can_dbc_command",
               "motor %d never answered a DBC-encoded t_ff of %.4f N m with that torque (last %s)" % (motor, want, d))
        send(SPECIAL + b"\xfd")
        reply(2.0)
        while reply(0.5) is not None:  # drain late replies
            pass
        report(sent == replies, "python_can_one_reply_each", "%d frames sent, %d replies" % (sent, replies))
    finally:
        bus.shutdown()
    time.sleep(0.5)
    stop_at[0] = 0.0
    watcher.join(timeout=5.0)
    decoded = [can_decode.decode(f) for f in watched]
    cmds = [d for d in decoded if d["kind"] == "command" and d["id"] == motor and abs(d["t_ff"] - want) < 1e-6]
    reps = [d for d in decoded if d["kind"] == "reply" and d["motor_id"] == motor]
    report(len(cmds) >= 1 and len(reps) >= len(cmds), "can_decode_live_socketcan",
           "the live decoder saw %d frames, %d of the commands, %d replies" % (len(watched), len(cmds), len(reps)))
    if a.decode_log:
        time.sleep(0.5)  # candump writes the last frames
        ok, why = decode_log(a.decode_log, True, dbc_path)
        report(ok, "candump_log_decodes", why)
    return fails


if __name__ == "__main__":
    sys.exit(main())
