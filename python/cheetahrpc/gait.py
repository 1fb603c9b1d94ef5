"""Gait table and phase-based gait scheduler (lib/include/cheetahrpc/gait.h)."""
import ctypes as C

import numpy as np

from . import _lib
from . import _types as T
from ._handle import Handle, fill_struct, struct_to_dict


def _gait_def_dict(g):
    return {"name": g.name.decode() if g.name else None, "period_s": g.period_s,
            "switching_phase": g.switching_phase, "offset": np.array(g.offset[: g.num_legs])}


def gait_table():
    """The gait table (thesis Table 6.1) as a list of dicts: name, period_s (inf for stand), switching_phase,
    offset (per leg)."""
    n = C.c_int()
    _lib.check(_lib.fn("cheetah_gait_table_size")(C.byref(n)))
    rows = []
    for i in range(n.value):
        g = T.GaitDef()
        _lib.check(_lib.fn("cheetah_gait_table_entry")(i, C.byref(g)))
        rows.append(_gait_def_dict(g))
    return rows


def gait_index(name):
    """Table index of a gait name (InvalidArgumentError naming the gait for an unknown one)."""
    i = C.c_int()
    s = _lib.fn("cheetah_gait_table_find")(_lib.encode(name), C.byref(i))
    if s != 0:
        known = ", ".join(g["name"] for g in gait_table())
        _lib.raise_for(s, f"unknown gait '{name}' (known: {known})")
    return i.value


class GaitScheduler(Handle):
    """GaitScheduler(**params): fields of cheetah_gait_params (num_legs, max_phase_correction, ...); starts in
    stand."""
    _destroy = "cheetah_gait_destroy"
    _last_error = "cheetah_gait_last_error"

    def __init__(self, **params):
        super().__init__()
        p = T.GaitParams()
        _lib.check(_lib.fn("cheetah_gait_params_default")(C.byref(p)))
        fill_struct(p, params, "gait params")
        self.num_legs = p.num_legs
        _lib.check(_lib.fn("cheetah_gait_create")(C.byref(p), C.byref(self._ptr)))

    def set(self, name):
        self._call("cheetah_gait_set", _lib.encode(name))

    def set_custom(self, period_s, switching_phase, offset, name=None):
        g = T.GaitDef()
        off = np.asarray(offset, dtype=float).reshape(-1)
        g.name, g.period_s, g.switching_phase, g.num_legs = _lib.encode(name), period_s, switching_phase, off.size
        fill_struct(g, {"offset": off}, "gait")
        self._keep = g.name
        self._call("cheetah_gait_set_custom", C.byref(g))

    def set_period(self, period_s, clamp=True):
        self._call("cheetah_gait_set_period", float(period_s), 1 if clamp else 0)

    def adapted_period(self, height_m, v_xy_W, yaw_rate=0.0, r_xy_legs=None, swing_time_s=0.0):
        o = C.c_double()
        v = (C.c_double * 2)(*np.asarray(v_xy_W, dtype=float).reshape(2))
        r = None
        if r_xy_legs is not None:
            a = np.asarray(r_xy_legs, dtype=float).reshape(-1)
            r = (C.c_double * a.size)(*a)
        self._call("cheetah_gait_adapted_period", float(height_m), v, float(yaw_rate), r, float(swing_time_s),
                   C.byref(o))
        return o.value

    def update(self, dt):
        self._call("cheetah_gait_update", float(dt))

    def current(self):
        """(name, period_s, overall_phase)."""
        n, p, ph = C.c_char_p(), C.c_double(), C.c_double()
        self._call("cheetah_gait_current", C.byref(n), C.byref(p), C.byref(ph))
        return n.value.decode(), p.value, ph.value

    def leg(self, leg):
        """dict: stance, phase, subphase, switching_phase, time_remaining_s, stance_duration_s, swing_duration_s."""
        s = T.GaitLegState()
        self._call("cheetah_gait_leg", leg, C.byref(s))
        d = struct_to_dict(s)
        d["stance"] = bool(d["stance"])
        return d

    def contact_at(self, leg, t_ahead_s):
        c = C.c_int()
        self._call("cheetah_gait_contact_at", leg, float(t_ahead_s), C.byref(c))
        return bool(c.value)

    def phase_at(self, leg, t_ahead_s):
        p = C.c_double()
        self._call("cheetah_gait_phase_at", leg, float(t_ahead_s), C.byref(p))
        return p.value
