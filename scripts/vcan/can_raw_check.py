#!/usr/bin/env python3
"""SocketCAN raw-socket checks with Python's socket.AF_CAN, independent of the project's code.

Run inside the test guest (vcan buses up).  Prints one `PASS name` / `FAIL name: why` line per check
and exits with the number of failures.
Usage: can_raw_check.py <bus-a> <bus-b>   (two different vcan interfaces)
"""
import errno
import os
import select
import socket
import struct
import sys

FRAME = struct.Struct("=IB3x8s")  # struct can_frame: can_id, len, pad, res0, len8_dlc, data[8]
RCVBUF_BYTES = 4 * 1024 * 1024
SO_RCVBUFFORCE = getattr(socket, "SO_RCVBUFFORCE", 33)


def open_raw(bus, filters=None):
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    try:
        s.setsockopt(socket.SOL_SOCKET, SO_RCVBUFFORCE, RCVBUF_BYTES)
    except OSError:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, RCVBUF_BYTES)
    if filters is not None:
        s.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FILTER,
                     b"".join(struct.pack("=II", i, m) for i, m in filters))
    s.bind((bus,))
    return s


def send(s, can_id, data):
    s.send(FRAME.pack(can_id, len(data), data.ljust(8, b"\0")))


def recv(s, timeout_s):
    r, _, _ = select.select([s], [], [], timeout_s)
    if not r:
        return None
    can_id, dlc, data = FRAME.unpack(s.recv(FRAME.size))
    return can_id, data[:dlc]


def check_roundtrip(a, b):
    """Every DLC 0..8 and ids across the 11-bit range arrive exactly, in order."""
    tx, rx = open_raw(a), open_raw(a)
    sent = []
    for k in range(600):
        can_id = (k * 37) % 0x800
        data = bytes((k + j) & 0xFF for j in range(k % 9))
        sent.append((can_id, data))
    window = 32  # bound the frames in flight: the emulated receiver is slow
    got = []
    for i, (can_id, data) in enumerate(sent):
        send(tx, can_id, data)
        if i >= window:
            f = recv(rx, 5.0)
            if f is None:
                return f"frame {len(got)} not received"
            got.append(f)
    while len(got) < len(sent):
        f = recv(rx, 5.0)
        if f is None:
            return f"{len(sent) - len(got)} of {len(sent)} frames not received"
        got.append(f)
    for k, (s_, g) in enumerate(zip(sent, got)):
        if s_ != g:
            return f"frame {k}: sent {s_[0]:03X}#{s_[1].hex()} got {g[0]:03X}#{g[1].hex()}"
    if recv(rx, 0.2) is not None:
        return "an extra frame arrived"
    return None


def check_filter(a, b):
    """A CAN_RAW_FILTER on id 0x001 passes 0x001 only."""
    tx, rx = open_raw(a), open_raw(a, filters=[(0x001, socket.CAN_SFF_MASK)])
    send(tx, 0x002, b"\x02")
    send(tx, 0x101, b"\x03")
    send(tx, 0x001, b"\x01\xAA")
    f = recv(rx, 5.0)
    if f != (0x001, b"\x01\xAA"):
        return f"expected 001#01AA first, got {f}"
    if recv(rx, 0.2) is not None:
        return "a filtered-out frame arrived"
    return None


def check_extended(a, b):
    """A 29-bit id keeps its CAN_EFF_FLAG and all 29 bits."""
    tx, rx = open_raw(a), open_raw(a)
    can_id = socket.CAN_EFF_FLAG | 0x1ABCDE12
    send(tx, can_id, b"\xDE\xAD\xBE\xEF")
    f = recv(rx, 5.0)
    if f != (can_id, b"\xDE\xAD\xBE\xEF"):
        return f"got {f}"
    return None


def check_bus_isolation(a, b):
    """A frame on one bus is not seen on another."""
    tx, rx_b, rx_a = open_raw(a), open_raw(b), open_raw(a)
    send(tx, 0x321, b"\x55")
    if recv(rx_a, 5.0) != (0x321, b"\x55"):
        return f"frame not seen on {a}"
    if recv(rx_b, 0.3) is not None:
        return f"frame sent on {a} appeared on {b}"
    return None


def check_oversize_refused(a, b):
    """The kernel refuses a classic frame with DLC 9 (the raw socket validates frames)."""
    tx = open_raw(a)
    try:
        tx.send(FRAME.pack(0x123, 9, b"\0" * 8))
    except OSError as e:
        return None if e.errno == errno.EINVAL else f"unexpected error {e}"
    return "DLC 9 was accepted"


def main():
    if len(sys.argv) != 3 or sys.argv[1] == sys.argv[2]:
        print(__doc__, file=sys.stderr)
        return 2
    a, b = sys.argv[1], sys.argv[2]
    if not hasattr(socket, "AF_CAN"):
        print("FAIL af_can_available: this Python has no socket.AF_CAN")
        return 1
    fails = 0
    for name, fn in (("af_can_raw_roundtrip", check_roundtrip), ("af_can_filter", check_filter),
                     ("af_can_extended_id", check_extended), ("af_can_bus_isolation", check_bus_isolation),
                     ("af_can_dlc9_refused", check_oversize_refused)):
        try:
            why = fn(a, b)
        except OSError as e:
            why = f"{type(e).__name__}: {e}"
        if why is None:
            print(f"PASS {name}")
        else:
            print(f"FAIL {name}: {why}")
            fails += 1
        sys.stdout.flush()
    return fails


if __name__ == "__main__":
    sys.exit(main())
