"""Replay of an lcm-logger log for one page: play, pause, seek, speed; starts playing when the page connects
and loops at the end.  Each connection has its own Player, so two pages can look at different moments."""
import asyncio
import bisect
from collections import Counter

import cheetah_lcm

from .frames import STREAMED, FrameEncoder, Throttle, viewer_frame

SPEEDS = (0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0)
HISTORY_S = 10.0        # after a seek, the plots' window of history is sent first (the page's PLOT_WINDOW_S)
HISTORY_RATE_HZ = 20.0  # at most this many frames per second of log time and channel


class LogEvents:
    """The streamed channels' events of a log, times relative to its first event [s]."""

    def __init__(self, events, skipped=None, source=""):
        events.sort(key=lambda e: e[0])
        self.times = [e[0] for e in events]
        self.events = events
        self.skipped = dict(skipped or {})
        self.source = source
        self.duration = self.times[-1] if self.times else 0.0

    @classmethod
    def from_lcm_log(cls, path):
        events, skipped, t0 = [], Counter(), None
        for channel, data, t_s in cheetah_lcm.read_log(path):
            t0 = t_s if t0 is None else t0
            if channel in STREAMED:
                events.append((t_s - t0, channel, data))
            else:
                skipped[channel] += 1
        return cls(events, skipped, path)

    def last_before(self, t):
        """The newest event of each channel at or before t (what a paused page should show at t)."""
        i = bisect.bisect_right(self.times, t)
        seen = {}
        for j in range(i - 1, -1, -1):
            channel = self.events[j][1]
            if channel not in seen:
                seen[channel] = self.events[j]
                if len(seen) == len(STREAMED):
                    break
        return sorted(seen.values(), key=lambda e: e[0])


class Player:
    TICK_S = 0.01

    def __init__(self, log, robot, send):
        self.log = log
        self.encoder = FrameEncoder(robot)
        self.throttle = Throttle()
        self.send = send            # async callable taking one text frame
        self.t = 0.0
        self.speed = 1.0
        self.playing = True
        self.loops = 0
        self._index = 0

    def status(self):
        return {"t": self.t, "duration": self.log.duration, "playing": self.playing, "speed": self.speed,
                "loops": self.loops, "source": self.log.source, **self.encoder.counts()}

    async def _emit(self, event, throttled=True):
        t, channel, data = event
        frame = self.encoder.encode(channel, data, t, self.throttle if throttled else None)
        if frame is not None:
            await self.send(frame)

    async def seek(self, t):
        self.t = min(max(0.0, float(t)), self.log.duration)
        self._index = bisect.bisect_right(self.log.times, self.t)
        self.throttle = Throttle()
        await self.send(viewer_frame("VIEWER_REPLAY", {**self.status(), "seeking": True}))
        start = bisect.bisect_left(self.log.times, self.t - HISTORY_S)
        last_sent = {}
        for event in self.log.events[start:self._index]:
            t, channel = event[0], event[1]
            if channel in ("SIM_TRUTH", "STATE_ESTIMATE", "RPC_PLAN", "OPERATOR_CMD") and \
                    t - last_sent.get(channel, -1e9) >= 1.0 / HISTORY_RATE_HZ:
                last_sent[channel] = t
                await self._emit(event, throttled=False)
        for event in self.log.last_before(self.t):
            await self._emit(event, throttled=False)
        await self.send(viewer_frame("VIEWER_REPLAY", {**self.status(), "seeked": True}))

    async def handle(self, request):
        """A page's {"type": "replay", "action": play|pause|seek|speed, "value": ...}."""
        action = request.get("action")
        if action == "play":
            self.playing = True
        elif action == "pause":
            self.playing = False
        elif action == "speed":
            value = float(request.get("value", 1.0))
            self.speed = min(SPEEDS, key=lambda s: abs(s - value))
        elif action == "seek":
            await self.seek(float(request.get("value", 0.0)))
            return
        await self.send(viewer_frame("VIEWER_REPLAY", self.status()))

    async def run(self):
        loop = asyncio.get_running_loop()
        last_wall = loop.time()
        last_status = 0.0
        await self.send(viewer_frame("VIEWER_REPLAY", self.status()))
        while True:
            await asyncio.sleep(self.TICK_S)
            now = loop.time()
            dt, last_wall = now - last_wall, now
            if self.playing and self.log.events:
                self.t += dt * self.speed
                while self._index < len(self.log.events) and self.log.times[self._index] <= self.t:
                    await self._emit(self.log.events[self._index])
                    self._index += 1
                if self.t > self.log.duration:
                    self.loops += 1
                    self.t, self._index = 0.0, 0
                    self.throttle = Throttle()
                    await self.send(viewer_frame("VIEWER_REPLAY", {**self.status(), "looped": True}))
            if now - last_status >= 0.25:
                last_status = now
                await self.send(viewer_frame("VIEWER_REPLAY", self.status()))
