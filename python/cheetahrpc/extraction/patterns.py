"""Command patterns of the exploration (thesis 4.1.1): steady-state staircases and randomized holds of the
forward, lateral and turning commands (ranges 4.1-4.3, clipped to what the robot trots), as cheetah-run
`--timeline T:VX:VY:WZ,...` strings.

A pattern is a list of holds (t, vx, vy, wz): the command from t on, t counted from the start of locomotion
(cheetah-run's --start).  The staircase is the thesis' (Fig. 4-17): up by one step every hold time to the
maximum, down through zero to the minimum, back up to zero.  Randomized holds draw every command uniformly in
its range and hold it for a random time, seeded, so a validation run differs from the exploration's pattern
while covering the same ranges.
"""
import numpy as np

AXES = ("vx", "vy", "wz")

# Per robot: the command range of each axis the exploration covers (thesis 4.1-4.3: [-2, 2] m/s and rad/s,
# clipped where the robot does not trot with the shipped heuristics) and the staircase step.
# Mini Cheetah probes (cheetah-run, trot, shipped heuristics, --rpc-solve-model 1.5:0.7): a 4 s hold at
# 2 m/s falls (a thigh touches the ground at the step down), 1.8 holds, so +-1.6 m/s in the thesis' 0.4 m/s
# steps; sideways it falls at 1.6 m/s after 2 s at 1.2 (so +-1 m/s); turning to 2 rad/s stays upright;
# 2 m/s with 2 rad/s falls, 1.5 with 1.5 held for 2 s, but 1.2 m/s with 1.2 rad/s and 0.5 m/s sideways falls
# after a few seconds (so 1 with 1 and 0.3 sideways).
ROBOT_RANGES = {
    "mini_cheetah": {"vx": (-1.6, 1.6, 0.4), "vy": (-1.0, 1.0, 0.25), "wz": (-2.0, 2.0, 0.4),
                     "combined": {"vx": (-1.0, 1.0), "vy": (-0.3, 0.3), "wz": (-1.0, 1.0)}},
    "cheetah3": {"vx": (-1.6, 1.6, 0.4), "vy": (-1.0, 1.0, 0.25), "wz": (-1.6, 1.6, 0.4),
                 "combined": {"vx": (-1.2, 1.2), "vy": (-0.5, 0.5), "wz": (-1.2, 1.2)}},
}


def ranges_for(robot):
    return ROBOT_RANGES.get(robot, ROBOT_RANGES["mini_cheetah"])


def staircase_levels(lo, hi, step):
    """0, step, ..., hi, hi - step, ..., lo, lo + step, ..., 0 (the levels of the thesis' staircase)."""
    up = np.arange(0.0, hi + 1e-9, step)
    down = np.arange(up[-1] - step, lo - 1e-9, -step)
    back = np.arange(down[-1] + step, 1e-9, step) if down.size else np.zeros(0)
    return [round(float(v), 6) for v in np.concatenate([up, down, back])]


def staircase(axis, lo, hi, step, hold_s, others=None):
    """Holds of a staircase of one axis (the others constant, default 0)."""
    base = dict(vx=0.0, vy=0.0, wz=0.0, **(others or {}))
    out = []
    for k, v in enumerate(staircase_levels(lo, hi, step)):
        c = dict(base, **{axis: v})
        out.append((round(k * hold_s, 6), c["vx"], c["vy"], c["wz"]))
    return out


def combined_staircase(ranges, steps, hold_s):
    """Two or more axes stepping together (e.g. forward speed and turn rate: the high-speed turning product
    p_x * yaw rate sweeps its range); each axis' staircase scaled to its own range."""
    levels = staircase_levels(-1.0, 1.0, 1.0 / steps)
    out = []
    for k, s in enumerate(levels):
        c = {a: (s * (ranges[a][1] if s >= 0 else -ranges[a][0])) for a in AXES if a in ranges}
        out.append((round(k * hold_s, 6), c.get("vx", 0.0), c.get("vy", 0.0), c.get("wz", 0.0)))
    return out


def random_holds(ranges, duration_s, hold_s=(2.0, 6.0), seed=0):
    """Randomized holds: every axis in `ranges` ({axis: (lo, hi)}) drawn uniformly, held for a time drawn in
    hold_s, until duration_s; axes not in `ranges` stay 0."""
    rng = np.random.default_rng(seed)
    out, t = [], 0.0
    while t < duration_s - 1e-9:
        c = {a: (round(float(rng.uniform(*ranges[a])), 3) if a in ranges else 0.0) for a in AXES}
        out.append((round(t, 6), c["vx"], c["vy"], c["wz"]))
        t += float(rng.uniform(*hold_s))
    return out


def duration(holds, hold_s):
    """The time the pattern's last hold ends (its start plus hold_s)."""
    return holds[-1][0] + hold_s if holds else 0.0


def timeline_arg(holds):
    """The --timeline value of a pattern."""
    return ",".join(f"{t:g}:{vx:g}:{vy:g}:{wz:g}" for t, vx, vy, wz in holds)


def parse_timeline(text):
    """The holds of a --timeline value."""
    out = []
    for item in text.split(","):
        t, vx, vy, wz = (float(v) for v in item.split(":"))
        out.append((t, vx, vy, wz))
    return out


def exploration_plan(robot="mini_cheetah", hold_s=4.0, seed=1, scale=1.0):
    """The default exploration and validation runs: {group: {"explore": holds, "validate": holds, "duration"}}.
    Each group isolates one operating condition (thesis 4.1.1): forward, lateral, turning, and combined
    (forward speed with turn rate and a lateral component: high-speed turning).  The exploration is the
    staircase, the validation randomized holds over the same ranges and for as long (another command pattern,
    so that a relation that only exists through the staircase's timing does not validate).  `scale` < 1
    shortens the holds (smoke tests)."""
    R = ranges_for(robot)
    h = hold_s * scale
    plan = {}
    for group, axis in (("forward", "vx"), ("lateral", "vy"), ("turning", "wz")):
        lo, hi, step = R[axis]
        ex = staircase(axis, lo, hi, step, h)
        T = duration(ex, h)
        plan[group] = {"explore": ex, "validate": random_holds({axis: (lo, hi)}, T, (0.5 * h, 1.5 * h), seed),
                       "duration": T, "varied": [axis]}
    C = R["combined"]
    ex = combined_staircase({"vx": C["vx"], "wz": C["wz"]}, 4, h)
    # The lateral component rides on the staircase as a slower square wave, so vy is not a copy of vx.
    ex = [(t, vx, (C["vy"][1] if (k // 3) % 2 == 0 else C["vy"][0]) if k else 0.0, wz)
          for k, (t, vx, vy, wz) in enumerate(ex)]
    T = duration(ex, h)
    plan["combined"] = {"explore": ex, "validate": random_holds(C, T, (0.5 * h, 1.5 * h), seed + 1),
                        "duration": T, "varied": ["vx", "vy", "wz"]}
    return plan
