#!/usr/bin/env python3
"""Plots of a run from an lcm-logger log, or live from LCM (so that replaying a log with lcm-logplayer
gives the same plots):

  plot_log.py LOG --out DIR                          # read the log file
  plot_log.py --listen [--lcm-url URL] --out DIR     # record until SIGINT/SIGTERM (or --duration), then plot

Writes DIR/forces.png (ground reaction forces of the first RPC_PLAN segment per leg: vertical and
horizontal), DIR/tracking.png (forward velocity and yaw rate of SIM_TRUTH, and STATE_ESTIMATE when
present, against OPERATOR_CMD), DIR/solve_times.png (RPC_PLAN solve time and iterations, CONTROLLER_STATUS
median solve time and solve rate).  Times are receive times relative to the first message.
--dump-json FILE also writes the extracted series.
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cheetah_lcm  # noqa: E402

PLOT_CHANNELS = ("RPC_PLAN", "SIM_TRUTH", "OPERATOR_CMD", "CONTROLLER_STATUS", "STATE_ESTIMATE")
LEGS = cheetah_lcm.LEGS


def yaw_of(q):
    w, x, y, z = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


class PlotSeries:
    def __init__(self):
        self.t0 = None
        self.s = {k: [] for k in (
            "plan_t", "plan_fz", "plan_fxy", "plan_solve_ms", "plan_iterations",
            "truth_t", "truth_vx", "truth_yaw_rate", "est_t", "est_vx",
            "cmd_t", "cmd_vx", "cmd_yaw_rate", "status_t", "status_solve_ms", "status_rpc_hz")}
        self.skipped = 0

    def feed(self, channel, data, t_s):
        if channel not in PLOT_CHANNELS:
            return
        msg = cheetah_lcm.decode(channel, data)
        if msg is None or cheetah_lcm.non_finite(msg):
            self.skipped += 1
            return
        if self.t0 is None:
            self.t0 = t_s
        t = t_s - self.t0
        s = self.s
        if channel == "RPC_PLAN":
            if msg.n < 1:
                return
            f = msg.f_W[0]
            s["plan_t"].append(t)
            s["plan_fz"].append([f[3 * i + 2] for i in range(4)])
            s["plan_fxy"].append([math.hypot(f[3 * i], f[3 * i + 1]) for i in range(4)])
            s["plan_solve_ms"].append(msg.solve_time_ms)
            s["plan_iterations"].append(msg.iterations)
        elif channel == "SIM_TRUTH":
            yaw = yaw_of(msg.quat_WB)
            s["truth_t"].append(t)
            s["truth_vx"].append(math.cos(yaw) * msg.v_W[0] + math.sin(yaw) * msg.v_W[1])
            s["truth_yaw_rate"].append(msg.omega_B[2])
        elif channel == "STATE_ESTIMATE":
            yaw = msg.rpy[2]
            s["est_t"].append(t)
            s["est_vx"].append(math.cos(yaw) * msg.v_W[0] + math.sin(yaw) * msg.v_W[1])
        elif channel == "OPERATOR_CMD":
            s["cmd_t"].append(t)
            s["cmd_vx"].append(msg.v_des_B[0])
            s["cmd_yaw_rate"].append(msg.yaw_rate_des)
        elif channel == "CONTROLLER_STATUS":
            s["status_t"].append(t)
            s["status_solve_ms"].append(msg.solve_ms_median)
            s["status_rpc_hz"].append(msg.rpc_rate_hz)


def note_if_empty(ax, empty, what):
    if empty:
        ax.text(0.5, 0.5, "no %s messages" % what, transform=ax.transAxes, ha="center", va="center")


def plot(series, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    s = series.s
    os.makedirs(out_dir, exist_ok=True)
    paths = []

    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    for i, leg in enumerate(LEGS):
        a1.plot(s["plan_t"], [f[i] for f in s["plan_fz"]], label=leg)
        a2.plot(s["plan_t"], [f[i] for f in s["plan_fxy"]], label=leg)
    a1.set_ylabel("vertical force [N]")
    a2.set_ylabel("horizontal force [N]")
    a2.set_xlabel("time [s]")
    a1.set_title("RPC ground reaction forces, first segment")
    note_if_empty(a1, not s["plan_t"], "RPC_PLAN")
    if s["plan_t"]:
        a1.legend(ncol=4, fontsize="small")
    paths.append(os.path.join(out_dir, "forces.png"))
    fig.tight_layout()
    fig.savefig(paths[-1], dpi=90)
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    a1.plot(s["truth_t"], s["truth_vx"], label="truth")
    if s["est_t"]:
        a1.plot(s["est_t"], s["est_vx"], label="estimate", alpha=0.7)
    a1.step(s["cmd_t"], s["cmd_vx"], where="post", label="command")
    a1.set_ylabel("forward velocity [m/s]")
    a1.set_title("velocity tracking")
    a2.plot(s["truth_t"], s["truth_yaw_rate"], label="truth")
    a2.step(s["cmd_t"], s["cmd_yaw_rate"], where="post", label="command")
    a2.set_ylabel("yaw rate [rad/s]")
    a2.set_xlabel("time [s]")
    note_if_empty(a1, not s["truth_t"], "SIM_TRUTH")
    a1.legend(fontsize="small")
    paths.append(os.path.join(out_dir, "tracking.png"))
    fig.tight_layout()
    fig.savefig(paths[-1], dpi=90)
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    a1.plot(s["plan_t"], s["plan_solve_ms"], ".", markersize=3, label="RPC_PLAN solve time")
    a1.plot(s["status_t"], s["status_solve_ms"], label="CONTROLLER_STATUS median")
    a1.set_ylabel("solve time [ms]")
    a1.set_title("RPC solves")
    note_if_empty(a1, not s["plan_t"] and not s["status_t"], "RPC_PLAN or CONTROLLER_STATUS")
    a1.legend(fontsize="small")
    a2.plot(s["status_t"], s["status_rpc_hz"], label="solve rate [Hz]")
    a2.plot(s["plan_t"], s["plan_iterations"], ".", markersize=3, label="IPOPT iterations")
    a2.set_xlabel("time [s]")
    a2.legend(fontsize="small")
    paths.append(os.path.join(out_dir, "solve_times.png"))
    fig.tight_layout()
    fig.savefig(paths[-1], dpi=90)
    plt.close(fig)
    return paths


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log", nargs="?", help="lcm-logger file")
    ap.add_argument("--listen", action="store_true", help="record live from LCM instead of reading a file")
    ap.add_argument("--lcm-url", default=cheetah_lcm.DEFAULT_LCM_URL)
    ap.add_argument("--duration", type=float, help="with --listen: stop after this many seconds")
    ap.add_argument("--out", required=True, help="folder for the PNG files")
    ap.add_argument("--dump-json", help="also write the extracted series here")
    ap.add_argument("--build", help="build folder with lcmtypes/python")
    a = ap.parse_args()
    if bool(a.log) == a.listen:
        ap.error("give a LOG file or --listen (one of them)")
    cheetah_lcm.use_build(a.build)
    series = PlotSeries()
    if a.listen:
        cheetah_lcm.listen(a.lcm_url, PLOT_CHANNELS, series.feed, duration_s=a.duration,
                           ready_line="READY plot_log listening on %s" % a.lcm_url)
    else:
        if not os.path.isfile(a.log):
            sys.exit("plot_log: no log file %s" % a.log)
        try:
            for channel, data, t_s in cheetah_lcm.read_log(a.log):
                series.feed(channel, data, t_s)
        except (IOError, ValueError) as e:
            sys.exit("plot_log: %s is not a readable LCM log: %s" % (a.log, e))
    for path in plot(series, a.out):
        print(path)
    if series.skipped:
        print("plot_log: skipped %d undecodable or non-finite messages" % series.skipped, file=sys.stderr)
    if a.dump_json:
        with open(a.dump_json, "w") as f:
            json.dump(series.s, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
