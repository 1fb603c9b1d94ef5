"""LCM messages to the page's JSON text frames: {"channel", "t" (seconds on the source's clock: log time in a
replay, time since start live), "msg": {field: value}} plus, for SIM_TRUTH, "legs_B": the joint points of each
leg (robot.py).  Non-finite numbers become null (JSON has no NaN) and are counted; bytes that do not decode as
the channel's type are counted and dropped, so odd traffic on the bus never stops the stream."""
import json
import math
import time
from collections import Counter

import cheetah_lcm

# What the page uses, and at most how often it needs it (frames per second of wall time, per client): the
# page draws at the display's rate, more would only queue up.  Channels not listed are not streamed.
STREAMED = {
    "SIM_TRUTH": 60.0, "STATE_ESTIMATE": 60.0, "CONTACT_ESTIMATE": 60.0, "RPC_PLAN": 30.0,
    "CONTROLLER_STATUS": 20.0, "OPERATOR_CMD": 20.0,
    "LEGBOARD_STATUS_FR": 5.0, "LEGBOARD_STATUS_FL": 5.0, "LEGBOARD_STATUS_BR": 5.0, "LEGBOARD_STATUS_BL": 5.0,
}


def _message_dict(msg):
    out = {}
    for name in msg.__slots__:
        v = getattr(msg, name)
        if isinstance(v, bytes):
            v = v.decode(errors="replace")
        elif isinstance(v, tuple):
            v = list(v)
        out[name] = v
    return out


def _finite_copy(v):
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    if isinstance(v, list):
        return [_finite_copy(x) for x in v]
    return v


class FrameEncoder:
    """Turns (channel, bytes, t) into a JSON text frame or None, counting what it could not use."""

    def __init__(self, robot):
        self.robot = robot
        self.received = Counter()     # per channel, everything seen
        self.undecodable = Counter()  # per channel: bytes that are not the channel's type
        self.non_finite = Counter()   # per channel: messages with a NaN or infinity (sent with nulls)
        self.unknown = Counter()      # channels that are not ours (not streamed)

    def encode(self, channel, data, t_s, throttle=None):
        """The frame, or None: not streamed, undecodable, or held back by `throttle` (decoded and counted
        all the same)."""
        self.received[channel] += 1
        if channel not in STREAMED:
            if channel not in cheetah_lcm.channel_types():
                self.unknown[channel] += 1
            return None
        msg = cheetah_lcm.decode(channel, data)
        if msg is None:
            self.undecodable[channel] += 1
            return None
        if throttle is not None and not throttle.allow(channel):
            return None
        return self.frame(channel, msg, t_s)

    def frame(self, channel, msg, t_s):
        body = _message_dict(msg)
        frame = {"channel": channel, "t": t_s, "msg": body}
        if channel == "SIM_TRUTH" and all(isinstance(x, float) and math.isfinite(x) for x in body["q"]):
            frame["legs_B"] = [[[round(c, 5) for c in p] for p in leg] for leg in self.robot.leg_points_B(body["q"])]
        try:
            return json.dumps(frame, allow_nan=False, separators=(",", ":"))
        except ValueError:
            self.non_finite[channel] += 1
            frame["msg"] = {k: _finite_copy(v) for k, v in body.items()}
            return json.dumps(frame, allow_nan=False, separators=(",", ":"))

    def counts(self):
        return {"received": sum(self.received.values()), "undecodable": dict(self.undecodable),
                "non_finite": dict(self.non_finite), "unknown_channels": dict(self.unknown)}


def viewer_frame(channel, body):
    """A frame from the viewer itself (VIEWER_INFO, VIEWER_STATUS, VIEWER_REPLAY)."""
    return json.dumps({"channel": channel, "t": time.monotonic(), "msg": body}, allow_nan=False,
                      separators=(",", ":"))


class Throttle:
    """At most STREAMED[channel] frames per second of wall time; RPC plans and the rest likewise."""

    def __init__(self):
        self.last = {}

    def allow(self, channel, now=None):
        now = time.monotonic() if now is None else now
        rate = STREAMED.get(channel)
        if rate is None:
            return False
        if now - self.last.get(channel, -1e9) < 1.0 / rate:
            return False
        self.last[channel] = now
        return True
