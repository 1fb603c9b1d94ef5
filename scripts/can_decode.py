#!/usr/bin/env python3
"""Decodes Mini Cheetah motor-controller CAN frames (docs/can.md) from candump logs or a live bus.

    can_decode.py [--firmware v1|v2] [--json] [--summary] [--quiet] [--compare-dbc [--dbc FILE]] LOG... | -
    can_decode.py --live socketcan:vcan0 | udp:can0[@PORT] [--count N] [--seconds S] [--log FILE] [...]

Input lines may be in `candump -L` form `(1700000000.123456) vcan0 001#0123...`, in candump's default form
`  vcan0  001   [8]  01 23 ...`, or bare `001#0123...` (cansend's form).  Blank lines and lines starting
with `#` are skipped; any other line that is none of these is an error (reported with file:line).

Every frame prints one line: time, interface, id, kind and fields, e.g.
    (1797055742.864404) can0 001 command motor=1 p_des=+0.14744 v_des=+0.905 kp=10.134 kd=0.3443 t_ff=+1.358
    (1797055742.864423) can0 000 reply   motor=1 p=-0.00019 v=-0.016 t=+3.160
Kinds: command, special (enter/exit/zero/unknown), reply, malformed (a DLC the protocol does not have),
other (remote or extended frames, error frames).  Commands for ids other than 1..3 are decoded but marked
`(no motor on a leg bus)`.

--summary   counts per kind and per motor, and the pairing of commands with replies (every frame to a
            motor 1..3 should be followed by one reply from it: the firmware answers short frames and
            unknown special frames too, as the ordinary commands they are to it)
--compare-dbc  decodes every frame a second time with cantools and the DBC (--dbc FILE; default
            docs/mini_cheetah_motor.dbc, or docs/mini_cheetah_motor_v1.dbc for --firmware v1) and compares
            every field; exit status 1 when a field differs by more than 1e-4 of a quantum
--live      reads a bus instead of logs: socketcan:<if> through python-can's SocketCAN interface (needs a
            kernel with AF_CAN), udp:<bus> through the project's loopback-multicast fallback bus (the same
            group and port rule as legboard/can_udp.c); --log FILE also writes the frames in candump -L form
Exit status: 0, 1 (unparseable line, or --compare-dbc mismatch), 2 (bad usage, unreadable file, no bus).
"""
import argparse
import json
import os
import re
import socket
import struct
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# --- the protocol (DESIGN.md section 6), written independently of legboard/mc_protocol.c ----------------
MASTER_ID = 0
MOTOR_IDS = (1, 2, 3)
MOTOR_NAMES = {1: "abad", 2: "hip", 3: "knee"}
SPECIAL = {0xFC: "enter", 0xFD: "exit", 0xFE: "zero"}
HEADROOM_V_MAX = 40.0  # the firmware packs the headroom byte over 0..40 V
HEADROOM_V_PER_COUNT = HEADROOM_V_MAX / 255
RANGES = {  # field: (min, max, bits)
    "v2": {"p": (-12.5, 12.5, 16), "v": (-65.0, 65.0, 12), "kp": (0.0, 500.0, 12), "kd": (0.0, 5.0, 12),
           "t": (-18.0, 18.0, 12)},
}
RANGES["v1"] = dict(RANGES["v2"], v=(-45.0, 45.0, 12))


def uint_to_float(u, lo, hi, bits):
    return u * (hi - lo) / ((1 << bits) - 1) + lo


def quantum(lo, hi, bits):
    return (hi - lo) / ((1 << bits) - 1)


def command_fields(d, r):
    """The five fields of an 8-byte command (also of a special frame read as a command)."""
    p = d[0] << 8 | d[1]
    v = d[2] << 4 | d[3] >> 4
    kp = (d[3] & 0xF) << 8 | d[4]
    kd = d[5] << 4 | d[6] >> 4
    t = (d[6] & 0xF) << 8 | d[7]
    return {"p_des": uint_to_float(p, *r["p"]), "v_des": uint_to_float(v, *r["v"]),
            "kp": uint_to_float(kp, *r["kp"]), "kd": uint_to_float(kd, *r["kd"]), "t_ff": uint_to_float(t, *r["t"])}


def reply_fields(d, r):
    p = d[1] << 8 | d[2]
    v = d[3] << 4 | d[4] >> 4
    t = (d[4] & 0xF) << 8 | d[5]
    out = {"motor_id": d[0], "p": uint_to_float(p, *r["p"]), "v": uint_to_float(v, *r["v"]),
           "t": uint_to_float(t, *r["t"])}
    if len(d) == 7:
        out["headroom"] = d[6] * HEADROOM_V_PER_COUNT
    return out


CAN_EFF_FLAG, CAN_RTR_FLAG, CAN_ERR_FLAG = 0x80000000, 0x40000000, 0x20000000


class Frame:
    __slots__ = ("ts", "iface", "can_id", "data", "extended", "remote", "error")

    def __init__(self, can_id, data, ts=None, iface="", extended=False, remote=False, error=False):
        self.ts, self.iface, self.can_id, self.data = ts, iface, can_id, bytes(data)
        self.extended, self.remote, self.error = extended, remote, error

    def candump_line(self):
        ident = "%08X" % self.can_id if self.extended else "%03X" % self.can_id
        body = "R" if self.remote else self.data.hex().upper()
        return "(%.6f) %s %s#%s" % (self.ts if self.ts is not None else time.time(), self.iface or "can0", ident, body)


def decode(frame, firmware="v2"):
    """A dict: kind, id, and the fields of the kind."""
    r = RANGES[firmware]
    d, cid = frame.data, frame.can_id
    out = {"id": cid, "dlc": len(d)}
    if frame.error or frame.extended or frame.remote:
        out.update(kind="other", what="error frame" if frame.error else "extended id" if frame.extended else "remote frame")
        return out
    if cid == MASTER_ID:
        if len(d) in (6, 7):
            out.update(kind="reply", **reply_fields(d, r))
            out["known_motor"] = out["motor_id"] in MOTOR_IDS
        else:
            out.update(kind="malformed", what="reply with DLC %d (6 or 7 expected)" % len(d))
        return out
    if len(d) != 8:
        out.update(kind="malformed", what="command with DLC %d (8 expected)" % len(d))
        return out
    out["known_motor"] = cid in MOTOR_IDS
    if d[:7] == b"\xff" * 7:
        out.update(kind="special", code=d[7], name=SPECIAL.get(d[7], "unknown"))
        return out
    out.update(kind="command", **command_fields(d, r))
    return out


def format_decoded(frame, dec):
    ident = ("%08X" if frame.extended else "%03X") % frame.can_id
    if frame.ts is not None:
        head = "(%.6f) %s %s" % (frame.ts, frame.iface or "-", ident)
    else:
        head = "%s %s" % (frame.iface, ident) if frame.iface else ident
    k = dec["kind"]
    if k == "command":
        s = "command motor=%d p_des=%+.5f v_des=%+.3f kp=%.3f kd=%.4f t_ff=%+.3f" % (
            dec["id"], dec["p_des"], dec["v_des"], dec["kp"], dec["kd"], dec["t_ff"])
    elif k == "special":
        s = "special motor=%d %s (%02X)" % (dec["id"], dec["name"], dec["code"])
    elif k == "reply":
        s = "reply   motor=%d p=%+.5f v=%+.3f t=%+.3f" % (dec["motor_id"], dec["p"], dec["v"], dec["t"])
        if "headroom" in dec:
            s += " headroom=%.1fV" % dec["headroom"]
        if not dec["known_motor"]:
            s += " (not a motor of a leg)"
    else:
        s = "%s %s" % (k, dec["what"])
    if k in ("command", "special") and not dec["known_motor"]:
        s += " (no motor on a leg bus)"
    return head + " " + s


# --- input ----------------------------------------------------------------------------------------------
LOG_RE = re.compile(r"^\((?P<ts>[0-9.]+)\)\s+(?P<iface>\S+)\s+(?P<id>[0-9A-Fa-f]{1,8})#(?P<body>R\d?|[0-9A-Fa-f]*)\s*$")
BARE_RE = re.compile(r"^(?P<id>[0-9A-Fa-f]{1,8})#(?P<body>R\d?|[0-9A-Fa-f]*)\s*$")
# candump default output: "  vcan0  001   [8]  01 02 ..." (also with -t timestamps in front)
PLAIN_RE = re.compile(r"^\s*(?:\((?P<ts>[0-9.]+)\)\s+)?(?P<iface>\S+)\s+(?P<id>[0-9A-Fa-f]{3}|[0-9A-Fa-f]{8})\s+"
                      r"\[(?P<dlc>\d)\]\s*(?P<body>(?:[0-9A-Fa-f]{2}\s*)*|remote request)\s*$")


def parse_line(line):
    """A Frame, None for a blank or comment line; raises ValueError for anything else."""
    s = line.strip()
    if not s or s.startswith("#"):
        return None
    m = LOG_RE.match(s) or BARE_RE.match(s)
    if m:
        ident, body = m.group("id"), m.group("body")
        ts = float(m.group("ts")) if "ts" in m.groupdict() and m.group("ts") else None
        iface = m.groupdict().get("iface") or ""
        if len(body) % 2 and not body.startswith("R"):
            raise ValueError("odd number of hex digits")
        data = b"" if body.startswith("R") else bytes.fromhex(body)
        if len(data) > 8:
            raise ValueError("more than 8 data bytes")
        cid = int(ident, 16)
        return Frame(cid & 0x1FFFFFFF, data, ts, iface, extended=len(ident) == 8, remote=body.startswith("R"),
                     error=bool(cid & CAN_ERR_FLAG) and len(ident) == 8)
    m = PLAIN_RE.match(line.rstrip("\n"))
    if m:
        body = m.group("body")
        data = b"" if body.startswith("remote") else bytes.fromhex(body.replace(" ", ""))
        if not body.startswith("remote") and len(data) != int(m.group("dlc")):
            raise ValueError("[%s] but %d data bytes" % (m.group("dlc"), len(data)))
        ts = float(m.group("ts")) if m.group("ts") else None
        return Frame(int(m.group("id"), 16), data, ts, m.group("iface"), extended=len(m.group("id")) == 8,
                     remote=body.startswith("remote"))
    raise ValueError("not a candump line")


def frames_from_files(paths, errors):
    for path in paths:
        f = sys.stdin if path == "-" else open(path, encoding="utf-8", errors="replace")
        with f:
            for n, line in enumerate(f, 1):
                try:
                    fr = parse_line(line)
                except ValueError as e:
                    errors.append("%s:%d: %s: %r" % (path, n, e, line.strip()[:80]))
                    continue
                if fr is not None:
                    yield fr


def udp_bus_port(bus):
    """Port of udp:<bus>[@port], the rule of legboard/can_udp.c."""
    if "@" in bus:
        name, port = bus.split("@", 1)
        if not port.isdigit() or not 1024 <= int(port) <= 65535:
            raise ValueError("udp:%s: port after '@' must be 1024..65535" % bus)
        return int(port)
    if not bus:
        raise ValueError("udp: empty bus name")
    i = len(bus)
    while i > 0 and bus[i - 1].isdigit():
        i -= 1
    if i < len(bus) and len(bus) - i <= 3:
        return 17600 + int(bus[i:])
    h = 2166136261
    for b in bus.encode():
        h = ((h ^ b) * 16777619) & 0xFFFFFFFF
    return 18000 + h % 2000


UDP_GROUP = "239.255.67.1"
CAN_FRAME = struct.Struct("<IB3x8s")  # struct can_frame: can_id, can_dlc, pad, res0, len8_dlc, data[8]


def frame_from_can_struct(raw, ts, iface):
    can_id, dlc, data = CAN_FRAME.unpack(raw)
    dlc = min(dlc, 8)
    return Frame(can_id & (0x1FFFFFFF if can_id & CAN_EFF_FLAG else 0x7FF), data[:dlc], ts, iface,
                 extended=bool(can_id & CAN_EFF_FLAG), remote=bool(can_id & CAN_RTR_FLAG),
                 error=bool(can_id & CAN_ERR_FLAG))


def frames_live(address, seconds, count):
    scheme, _, where = address.partition(":")
    if not where:
        raise ValueError("--live %s: expected socketcan:<ifname> or udp:<bus>" % address)
    deadline = None if seconds is None else time.monotonic() + seconds
    left = lambda: None if deadline is None else max(0.0, deadline - time.monotonic())
    n = 0
    if scheme == "socketcan":
        import can  # python-can
        try:
            bus = can.Bus(interface="socketcan", channel=where, receive_own_messages=False)
        except (OSError, can.CanError, AttributeError, ValueError) as e:
            raise ValueError("--live %s: %s (this kernel has no AF_CAN? try udp:<bus> or docs/vcan.md)" % (address, e))
        try:
            while count is None or n < count:
                wait = left()
                if wait == 0.0:
                    break
                msg = bus.recv(timeout=0.5 if wait is None else min(wait, 0.5))
                if msg is None:
                    continue
                n += 1
                yield Frame(msg.arbitration_id, bytes(msg.data[:msg.dlc]), msg.timestamp, where,
                            extended=msg.is_extended_id, remote=msg.is_remote_frame, error=msg.is_error_frame)
        finally:
            bus.shutdown()
    elif scheme == "udp":
        port = udp_bus_port(where)
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        s.bind(("", port))
        s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
                     socket.inet_aton(UDP_GROUP) + socket.inet_aton("127.0.0.1"))
        iface = where.split("@")[0]
        try:
            while count is None or n < count:
                wait = left()
                if wait == 0.0:
                    break
                s.settimeout(0.5 if wait is None else min(wait, 0.5))
                try:
                    raw = s.recv(64)
                except socket.timeout:
                    continue
                if len(raw) != CAN_FRAME.size:
                    continue  # not a struct can_frame (the C side counts these as malformed)
                n += 1
                yield frame_from_can_struct(raw, time.time(), iface)
        finally:
            s.close()
    else:
        raise ValueError("--live %s: unknown transport %r (socketcan or udp)" % (address, scheme))


# --- cantools comparison --------------------------------------------------------------------------------
class DbcComparer:
    def __init__(self, path, firmware):
        import cantools
        self.db = cantools.database.load_file(path)
        self.r = RANGES[firmware]
        self.compared = self.mismatches = self.not_in_dbc = 0
        self.problems = []

    def compare(self, frame, dec):
        if dec["kind"] not in ("command", "special", "reply"):
            return
        try:
            msg = self.db.get_message_by_frame_id(frame.can_id)
        except KeyError:
            self.not_in_dbc += 1
            return
        got = msg.decode(frame.data, decode_choices=False, allow_truncated=True)
        if dec["kind"] == "special":  # the DBC has no special frames: compare their fields as a command's
            ours = command_fields(frame.data, self.r)
        else:
            ours = {k: v for k, v in dec.items() if k in got}
        want_names = set(ours) - {"motor_id"} if dec["kind"] == "reply" else set(ours)
        missing = want_names - set(got)
        quanta = {"p_des": "p", "p": "p", "v_des": "v", "v": "v", "kp": "kp", "kd": "kd", "t_ff": "t", "t": "t"}
        bad = sorted(missing)
        for name, value in ours.items():
            if name not in got:
                continue
            q = quantum(*self.r[quanta[name]]) if name in quanta else HEADROOM_V_PER_COUNT if name == "headroom" else 1.0
            if abs(float(got[name]) - value) > 1e-4 * q:
                bad.append("%s ours %.9g dbc %.9g" % (name, value, got[name]))
        self.compared += 1
        if bad:
            self.mismatches += 1
            if len(self.problems) < 20:
                self.problems.append("%s: %s" % (frame.candump_line(), "; ".join(bad)))


# --- summary --------------------------------------------------------------------------------------------
class Summary:
    def __init__(self):
        self.kinds = {}
        self.per_motor = {m: {"commands": 0, "specials": 0, "replies": 0} for m in MOTOR_IDS}
        self.pending = {m: 0 for m in MOTOR_IDS}
        self.unanswered = 0
        self.extra_replies = 0

    def add(self, dec):
        k = dec["kind"]
        self.kinds[k] = self.kinds.get(k, 0) + 1
        # The firmware answers every frame to its id: a short frame and an unknown special frame are
        # ordinary commands to it.
        if k in ("command", "special", "malformed") and dec["id"] in MOTOR_IDS:
            m = dec["id"]
            self.per_motor[m]["commands" if k == "command" else "specials"] += 1
            self.pending[m] += 1
        elif k == "reply" and dec["known_motor"]:
            m = dec["motor_id"]
            self.per_motor[m]["replies"] += 1
            if self.pending[m] > 0:
                self.pending[m] -= 1
            else:
                self.extra_replies += 1

    def lines(self):
        out = ["frames: " + ", ".join("%s %d" % kv for kv in sorted(self.kinds.items())) if self.kinds else "frames: none"]
        for m, c in self.per_motor.items():
            out.append("motor %d (%s): %d commands, %d special, %d replies" % (m, MOTOR_NAMES[m], c["commands"],
                                                                          c["specials"], c["replies"]))
        out.append("unanswered: %d, replies without a request: %d" % (sum(self.pending.values()), self.extra_replies))
        return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog="see docs/can.md")
    ap.add_argument("logs", nargs="*", help="candump logs ('-' for stdin)")
    ap.add_argument("--firmware", choices=("v1", "v2"), default="v2", help="ranges of the motor firmware")
    ap.add_argument("--json", action="store_true", help="one JSON object per frame")
    ap.add_argument("--summary", action="store_true", help="counts and command/reply pairing at the end")
    ap.add_argument("--quiet", action="store_true", help="no per-frame lines")
    ap.add_argument("--compare-dbc", action="store_true", help="check every field against cantools and the DBC")
    ap.add_argument("--dbc", metavar="FILE", help="the DBC for --compare-dbc (default: docs/ for the firmware)")
    ap.add_argument("--live", metavar="ADDRESS", help="socketcan:<if> or udp:<bus> instead of logs")
    ap.add_argument("--seconds", type=float, help="with --live: stop after this long")
    ap.add_argument("--count", type=int, help="with --live: stop after this many frames")
    ap.add_argument("--log", metavar="FILE", help="with --live: also write the frames in candump -L form")
    a = ap.parse_args(argv)
    if bool(a.logs) == bool(a.live):
        ap.print_usage(sys.stderr)
        print("can_decode.py: give log files or --live ADDRESS (one of them)", file=sys.stderr)
        return 2
    comparer = None
    if a.compare_dbc:
        path = a.dbc or os.path.join(ROOT, "docs", "mini_cheetah_motor%s.dbc" % ("_v1" if a.firmware == "v1" else ""))
        try:
            comparer = DbcComparer(path, a.firmware)
        except ImportError:
            print("can_decode.py: --compare-dbc needs cantools (pip install cantools)", file=sys.stderr)
            return 2
        except Exception as e:  # cantools raises its own parse errors
            print("can_decode.py: %s: %s" % (path, e), file=sys.stderr)
            return 2
    errors = []
    log = None
    try:
        if a.live:
            source = frames_live(a.live, a.seconds, a.count)
            if a.log:
                log = open(a.log, "w", encoding="utf-8")
        else:
            for p in a.logs:
                if p != "-" and not os.path.isfile(p):
                    print("can_decode.py: %s: no such file" % p, file=sys.stderr)
                    return 2
            source = frames_from_files(a.logs, errors)
        summary = Summary()
        n = 0
        for fr in source:
            n += 1
            dec = decode(fr, a.firmware)
            summary.add(dec)
            if comparer:
                comparer.compare(fr, dec)
            if log:
                log.write(fr.candump_line() + "\n")
                log.flush()
            if a.quiet:
                continue
            if a.json:
                rec = dict(dec, ts=fr.ts, iface=fr.iface, data=fr.data.hex().upper())
                print(json.dumps(rec, sort_keys=True))
            else:
                print(format_decoded(fr, dec))
            sys.stdout.flush()
    except ValueError as e:
        print("can_decode.py: %s" % e, file=sys.stderr)
        return 2
    except OSError as e:
        print("can_decode.py: %s" % e, file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        pass
    finally:
        if log:
            log.close()
    status = 0
    for e in errors[:20]:
        print("can_decode.py: %s" % e, file=sys.stderr)
    if errors:
        print("can_decode.py: %d unparseable lines" % len(errors), file=sys.stderr)
        status = 1
    out = sys.stderr if a.json else sys.stdout
    if a.summary:
        for line in summary.lines():
            print("# " + line, file=out)
    if comparer:
        print("# cantools: %d frames compared field by field, %d mismatches, %d ids not in the DBC"
              % (comparer.compared, comparer.mismatches, comparer.not_in_dbc), file=out)
        for p in comparer.problems:
            print("can_decode.py: DBC mismatch: %s" % p, file=sys.stderr)
        if comparer.mismatches:
            status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())
