"""The scenario's ground as the page draws it, from the same scenario file the simulator reads (docs/sim.md):
flat, slope, blocks, stairs, rough (the simulator's own height field, regenerated from its seed) and the
shaking platform at rest."""
import math

from . import config_files

MASK64 = (1 << 64) - 1


class MT19937_64:
    """std::mt19937_64, so the rough patch's heights equal those sim_ode/simulator.cpp draws from its seed."""

    def __init__(self, seed):
        self.mt = [0] * 312
        self.mt[0] = seed & MASK64
        for i in range(1, 312):
            self.mt[i] = (6364136223846793005 * (self.mt[i - 1] ^ (self.mt[i - 1] >> 62)) + i) & MASK64
        self.index = 312

    def _twist(self):
        mt = self.mt
        for i in range(312):
            x = (mt[i] & 0xFFFFFFFF80000000) | (mt[(i + 1) % 312] & 0x7FFFFFFF)
            xa = x >> 1
            if x & 1:
                xa ^= 0xB5026F5AA96619E9
            mt[i] = mt[(i + 156) % 312] ^ xa
        self.index = 0

    def __call__(self):
        if self.index >= 312:
            self._twist()
        y = self.mt[self.index]
        self.index += 1
        y ^= (y >> 29) & 0x5555555555555555
        y ^= (y << 17) & 0x71D67FFFEDA60000
        y ^= (y << 37) & 0xFFF7EEE000000000
        y ^= y >> 43
        return y & MASK64


def _uniform(rng, lo, hi):
    # libstdc++'s generate_canonical<double, 53> over a 64-bit engine: one draw divided by 2^64.
    u = float(rng()) / 18446744073709551616.0
    if u >= 1.0:
        u = math.nextafter(1.0, 0.0)
    return u * (hi - lo) + lo


def _rough(spec):
    amplitude = float(spec.get("amplitude_m", 0.02))
    cell = float(spec.get("cell_m", 0.05))
    size = float(spec.get("size_m", 4.0))
    seed = int(spec.get("seed", 1))
    n = int(round(size / cell)) + 1
    rng = MT19937_64(seed)
    heights = [_uniform(rng, 0.0, amplitude) for _ in range(n * n)]
    # heights[j * n + i] is at x = -half + i cell, y = half - j cell (Simulator::terrain_height).
    return {"n": n, "cell_m": cell, "half_m": 0.5 * (n - 1) * cell, "heights": [round(h, 5) for h in heights]}


def describe(name_or_path="flat"):
    path, doc = config_files.load("scenarios", name_or_path)
    t = doc.get("terrain") or {"type": "flat"}
    kind = t.get("type", "flat")
    out = {"name": doc.get("name", name_or_path), "type": kind, "slope_deg": float(t.get("slope_deg", 0.0)),
           "boxes": [], "rough": None}
    for b in t.get("blocks", []) or []:
        out["boxes"].append({"center_W": [float(v) for v in b["center_W"]], "size_m": [float(v) for v in b["size_m"]],
                             "yaw_rad": math.radians(float(b.get("yaw_deg", 0.0)))})
    if kind == "stairs":
        st = {"start_x_m": 0.5, "step_height_m": 0.05, "step_depth_m": 0.25, "width_m": 2.0, "num_steps": 4}
        st.update(t.get("stairs") or {})
        for i in range(int(st["num_steps"])):
            top = (i + 1) * float(st["step_height_m"])
            depth = 1.0 if i + 1 == int(st["num_steps"]) else float(st["step_depth_m"])
            out["boxes"].append({"center_W": [float(st["start_x_m"]) + i * float(st["step_depth_m"]) + depth / 2, 0.0,
                                              top / 2], "size_m": [depth, float(st["width_m"]), top], "yaw_rad": 0.0})
    if kind == "rough":
        out["rough"] = _rough(t.get("rough") or {})
    pl = doc.get("platform")
    if pl and pl.get("enabled", True):
        size = [float(v) for v in pl.get("size_m", [1.6, 1.2, 0.1])]
        top = float(pl.get("top_z_m", 0.0))
        out["boxes"].append({"center_W": [0.0, 0.0, top - size[2] / 2], "size_m": size, "yaw_rad": 0.0,
                             "platform": True})
    return out
