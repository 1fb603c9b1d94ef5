"""LCM helpers shared by the project's Python tools (run_summary.py, plot_log.py, tests).

* ``CHANNELS``: every channel the processes publish, mapped to its generated type class;
* ``decode(channel, data)``: the message, or None when the channel is unknown or the bytes do not decode;
* ``read_log(path)``: (channel, data, t_s) from an lcm-logger file, t_s = the logger's receive time;
* ``listen(url, channels, feed, ...)``: the same tuples live from LCM until SIGINT/SIGTERM or a deadline,
  t_s = the receive time on the monotonic clock.  Both feed the same collectors, so replaying a log with
  lcm-logplayer gives the tools the same input as reading the file.
* ``non_finite(msg)``: True when any floating-point field (nested lists included) is NaN or infinite.

The generated package ``cheetah`` is found on PYTHONPATH, else under $CHEETAH_BUILD/lcmtypes/python, else
build/lcmtypes/python of the repository.
"""
import math
import os
import select
import signal
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0"
LEGS = ("FR", "FL", "BR", "BL")


def _import_types():
    try:
        import cheetah  # noqa: F401
    except ImportError:
        for base in (os.environ.get("CHEETAH_BUILD"), os.path.join(ROOT, "build")):
            if base and os.path.isdir(os.path.join(base, "lcmtypes", "python", "cheetah")):
                sys.path.insert(0, os.path.join(base, "lcmtypes", "python"))
                break
    import cheetah  # noqa: F401
    return cheetah


def use_build(build_dir):
    """Puts build_dir/lcmtypes/python first on the import path (call before anything imports the types)."""
    if build_dir:
        sys.path.insert(0, os.path.join(os.path.abspath(build_dir), "lcmtypes", "python"))


def channel_types():
    """{channel: type class} for every channel of the multi-process simulation."""
    ch = _import_types()
    from cheetah import (contact_estimate_t, controller_status_t, imu_t, legboard_status_t, motor_state_t,
                         motor_torque_t, operator_command_t, rpc_plan_t, sim_control_t, sim_truth_t,
                         state_estimate_t)
    del ch
    table = {
        "OPERATOR_CMD": operator_command_t,
        "SIM_IMU": imu_t,
        "SIM_TRUTH": sim_truth_t,
        "SIM_CONTROL": sim_control_t,
        "STATE_ESTIMATE": state_estimate_t,
        "CONTACT_ESTIMATE": contact_estimate_t,
        "RPC_PLAN": rpc_plan_t,
        "CONTROLLER_STATUS": controller_status_t,
    }
    for leg in LEGS:
        table["SIM_LEG_" + leg] = motor_state_t
        table["LEG_TORQUE_" + leg] = motor_torque_t
        table["LEGBOARD_STATUS_" + leg] = legboard_status_t
    return table


_TYPES = None


def decode(channel, data):
    global _TYPES
    if _TYPES is None:
        _TYPES = channel_types()
    cls = _TYPES.get(channel)
    if cls is None:
        return None
    try:
        return cls.decode(data)
    except (ValueError, Exception):  # wrong fingerprint or truncated bytes
        return None


def non_finite(msg):
    def bad(v):
        if isinstance(v, float):
            return not math.isfinite(v)
        if isinstance(v, (list, tuple)):
            return any(bad(x) for x in v)
        return False
    return any(bad(getattr(msg, name)) for name in msg.__slots__)


LOG_SYNC_WORD = b"\xed\xa1\xda\x01"  # starts every event of an LCM log file


def read_log(path):
    """Raises ValueError when the file is not an LCM log (an empty file is an empty log)."""
    import lcm
    with open(path, "rb") as f:
        head = f.read(4)
    if head and head != LOG_SYNC_WORD:
        raise ValueError("not an LCM log file (no event sync word at the start)")
    log = lcm.EventLog(path, "r")
    try:
        for event in log:
            yield event.channel, event.data, event.timestamp * 1e-6
    finally:
        log.close()


class StopRequest:
    """SIGINT/SIGTERM set a flag instead of raising, so a listener can finish its output."""

    def __init__(self):
        self.stop = False
        signal.signal(signal.SIGINT, self._set)
        signal.signal(signal.SIGTERM, self._set)

    def _set(self, *_):
        self.stop = True


def listen(url, channels, feed, duration_s=None, ready_line=None, stop=None):
    """Calls feed(channel, data, t_s) for every message on `channels` until a signal or `duration_s`."""
    import lcm
    stop = stop or StopRequest()
    lc = lcm.LCM(url)
    for name in channels:
        lc.subscribe(name, lambda c, d: feed(c, d, time.monotonic()))
    if ready_line:
        print(ready_line, flush=True)
    t_end = time.monotonic() + duration_s if duration_s else None
    while not stop.stop and (t_end is None or time.monotonic() < t_end):
        try:
            readable, _, _ = select.select([lc.fileno()], [], [], 0.1)
        except InterruptedError:
            continue
        if readable:
            lc.handle()
    return stop
