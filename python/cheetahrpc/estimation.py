"""State and contact estimation (lib/include/cheetahrpc/estimation.h)."""
import ctypes as C

import numpy as np

from . import _lib
from . import _types as T
from ._handle import Handle, fill_struct, out, struct_to_dict, vec


def default_estimator_params():
    """The C defaults as a dict (robot_file as the C API names it)."""
    p = T.EstimatorParams()
    _lib.check(_lib.fn("cheetah_estimator_params_default")(C.byref(p)))
    return struct_to_dict(p)


class Estimator(Handle):
    """Orientation filter + contact fusion + Kalman filter, one update per tick.

    Estimator(robot_file=None, **params): params are cheetah_estimator_params fields (see
    default_estimator_params()); unknown names raise TypeError, bad values InvalidArgumentError."""
    _destroy = "cheetah_estimator_destroy"
    _last_error = "cheetah_estimator_last_error"

    def __init__(self, robot_file=None, **params):
        super().__init__()
        p = T.EstimatorParams()
        _lib.check(_lib.fn("cheetah_estimator_params_default")(C.byref(p)))
        fill_struct(p, params, "estimator params")
        p.robot_file = _lib.encode(robot_file) if robot_file is not None else \
            _lib.encode(_lib.resolve_data_file(p.robot_file.decode()))
        self._keep = p.robot_file
        err = _lib.err_buffer()
        _lib.check_err(_lib.fn("cheetah_estimator_create")(C.byref(p), C.byref(self._ptr), err, len(err)), err)
        self._in = T.EstimatorInput()

    @staticmethod
    def default_input():
        """dt 1 ms, still and level, zero joints, all legs in stance at subphase 0.5, as a dict."""
        i = T.EstimatorInput()
        _lib.check(_lib.fn("cheetah_estimator_input_default")(C.byref(i)))
        return struct_to_dict(i)

    def update(self, **fields):
        """One tick; fields of cheetah_estimator_input (dt, gyro_B, accel_B, quat_WB_imu, q, qd, tau,
        scheduled_stance, subphase), the rest from the defaults.  Returns the estimate (see get())."""
        i = T.EstimatorInput()
        _lib.check(_lib.fn("cheetah_estimator_input_default")(C.byref(i)))
        fill_struct(i, fields, "estimator input")
        self._call("cheetah_estimator_update", C.byref(i))
        return self.get()

    def reset(self, p_W, v_W, quat_WB=None, accel_B=None):
        q = vec(quat_WB, 4, "quat_WB") if quat_WB is not None else None
        a = vec(accel_B, 3, "accel_B") if accel_B is not None else None
        self._call("cheetah_estimator_reset", vec(p_W, 3, "p_W"), vec(v_W, 3, "v_W"), q, a)

    def get(self):
        """The estimate as a dict of numpy arrays (quat_WB, R_WB (3, 3), rpy, p_W, v_W, foot_W (4, 3), contact
        probabilities, events, ...)."""
        e = T.Estimate()
        self._call("cheetah_estimator_get", C.byref(e))
        return estimate_dict(e)

    def gyro_bias(self):
        o = out(3)
        self._call("cheetah_estimator_gyro_bias", o)
        return np.array(o)


def estimate_dict(e):
    d = struct_to_dict(e)
    d["R_WB"] = d["R_WB"].reshape(3, 3)
    return d
