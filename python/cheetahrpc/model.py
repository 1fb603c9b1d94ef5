"""Robot model and per-leg kinematics (lib/include/cheetahrpc/model.h)."""
import ctypes as C

import numpy as np

from . import _lib
from ._handle import Handle, out, vec

DEFAULT_ROBOT_FILE = "config/robots/mini_cheetah.yaml"  # the C API's default robot file


class Model(Handle):
    """A robot loaded from a robot file (default: the Mini Cheetah).  Legs in file order (FR, FL, BR, BL);
    q = (abad, hip, knee) [rad]; positions [m]; 3x3 results as numpy (3, 3) arrays."""
    _destroy = "cheetah_model_destroy"
    _last_error = "cheetah_model_last_error"

    def __init__(self, path=None):
        super().__init__()
        self.path = _lib.resolve_data_file(DEFAULT_ROBOT_FILE) if path is None else str(path)
        err = _lib.err_buffer()
        _lib.check_err(_lib.fn("cheetah_model_load_ex")(_lib.encode(self.path), C.byref(self._ptr), err,
                                                         len(err)), err)

    @classmethod
    def load(cls, path=None):
        return cls(path)

    # ---- accessors ----
    @property
    def name(self):
        s = C.c_char_p()
        self._call("cheetah_model_name", C.byref(s))
        return s.value.decode()

    @property
    def num_legs(self):
        n = C.c_int()
        self._call("cheetah_model_num_legs", C.byref(n))
        return n.value

    def leg_name(self, leg):
        s = C.c_char_p()
        self._call("cheetah_model_leg_name", leg, C.byref(s))
        return s.value.decode()

    @property
    def leg_names(self):
        return [self.leg_name(i) for i in range(self.num_legs)]

    @property
    def mass(self):
        m = C.c_double()
        self._call("cheetah_model_mass", C.byref(m))
        return m.value

    @property
    def inertia(self):
        o = out(9)
        self._call("cheetah_model_inertia", o)
        return np.array(o).reshape(3, 3)

    def hip_position(self, leg):
        o = out(3)
        self._call("cheetah_model_hip_position", leg, o)
        return np.array(o)

    @property
    def hip_positions(self):
        """(num_legs, 3) abad joint locations in the body frame [m]."""
        return np.array([self.hip_position(i) for i in range(self.num_legs)])

    @property
    def nominal_height(self):
        h = C.c_double()
        self._call("cheetah_model_nominal_height", C.byref(h))
        return h.value

    def stand_angles(self, leg):
        o = out(3)
        self._call("cheetah_model_stand_angles", leg, o)
        return np.array(o)

    def joint_limits(self, leg):
        """(q_min, q_max) [rad]."""
        lo, hi = out(3), out(3)
        self._call("cheetah_model_joint_limits", leg, lo, hi)
        return np.array(lo), np.array(hi)

    def torque_limits(self, leg):
        o = out(3)
        self._call("cheetah_model_torque_limits", leg, o)
        return np.array(o)

    # ---- kinematics ----
    def _q_fn(self, name, leg, q, n, shape=None):
        o = out(n)
        self._call(name, leg, vec(q, 3, "q"), o)
        a = np.array(o)
        return a.reshape(shape) if shape else a

    def foot_position_body(self, leg, q):
        return self._q_fn("cheetah_model_foot_position_body", leg, q, 3)

    def foot_position_hip(self, leg, q):
        return self._q_fn("cheetah_model_foot_position_hip", leg, q, 3)

    def foot_jacobian(self, leg, q):
        """J[r, c] = d p_r / d q_c."""
        return self._q_fn("cheetah_model_foot_jacobian", leg, q, 9, (3, 3))

    def foot_jdot_qdot(self, leg, q, qd):
        o = out(3)
        self._call("cheetah_model_foot_jdot_qdot", leg, vec(q, 3, "q"), vec(qd, 3, "qd"), o)
        return np.array(o)

    def leg_mass_matrix(self, leg, q):
        return self._q_fn("cheetah_model_leg_mass_matrix", leg, q, 9, (3, 3))

    def foot_op_space_inertia(self, leg, q):
        return self._q_fn("cheetah_model_foot_op_space_inertia", leg, q, 9, (3, 3))

    def inverse_kinematics(self, leg, p_hip):
        """(q, reachable): joint angles for a foot position in the hip frame; reachable False when the target
        is out of reach (q then points the leg towards it)."""
        o, r = out(3), C.c_int()
        self._call("cheetah_model_inverse_kinematics", leg, vec(p_hip, 3, "p_hip"), o, C.byref(r))
        return np.array(o), bool(r.value)

    def __repr__(self):
        return f"Model({self.path!r})" if not self.closed else "Model(closed)"
