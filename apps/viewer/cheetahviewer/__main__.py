"""cheetah-viewer: the robot, its plan and its telemetry in a browser, live from LCM or replayed from a log.

  cheetah-viewer                                  live on the default LCM URL, http://127.0.0.1:8765/
  cheetah-viewer --log runs/RUN/run.lcmlog        replay an lcm-logger log (plays and loops on connect)
  cheetah-viewer --trace T.csv --plan-trace P.jsonl --robot R --terrain S
                                                  replay a cheetah-run --trace/--plan-trace pair the same way
  cheetah-viewer --control                        live, with operator controls publishing OPERATOR_CMD
"""
import argparse
import asyncio
import sys

from . import robot as robot_mod
from . import terrain as terrain_mod

DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0"


class UsageError(Exception):
    pass


class Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"cheetah-viewer: error: {message}", file=sys.stderr)
        sys.exit(2)


def parse(argv):
    ap = Parser(prog="cheetah-viewer", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--port", type=int, default=8765, help="HTTP and WebSocket port (default 8765; 0: any free)")
    ap.add_argument("--bind", default="127.0.0.1",
                    help="address to listen on (default 127.0.0.1: this machine only)")
    ap.add_argument("--allow-host", action="append", default=[], metavar="NAME",
                    help="another Host name the server answers to (with --bind on a network address)")
    ap.add_argument("--allow-origin", action="append", default=[], metavar="URL",
                    help="another page origin allowed to open /ws (default: only the viewer's own)")
    ap.add_argument("--lcm-url", default=DEFAULT_LCM_URL, help=f"live mode's LCM URL (default {DEFAULT_LCM_URL})")
    ap.add_argument("--log", metavar="FILE", help="replay this lcm-logger log instead of listening")
    ap.add_argument("--trace", metavar="FILE.csv", help="replay this cheetah-run --trace CSV instead of listening")
    ap.add_argument("--plan-trace", metavar="FILE.jsonl", help="with --trace: the same run's cheetah-run --plan-trace")
    ap.add_argument("--robot", default="mini_cheetah", help="robot NAME or FILE (config/robots; default mini_cheetah)")
    ap.add_argument("--terrain", metavar="NAME", help="scenario NAME, as cheetah-run takes it (default flat)")
    ap.add_argument("--scenario", metavar="NAME|FILE",
                    help="scenario NAME or FILE, for the terrain (overrides --terrain, as in cheetah-run)")
    ap.add_argument("--control", action="store_true",
                    help="operator controls in the page, published on OPERATOR_CMD (live only)")
    ap.add_argument("--limits", default="limits", help="operator limits NAME or FILE (default limits)")
    a = ap.parse_args(argv)
    if not 0 <= a.port <= 65535:
        ap.error(f"--port: {a.port} is not a port number")
    if a.control and (a.log or a.trace):
        ap.error("--control is for live mode (a replay has no robot to command)")
    if a.log and a.trace:
        ap.error("--log and --trace: one replay at a time")
    if a.plan_trace and not a.trace:
        ap.error("--plan-trace goes with --trace (the run's per-tick CSV)")
    a.scenario = a.scenario or a.terrain or "flat"
    return a


def main(argv=None):
    a = parse(sys.argv[1:] if argv is None else argv)
    try:
        robot = robot_mod.Robot(a.robot)
        terrain = terrain_mod.describe(a.scenario)
        log = None
        if a.log:
            from .replay import LogEvents
            log = LogEvents.from_lcm_log(a.log)
        elif a.trace:
            from .trace import TraceError, robot_mismatch, run_events
            try:
                log = run_events(a.trace, a.plan_trace, robot)
            except TraceError as e:
                print(f"cheetah-viewer: error: {e}", file=sys.stderr)
                return 2
            note = robot_mismatch(log, robot)
            if note:
                print(f"cheetah-viewer: note: {note}", file=sys.stderr)
        control = None
        if a.control:
            from .control import OperatorControl
            control = OperatorControl(publish=None, limits=a.limits)
    except (OSError, ValueError, KeyError, RuntimeError) as e:
        print(f"cheetah-viewer: error: {e}", file=sys.stderr)
        return 1
    if a.bind not in ("127.0.0.1", "localhost", "::1"):
        print(f"cheetah-viewer: note: listening on {a.bind}: other machines can reach this viewer"
              f"{' and command the robot' if a.control else ''}", file=sys.stderr)
    from .server import ViewerServer
    server = ViewerServer(robot, terrain, a.bind, a.port, log=log, lcm_url=a.lcm_url, control=control,
                          allow_origins=a.allow_origin, allow_hosts=a.allow_host)
    try:
        asyncio.run(server.serve())
    except OSError as e:
        print(f"cheetah-viewer: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
