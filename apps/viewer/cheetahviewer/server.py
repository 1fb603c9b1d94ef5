"""The web server: the page and its libraries over HTTP, the stream over a WebSocket at /ws.

Safe by default: it binds where it is told (127.0.0.1 unless --bind), answers only requests whose Host names
this machine's loopback or the bind address (a page elsewhere that rebinds its own name to 127.0.0.1 is
refused), and upgrades /ws only for an Origin of the same host and port (or none, as a non-browser client
sends; --allow-origin adds more)."""
import asyncio
import json
import os
import threading
import time
from urllib.parse import urlsplit

from aiohttp import WSMsgType, web

from .control import CommandError
from .frames import FrameEncoder, Throttle, viewer_frame
from .replay import Player

HERE = os.path.dirname(os.path.abspath(__file__))
WEB_DIR = os.path.join(os.path.dirname(HERE), "web")
THREE_DIR = os.path.join(os.path.dirname(HERE), "node_modules", "three")
LOOPBACK_NAMES = {"localhost", "127.0.0.1", "::1"}
CLIENT_QUEUE = 400   # frames waiting for a slow page before the oldest live frames are dropped


def _host_of(host_header):
    if not host_header:
        return None
    return urlsplit("//" + host_header).hostname


class ViewerServer:
    def __init__(self, robot, terrain, bind, port, log=None, lcm_url=None, control=None, allow_origins=(),
                 allow_hosts=()):
        self.robot, self.terrain = robot, terrain
        self.bind, self.port = bind, port
        self.log = log                      # replay.LogEvents, or None for live
        self.lcm_url = lcm_url
        self.control = control              # control.OperatorControl, or None
        self.allow_origins = set(allow_origins)
        self.allowed_hosts = LOOPBACK_NAMES | {bind} | set(allow_hosts)
        self.clients = {}                   # ws -> {"queue", "dropped"}
        self.refused = {"host": 0, "origin": 0}
        self.bad_page_messages = 0
        self.connections = 0
        self.encoder = FrameEncoder(robot)
        self.throttle = Throttle()
        self.latest = {}                    # live: the newest frame of each channel, for a page that connects
        self.lc = None
        self._stop = threading.Event()

    # --- HTTP ----------------------------------------------------------------------------------------------
    def app(self):
        app = web.Application(middlewares=[self._host_check])
        app.router.add_get("/", self._index)
        app.router.add_get("/ws", self._ws)
        app.router.add_static("/static/", WEB_DIR, show_index=False)
        app.router.add_static("/lib/three/", THREE_DIR, show_index=False, follow_symlinks=False)
        return app

    @web.middleware
    async def _host_check(self, request, handler):
        if _host_of(request.headers.get("Host")) not in self.allowed_hosts:
            self.refused["host"] += 1
            return web.Response(status=403, text="cheetah-viewer: this Host is not served\n")
        return await handler(request)

    async def _index(self, request):
        return web.FileResponse(os.path.join(WEB_DIR, "index.html"), headers={"Cache-Control": "no-cache"})

    def origin_ok(self, request):
        origin = request.headers.get("Origin")
        if origin is None:
            return True
        if origin in self.allow_origins:
            return True
        parts = urlsplit(origin)
        return parts.scheme in ("http", "https") and parts.netloc == request.headers.get("Host")

    # --- WebSocket -----------------------------------------------------------------------------------------
    async def _ws(self, request):
        if not self.origin_ok(request):
            self.refused["origin"] += 1
            return web.Response(status=403, text="cheetah-viewer: WebSocket origin refused\n")
        ws = web.WebSocketResponse(heartbeat=10.0, max_msg_size=1 << 16)
        await ws.prepare(request)
        self.connections += 1
        client = {"queue": asyncio.Queue(CLIENT_QUEUE), "dropped": 0}
        tasks = []
        try:
            await ws.send_str(viewer_frame("VIEWER_INFO", self.info()))
            player = None
            if self.log is not None:
                player = Player(self.log, self.robot, ws.send_str)
                tasks.append(asyncio.create_task(player.run()))
            else:
                for frame in list(self.latest.values()):
                    await ws.send_str(frame)
                self.clients[ws] = client
                tasks.append(asyncio.create_task(self._drain(ws, client)))
            tasks.append(asyncio.create_task(self._status_loop(ws, client, player)))
            async for msg in ws:
                if msg.type != WSMsgType.TEXT:
                    continue
                await self._page_message(ws, msg.data, player)
        except (ConnectionResetError, asyncio.CancelledError):
            pass
        finally:
            self.clients.pop(ws, None)
            for t in tasks:
                t.cancel()
            await asyncio.gather(*tasks, return_exceptions=True)
        return ws

    async def _page_message(self, ws, text, player):
        try:
            request = json.loads(text)
            if not isinstance(request, dict):
                raise ValueError("not an object")
            kind = request.get("type")
            if kind == "replay" and player is not None:
                await player.handle(request)
            elif kind == "command":
                if self.control is None:
                    raise ValueError("operator controls are off (start cheetah-viewer with --control)")
                self.control.update(request)
            elif kind == "hello":
                pass
            else:
                raise ValueError(f"unknown request type {kind!r}")
        except (ValueError, CommandError, TypeError) as e:
            self.bad_page_messages += 1
            await ws.send_str(viewer_frame("VIEWER_ERROR", {"error": str(e)}))

    async def _drain(self, ws, client):
        while True:
            frame = await client["queue"].get()
            await ws.send_str(frame)

    async def _status_loop(self, ws, client, player):
        while True:
            counts = player.encoder.counts() if player is not None else self.encoder.counts()
            body = {"clients": len(self.clients) if player is None else None, "connections": self.connections,
                    "dropped_frames": client["dropped"], "bad_page_messages": self.bad_page_messages,
                    "refused": dict(self.refused), **counts}
            if self.control is not None:
                body["control"] = self.control.status()
            await ws.send_str(viewer_frame("VIEWER_STATUS", body))
            await asyncio.sleep(0.5)

    def info(self):
        return {"mode": "replay" if self.log is not None else "live", "robot": self.robot.description(),
                "terrain": self.terrain, "control": self.control is not None,
                "limits": self.control.ranges if self.control is not None else None,
                "duration": self.log.duration if self.log is not None else None,
                "source": self.log.source if self.log is not None else self.lcm_url}

    # --- live: LCM in a thread -----------------------------------------------------------------------------
    def _broadcast(self, channel, frame):
        self.latest[channel] = frame
        for client in self.clients.values():
            q = client["queue"]
            if q.full():
                q.get_nowait()
                client["dropped"] += 1
            q.put_nowait(frame)

    def _lcm_thread(self, loop):
        import select
        t0 = time.monotonic()

        def handler(channel, data):
            frame = self.encoder.encode(channel, data, time.monotonic() - t0, self.throttle)
            if frame is not None:
                loop.call_soon_threadsafe(self._broadcast, channel, frame)

        self.lc.subscribe(".*", handler)
        fd = self.lc.fileno()
        while not self._stop.is_set():
            readable, _, _ = select.select([fd], [], [], 0.2)
            if readable:
                self.lc.handle()

    async def _control_loop(self):
        period = 1.0 / self.control.rate_hz
        loop = asyncio.get_running_loop()
        next_t = loop.time()
        while True:
            self.control.tick()
            next_t += period
            delay = next_t - loop.time()
            if delay < -period:          # late by more than a tick: drop it, as cheetah-operator's loop does
                next_t = loop.time()
                delay = 0
            await asyncio.sleep(max(0.0, delay))

    async def serve(self, ready_line=True):
        loop = asyncio.get_running_loop()
        background = []
        thread = None
        if self.log is None:
            import lcm
            self.lc = lcm.LCM(self.lcm_url)
            thread = threading.Thread(target=self._lcm_thread, args=(loop,), daemon=True, name="lcm")
            thread.start()
            if self.control is not None:
                self.control.publish_raw = self.lc.publish
                background.append(asyncio.create_task(self._control_loop()))
        runner = web.AppRunner(self.app(), access_log=None, handle_signals=False)
        await runner.setup()
        site = web.TCPSite(runner, self.bind, self.port, reuse_address=True)
        await site.start()
        port = site._server.sockets[0].getsockname()[1]
        # Handlers before READY: a supervisor may stop the viewer as soon as it reads the line.
        stop = asyncio.Event()
        import signal
        for sig in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(sig, stop.set)
        if ready_line:
            host = f"[{self.bind}]" if ":" in self.bind else self.bind
            print(f"READY cheetah-viewer http://{host}:{port}/ ({'replay ' + self.log.source if self.log else 'live ' + str(self.lcm_url)}"
                  f"{', operator controls on' if self.control else ''})", flush=True)
        try:
            await stop.wait()
        finally:
            for t in background:
                t.cancel()
            if self.control is not None and self.control.last_page_s is not None:
                # Leaving: the final stop-and-stand, as cheetah-operator sends on exit.
                for _ in range(10):
                    self.control.cmd = self.control.stop_and_stand(self.control.cmd)
                    self.control._publish(self.control.cmd)
                    await asyncio.sleep(0.02)
            self._stop.set()
            await runner.cleanup()
            if thread is not None:
                thread.join(timeout=1.0)
