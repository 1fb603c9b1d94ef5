"""Loads the viewer's page in headless Chromium (Debian's `chromium`), waits until its window.viewerState
says what it should, and writes a screenshot: what the tests and docs/viewer.md use.

  python3 -m cheetahviewer.snapshot http://127.0.0.1:8765/ --out viewer.png --until planReceived,robotBuilt

It drives the browser over the DevTools protocol on a loopback port of Chromium's choosing; prints the final
viewerState as JSON on stdout; exits 1 when the conditions were not met in time."""
import argparse
import asyncio
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import aiohttp

CHROMIUM_FLAGS = ["--headless=new", "--no-sandbox", "--no-first-run", "--no-default-browser-check",
                  "--disable-extensions", "--disable-background-networking", "--disable-sync",
                  "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--hide-scrollbars",
                  "--mute-audio", "--remote-debugging-address=127.0.0.1", "--remote-debugging-port=0"]


def find_chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


class Browser:
    def __init__(self, width=1400, height=900):
        self.width, self.height = width, height
        self.proc, self.profile = None, None

    async def __aenter__(self):
        exe = find_chromium()
        if exe is None:
            raise RuntimeError("no chromium on PATH (scripts/setup.sh installs Debian's)")
        self.profile = tempfile.mkdtemp(prefix="cheetah-viewer-chromium-")
        self.proc = subprocess.Popen([exe, *CHROMIUM_FLAGS, f"--user-data-dir={self.profile}",
                                      f"--window-size={self.width},{self.height}", "about:blank"],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = os.path.join(self.profile, "DevToolsActivePort")
        deadline = time.monotonic() + 30
        while not os.path.exists(port_file) or os.path.getsize(port_file) == 0:
            if time.monotonic() > deadline or self.proc.poll() is not None:
                raise RuntimeError("chromium did not start its DevTools endpoint")
            await asyncio.sleep(0.1)
        port = int(open(port_file).read().split()[0])
        self.session = aiohttp.ClientSession()
        async with self.session.get(f"http://127.0.0.1:{port}/json/list") as r:
            targets = await r.json()
        page = next(t for t in targets if t.get("type") == "page")
        self.ws = await self.session.ws_connect(page["webSocketDebuggerUrl"], max_msg_size=1 << 27)
        self._id = 0
        return self

    async def __aexit__(self, *exc):
        try:
            await self.ws.close()
            await self.session.close()
        finally:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
            shutil.rmtree(self.profile, ignore_errors=True)

    async def call(self, method, **params):
        self._id += 1
        my_id = self._id
        await self.ws.send_str(json.dumps({"id": my_id, "method": method, "params": params}))
        while True:
            msg = json.loads((await self.ws.receive()).data)
            if msg.get("id") == my_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})

    async def evaluate(self, expression):
        r = await self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return r.get("result", {}).get("value")

    async def goto(self, url):
        await self.call("Page.enable")
        await self.call("Emulation.setDeviceMetricsOverride", width=self.width, height=self.height,
                        deviceScaleFactor=1, mobile=False)
        await self.call("Page.navigate", url=url)

    async def screenshot(self, path):
        r = await self.call("Page.captureScreenshot", format="png")
        with open(path, "wb") as f:
            f.write(base64.b64decode(r["data"]))

    async def viewer_state(self):
        text = await self.evaluate("JSON.stringify(window.viewerState || null)")
        return json.loads(text) if text else None


def conditions_met(state, keys):
    return state is not None and all(state.get(k) for k in keys)


async def snapshot(url, out, until, timeout_s, settle_s=1.0, width=1400, height=900):
    async with Browser(width, height) as b:
        await b.goto(url)
        deadline = time.monotonic() + timeout_s
        state = None
        while time.monotonic() < deadline:
            state = await b.viewer_state()
            if conditions_met(state, until):
                break
            await asyncio.sleep(0.25)
        ok = conditions_met(state, until)
        if ok:
            await asyncio.sleep(settle_s)          # a few more frames so the camera has caught up
            state = await b.viewer_state()
        if out:
            await b.evaluate("window.viewerRender && window.viewerRender()")   # the newest state in the picture
            await b.screenshot(out)
        return ok, state


def main(argv=None):
    ap = argparse.ArgumentParser(prog="cheetahviewer.snapshot", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("url")
    ap.add_argument("--out", help="PNG to write")
    ap.add_argument("--until", default="robotBuilt", help="viewerState keys that must be true, comma-separated")
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--settle", type=float, default=1.0, help="seconds to wait after the conditions hold")
    ap.add_argument("--size", default="1400x900")
    a = ap.parse_args(argv)
    w, h = (int(v) for v in a.size.split("x"))
    ok, state = asyncio.run(snapshot(a.url, a.out, [k for k in a.until.split(",") if k], a.timeout, a.settle, w, h))
    print(json.dumps(state))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
