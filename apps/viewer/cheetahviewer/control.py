"""Operator commands from the page (only with --control), published on OPERATOR_CMD the way cheetah-operator
does (apps/operator, docs/operator.md): seq 0, 1, 2, ... per message, utime the wall clock, values clamped to
the limits file, a NaN refused, an e-stop latched and sent with MODE_DAMPING, published at the limits'
publish_rate_hz as the controller's heartbeat.

The page is the operator's hand: it sends its command at least every 0.1 s.  When no page has been heard for
PAGE_SILENCE_S (closed tab, lost network, frozen browser) the viewer sends ten stop-and-stand commands over
0.2 s, as cheetah-operator does when it stops, and then goes quiet, so the controller's own heartbeat rule
holds the robot standing."""
import math
import time

from . import config_files

GAITS = ("stand", "amble", "walking_trot", "trot", "running_trot", "pace", "bound", "rotary_gallop", "pronk")
MODES = {"passive": 0, "stand_up": 1, "stand": 2, "locomotion": 3, "damping": 4}
MODE_NAMES = {v: k for k, v in MODES.items()}
PAGE_SILENCE_S = 0.5
FINAL_STOPS = 10


class CommandError(ValueError):
    pass


class OperatorControl:
    def __init__(self, publish, limits="limits"):
        """publish(channel, bytes) sends one LCM message."""
        from cheetah import operator_command_t
        self._msg_type = operator_command_t
        self.publish_raw = publish
        self.limits_path, doc = config_files.load("operator", limits)
        self.ranges = {k: (float(doc[k]["min"]), float(doc[k]["max"]))
                       for k in ("vx", "vy", "yaw_rate", "body_height") if k in doc}
        defaults = {"vx": (-1.0, 1.5), "vy": (-0.5, 0.5), "yaw_rate": (-1.5, 1.5), "body_height": (0.0, 0.4)}
        for k, v in defaults.items():
            self.ranges.setdefault(k, v)
        self.rate_hz = float(doc.get("publish_rate_hz", 50))
        self.cmd = {"vx": 0.0, "vy": 0.0, "yaw_rate": 0.0, "body_height": 0.0, "gait": "stand", "mode": "passive",
                    "estop": False}
        self.seq = 0
        self.last_page_s = None
        self.final_left = 0
        self.published = 0
        self.silence_stops = 0  # times the page fell silent with a command in force and the viewer stopped it

    # --- from the page -------------------------------------------------------------------------------------
    def update(self, request, now_s=None):
        """Applies a page's {"type": "command", ...}; raises CommandError for a value it refuses."""
        self.last_page_s = time.monotonic() if now_s is None else now_s
        self.final_left = FINAL_STOPS  # armed: sent once the page falls silent
        if request.get("release") and self.cmd["estop"]:
            self.cmd.update(estop=False, mode="passive", vx=0.0, vy=0.0, yaw_rate=0.0, gait="stand")
        if request.get("estop"):
            self.cmd["estop"] = True
        for key in ("vx", "vy", "yaw_rate", "body_height"):
            if key in request:
                v = request[key]
                if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
                    raise CommandError(f"{key}: {v!r} is not a finite number")
                lo, hi = self.ranges[key]
                self.cmd[key] = min(max(float(v), lo), hi)
        if self.cmd["estop"]:
            return  # latched: gait and mode do nothing until release (as the keyboard's space / r)
        if "gait" in request:
            if request["gait"] not in GAITS:
                raise CommandError(f"gait: unknown gait {request['gait']!r}")
            self.cmd["gait"] = request["gait"]
        if "mode" in request:
            if request["mode"] not in MODES:
                raise CommandError(f"mode: unknown mode {request['mode']!r}")
            self.cmd["mode"] = request["mode"]
            if request["mode"] in ("stand", "stand_up", "passive", "damping"):
                self.cmd.update(vx=0.0, vy=0.0, yaw_rate=0.0)
            if request["mode"] == "stand":
                self.cmd["gait"] = "stand"

    # --- to the bus ----------------------------------------------------------------------------------------
    def message(self, cmd):
        m = self._msg_type()
        m.utime = int(time.time() * 1e6)
        m.seq = self.seq
        self.seq += 1
        m.v_des_B = [cmd["vx"], cmd["vy"]]
        m.yaw_rate_des = cmd["yaw_rate"]
        m.body_height = cmd["body_height"]
        m.gait = cmd["gait"]
        m.mode = MODES["damping"] if cmd["estop"] else MODES[cmd["mode"]]
        m.estop = bool(cmd["estop"])
        return m

    @staticmethod
    def stop_and_stand(cmd):
        c = dict(cmd, vx=0.0, vy=0.0, yaw_rate=0.0, gait="stand")
        if not c["estop"] and c["mode"] not in ("passive", "damping"):
            c["mode"] = "stand"
        return c

    def tick(self, now_s=None):
        """Called at rate_hz: publishes the command while a page is heard, then the final stops."""
        now_s = time.monotonic() if now_s is None else now_s
        if self.last_page_s is None:
            return
        if now_s - self.last_page_s <= PAGE_SILENCE_S:
            self._publish(self.cmd)
            return
        if self.final_left > 0:
            if self.final_left == FINAL_STOPS:
                self.silence_stops += 1
            self.cmd = self.stop_and_stand(self.cmd)
            self._publish(self.cmd)
            self.final_left -= 1

    def _publish(self, cmd):
        self.publish_raw("OPERATOR_CMD", self.message(cmd).encode())
        self.published += 1

    def status(self):
        return {"command": dict(self.cmd), "seq": self.seq, "published": self.published,
                "silence_stops": self.silence_stops,
                "page_heard": self.last_page_s is not None and time.monotonic() - self.last_page_s <= PAGE_SILENCE_S}
