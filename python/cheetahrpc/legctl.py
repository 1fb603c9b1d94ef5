"""Leg control and swing trajectories (lib/include/cheetahrpc/legctl.h)."""
import ctypes as C

import numpy as np

from . import _lib
from . import _types as T
from ._handle import Handle, arr, fill_struct, out, vec

LEG_MODES = {"passive": 0, "swing": 1, "stance": 2}


def swing_sample(p0, pf, apex_height_m, duration_s, s):
    """(p, v, a) of the swing trajectory p0 -> pf at s = t / duration in [0, 1]."""
    p, v, a = out(3), out(3), out(3)
    _lib.check(_lib.fn("cheetah_swing_sample")(vec(p0, 3, "p0"), vec(pf, 3, "pf"), float(apex_height_m),
                                               float(duration_s), float(s), p, v, a))
    return np.array(p), np.array(v), np.array(a)


class LegController(Handle):
    """LegController(robot_file=None, **params): params are cheetah_legctl_params fields."""
    _destroy = "cheetah_legctl_destroy"
    _last_error = "cheetah_legctl_last_error"

    def __init__(self, robot_file=None, **params):
        super().__init__()
        p = T.LegctlParams()
        _lib.check(_lib.fn("cheetah_legctl_params_default")(C.byref(p)))
        fill_struct(p, params, "leg controller params")
        p.robot_file = _lib.encode(robot_file) if robot_file is not None else \
            _lib.encode(_lib.resolve_data_file(p.robot_file.decode()))
        self._keep = p.robot_file
        err = _lib.err_buffer()
        _lib.check_err(_lib.fn("cheetah_legctl_create")(C.byref(p), C.byref(self._ptr), err, len(err)), err)

    @property
    def num_legs(self):
        n = C.c_int()
        self._call("cheetah_legctl_num_legs", C.byref(n))
        return n.value

    def update_leg(self, leg, mode, q, qd, p_ref_B=(0, 0, 0), v_ref_B=(0, 0, 0), a_ref_B=(0, 0, 0),
                   f_grf_B=(0, 0, 0), R_WB=None, strict=True):
        """The motor-board command of one leg: dict with q_des, qd_des, kp, kd, tau_ff (arrays over the 3
        joints), tau_unclamped, saturated, fault.  mode: "passive", "swing", "stance" or 0/1/2.  With
        strict=False a refused input returns the library's safe damping command (fault True) instead of
        raising."""
        ref = T.LegReference()
        fill_struct(ref, {"mode": LEG_MODES.get(mode, mode) if isinstance(mode, str) else mode,
                          "p_ref_B": p_ref_B, "v_ref_B": v_ref_B, "a_ref_B": a_ref_B, "f_grf_B": f_grf_B},
                    "leg reference")
        if isinstance(mode, str) and mode not in LEG_MODES:
            raise ValueError(f"unknown leg mode '{mode}' (known: {', '.join(LEG_MODES)})")
        # q, qd may carry NaN on purpose (the library then sends the fault command): no finiteness check here.
        qa = np.asarray(q, dtype=float).reshape(3)
        qda = np.asarray(qd, dtype=float).reshape(3)
        R = vec(R_WB, 9, "R_WB") if R_WB is not None else None
        o = T.LegCommand()
        s = _lib.fn("cheetah_legctl_update_leg")(self._h, leg, C.byref(ref), (C.c_double * 3)(*qa),
                                                 (C.c_double * 3)(*qda), R, C.byref(o))
        if strict:
            self._check(s)
        j = o.joint
        return {"q_des": np.array([j[k].q_des for k in range(3)]), "qd_des": np.array([j[k].qd_des for k in range(3)]),
                "kp": np.array([j[k].kp for k in range(3)]), "kd": np.array([j[k].kd for k in range(3)]),
                "tau_ff": np.array([j[k].tau_ff for k in range(3)]), "tau_unclamped": arr(o.tau_unclamped),
                "saturated": bool(o.saturated), "fault": bool(o.fault), "status": s}
