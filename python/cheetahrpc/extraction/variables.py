"""The variable set V of thesis 4.4-4.7 from `cheetah-run --plan-trace` (docs/experiments.md): one sample per
arriving RPC plan.

  x   (4.4)  CoM position p (world), orientation Theta = roll, pitch, yaw, velocity pdot and angular velocity
             Thetadot, both in the heading frame H (the world turned by yaw: x forward, y left) -- the simulated
             robot's true state when the plan arrived;
  u   (4.5)  per leg the footstep r_i relative to its hip (the next planned touchdown, x and y in H) and the
             ground reaction force f_i of the plan's first segment (in H; zero for a leg in swing);
  x_d (4.6)  the commanded forward, lateral and turning velocities (the exploration's pattern);
  Phi        the overall gait phase at the plan's knot 0, in [0, 1);
  pdot x Thetadot  the high-speed turning term (4.27), x and y components, in H;
  t          the experiment time (s since locomotion started).

Besides the values each sample carries its command hold (the index of the constant-command stretch it falls
in) and whether it is in steady state (at least `settle_s` after the command last changed).
"""
import json
import math

import numpy as np

LEGS = ("FR", "FL", "BR", "BL")

# name -> (label for plots, unit)
VARIABLES = {
    "px": (r"$p_x$", "m"), "py": (r"$p_y$", "m"), "pz": (r"$p_z$ (height)", "m"),
    "roll": (r"roll $\theta$", "rad"), "pitch": (r"pitch $\phi$", "rad"), "yaw": (r"yaw $\psi$", "rad"),
    "vx": (r"$\dot p_x$", "m/s"), "vy": (r"$\dot p_y$", "m/s"), "vz": (r"$\dot p_z$", "m/s"),
    "wx": (r"$\dot\theta$", "rad/s"), "wy": (r"$\dot\phi$", "rad/s"), "wz": (r"$\dot\psi$", "rad/s"),
}
for _leg in LEGS:
    VARIABLES[f"r_{_leg}_x"] = (rf"$r_{{{_leg},x}}$", "m")
    VARIABLES[f"r_{_leg}_y"] = (rf"$r_{{{_leg},y}}$", "m")
for _leg in LEGS:
    for _c in "xyz":
        VARIABLES[f"f_{_leg}_{_c}"] = (rf"$f_{{{_leg},{_c}}}$", "N")
VARIABLES.update({
    "vx_d": (r"$\dot p_{x,d}$", "m/s"), "vy_d": (r"$\dot p_{y,d}$", "m/s"), "wz_d": (r"$\dot\psi_d$", "rad/s"),
    "phase": (r"$\Phi$", "1"),
    "cross_x": (r"$(\dot p\times\dot\Theta)_x$", "m rad/s^2"), "cross_y": (r"$(\dot p\times\dot\Theta)_y$", "m rad/s^2"),
    "t": (r"$t$", "s"),
})
NAMES = tuple(VARIABLES)
COMMANDS = ("vx_d", "vy_d", "wz_d")
TIME = "t"


def label(name):
    lab, unit = VARIABLES.get(name, (name, ""))
    return f"{lab} [{unit}]" if unit and unit != "1" else lab


class Samples:
    """Columns of V (numpy arrays, NaN where a sample has no value, e.g. a leg without a touchdown in the
    horizon) plus `hold` (command stretch index), `steady` (bool) and `run` (source index)."""

    def __init__(self, cols, hold, steady, run, sources=()):
        self.cols = cols
        self.hold = np.asarray(hold, int)
        self.steady = np.asarray(steady, bool)
        self.run = np.asarray(run, int)
        self.sources = list(sources)

    def __len__(self):
        return self.hold.size

    def __getitem__(self, name):
        return self.cols[name]

    def names(self):
        return [n for n in NAMES if n in self.cols]

    def subset(self, mask):
        mask = np.asarray(mask, bool)
        return Samples({k: v[mask] for k, v in self.cols.items()}, self.hold[mask], self.steady[mask],
                       self.run[mask], self.sources)

    def steady_only(self):
        return self.subset(self.steady)

    @staticmethod
    def concat(parts):
        parts = [p for p in parts if len(p)]
        if not parts:
            return Samples({n: np.zeros(0) for n in NAMES}, [], [], [], [])
        cols = {n: np.concatenate([p.cols[n] for p in parts]) for n in parts[0].cols}
        hold, run, off, roff, sources = [], [], 0, 0, []
        for p in parts:
            hold.append(p.hold + off)
            run.append(p.run + roff)
            off += (p.hold.max() + 1) if len(p) else 0
            roff += (p.run.max() + 1) if len(p) else 0
            sources += p.sources
        return Samples(cols, np.concatenate(hold), np.concatenate([p.steady for p in parts]),
                       np.concatenate(run), sources)


def _rot_z_T(yaw, v):
    c, s = math.cos(yaw), math.sin(yaw)
    return (c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2])


def read_plan_trace(path):
    """The plan trace's lines (dicts); a torn last line is skipped."""
    out = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            try:
                out.append(json.loads(line))
            except ValueError:
                break
    return out


def samples_from_plans(plans, start_s=1.5, settle_s=1.0, source=""):
    """V from the lines of one plan trace.  Only plans of a stepping gait after the start of locomotion are
    used.  Needs the extraction fields of the trace (cmd, phase, truth, steps_H)."""
    rows = [p for p in plans if p.get("t", 0.0) >= start_s and p.get("period", 0.0) > 0 and "truth" in p]
    if rows and "steps_H" not in rows[0]:
        raise ValueError(f"{source or 'plan trace'}: no extraction fields (steps_H, cmd, phase, truth): "
                         "written by an older cheetah-run")
    n = len(rows)
    cols = {k: np.full(n, np.nan) for k in NAMES}
    hold = np.zeros(n, int)
    steady = np.zeros(n, bool)
    last_cmd, h, t_change = None, -1, start_s
    for i, p in enumerate(rows):
        tr = p["truth"]
        roll, pitch, yaw = tr["rpy"]
        v = _rot_z_T(yaw, tr["v_W"])
        w = _rot_z_T(yaw, tr["omega_W"])
        cols["px"][i], cols["py"][i], cols["pz"][i] = tr["p_W"]
        cols["roll"][i], cols["pitch"][i], cols["yaw"][i] = roll, pitch, yaw
        cols["vx"][i], cols["vy"][i], cols["vz"][i] = v
        cols["wx"][i], cols["wy"][i], cols["wz"][i] = w
        # The force of the first segment, turned into the heading frame of the robot now.
        f0 = p["segments"][0]["f_W"] if p.get("segments") else [[math.nan] * 3] * 4
        for li, leg in enumerate(LEGS):
            st = p["steps_H"][li] if li < len(p["steps_H"]) else None
            if st is not None:
                cols[f"r_{leg}_x"][i], cols[f"r_{leg}_y"][i] = st["r_hip_H"][0], st["r_hip_H"][1]
            fx, fy, fz = _rot_z_T(yaw, f0[li])
            cols[f"f_{leg}_x"][i], cols[f"f_{leg}_y"][i], cols[f"f_{leg}_z"][i] = fx, fy, fz
        cmd = tuple(p["cmd"])
        cols["vx_d"][i], cols["vy_d"][i], cols["wz_d"][i] = cmd
        cols["phase"][i] = p["phase"]
        # pdot x Thetadot in H (4.27 keeps (vy wz, -vx wz)); the full product's x and y.
        cols["cross_x"][i] = v[1] * w[2] - v[2] * w[1]
        cols["cross_y"][i] = v[2] * w[0] - v[0] * w[2]
        cols["t"][i] = p["t"] - start_s
        if cmd != last_cmd:
            h += 1
            last_cmd = cmd
            t_change = p["t"]
        hold[i] = h
        steady[i] = p["t"] - t_change >= settle_s
    return Samples(cols, hold, steady, np.zeros(n, int), [source])


def load_samples(paths, start_s=1.5, settle_s=1.0):
    """V from several plan traces (one run each), concatenated; `run` tells them apart."""
    return Samples.concat([samples_from_plans(read_plan_trace(p), start_s, settle_s, p) for p in paths])
