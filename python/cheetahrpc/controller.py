"""The whole locomotion controller, ticked at 1 kHz (lib/include/cheetahrpc/controller.h).

Every C function is bound at call time: with a library that does not have the controller yet, creating a
Controller raises MissingSymbolError naming the function, and the rest of the package still works."""
import ctypes as C

import numpy as np

from . import _lib
from . import _types as T
from . import errors as E
from ._handle import Handle, arr, fill_struct, heuristics_spec, struct_to_dict
from .estimation import estimate_dict
from .rpc import Plan, gait_index

MODES = {"passive": 0, "stand_up": 1, "stand": 2, "locomotion": 3, "damping": 4}
MODE_NAMES = {v: k for k, v in MODES.items()}
SOLVER_MODES = {"threaded": 0, "simulated": 1, "simulated_latency": 1}


def _mode(m):
    if isinstance(m, str):
        if m not in MODES:
            raise ValueError(f"unknown mode '{m}' (known: {', '.join(MODES)})")
        return MODES[m]
    return int(m)


def default_options():
    o = T.ControllerOptions()
    _lib.check(_lib.fn("cheetah_controller_options_default")(C.byref(o)))
    return struct_to_dict(o)


def default_sensors():
    """The library's default sensor sample as a dict (arrays over CHEETAH_NUM_JOINTS_MAX joints)."""
    s = T.Sensors()
    _lib.check(_lib.fn("cheetah_sensors_default")(C.byref(s)))
    return struct_to_dict(s)


def default_command():
    c = T.Command()
    _lib.check(_lib.fn("cheetah_command_default")(C.byref(c)))
    return struct_to_dict(c)


class JointCommands:
    """One tick's output: q_des, qd_des, kp, kd, tau_ff as (num_joints,) arrays (index 3*leg + joint);
    status is the step's cheetah_status (ERR_NOT_FINITE: the sensors were refused and this is damping)."""

    def __init__(self, c, status):
        n = c.num_joints
        self.num_joints, self.status = n, status
        self.q_des, self.qd_des = arr(c.q_des)[:n], arr(c.qd_des)[:n]
        self.kp, self.kd, self.tau_ff = arr(c.kp)[:n], arr(c.kd)[:n], arr(c.tau_ff)[:n]

    @property
    def ok(self):
        return self.status == E.OK

    def torque(self, q, qd):
        """What the motor boards apply: kp (q_des - q) + kd (qd_des - qd) + tau_ff."""
        q, qd = np.asarray(q, float)[: self.num_joints], np.asarray(qd, float)[: self.num_joints]
        return self.kp * (self.q_des - q) + self.kd * (self.qd_des - qd) + self.tau_ff

    def all_finite(self):
        return all(np.all(np.isfinite(a)) for a in (self.q_des, self.qd_des, self.kp, self.kd, self.tau_ff))


class Controller(Handle):
    """Controller(robot_file=None, controller_file=None, solver_mode="threaded" | "simulated", heuristics=None,
    **options): further options are cheetah_controller_options fields (forced_latency_s, solve_rate_hz,
    model_scale, leg_silent_s, imu_timeout_s).  None files: the library's own defaults.  heuristics: the
    locomotion heuristics on, as Rpc's ("none", "all", "NAME[,NAME...]" or a list of names; None: the
    heuristics file's `enabled` list)."""
    _destroy = "cheetah_controller_destroy"
    _last_error = "cheetah_controller_last_error"

    def __init__(self, robot_file=None, controller_file=None, solver_mode="threaded", heuristics=None, **options):
        super().__init__()
        o = T.ControllerOptions()
        _lib.check(_lib.fn("cheetah_controller_options_default")(C.byref(o)))
        if isinstance(solver_mode, str):
            if solver_mode not in SOLVER_MODES:
                raise ValueError(f"unknown solver_mode '{solver_mode}' (known: threaded, simulated)")
            solver_mode = SOLVER_MODES[solver_mode]
        fill_struct(o, dict(options, solver_mode=solver_mode, heuristics=heuristics_spec(heuristics)),
                    "controller options")
        if robot_file is not None:
            o.robot_file = _lib.encode(str(robot_file))
        if controller_file is not None:
            o.controller_file = _lib.encode(str(controller_file))
        self._keep = (o.robot_file, o.controller_file, o.heuristics)
        err = _lib.err_buffer()
        _lib.check_err(_lib.fn("cheetah_controller_create_ex")(C.byref(o), C.byref(self._ptr), err, len(err)), err)
        self._sensors = T.Sensors()
        self._out = T.JointCommands()

    default_sensors = staticmethod(default_sensors)
    default_command = staticmethod(default_command)

    def step(self, sensors=None, strict=False, **fields):
        """One tick.  sensors: a dict (e.g. from default_sensors()) and/or fields (t, accel_B, gyro_B, quat_WB,
        imu_valid, num_legs, q, qd, tau, leg_valid); unspecified fields take the library's defaults.
        Returns JointCommands, always finite; with strict=True a refused sample raises NotFiniteError (the
        damping commands in .commands)."""
        s = self._sensors
        _lib.check(_lib.fn("cheetah_sensors_default")(C.byref(s)))
        if sensors:
            fill_struct(s, sensors, "sensors")
        if fields:
            fill_struct(s, fields, "sensors")
        st = _lib.fn("cheetah_controller_step")(self._h, C.byref(s), C.byref(self._out))
        cmds = JointCommands(self._out, st)
        if st == E.ERR_NOT_FINITE and not strict:
            return cmds
        if st != E.OK:
            try:
                self._check(st)
            except E.CheetahError as e:
                e.commands = cmds
                raise
        return cmds

    def set_command(self, v_des_B=None, yaw_rate_des=None, body_height=None, gait=None, mode=None, estop=None):
        """The operator's command from the next step on; unspecified fields take the library's defaults.
        gait: a name or index; mode: a name ("stand", "locomotion", ...) or cheetah_mode value."""
        c = T.Command()
        _lib.check(_lib.fn("cheetah_command_default")(C.byref(c)))
        f = {}
        if v_des_B is not None:
            f["v_des_B"] = v_des_B
        if yaw_rate_des is not None:
            f["yaw_rate_des"] = yaw_rate_des
        if body_height is not None:
            f["body_height"] = body_height
        if gait is not None:
            f["gait"] = gait_index(gait) if isinstance(gait, str) else gait
        if mode is not None:
            f["mode"] = _mode(mode)
        if estop is not None:
            f["estop"] = bool(estop)
        fill_struct(c, f, "command")
        self._call("cheetah_controller_set_command", C.byref(c))

    def set_mode(self, mode):
        self._call("cheetah_controller_set_mode", _mode(mode))

    def status(self):
        """dict of cheetah_controller_status (mode_name added; per-leg arrays cut to num_legs)."""
        st = T.ControllerStatus()
        self._call("cheetah_controller_get_status", C.byref(st))
        d = struct_to_dict(st)
        n = d["num_legs"]
        for k in ("scheduled_stance", "f_W", "footstep_W"):
            d[k] = d[k][:n]
        d["mode_name"] = MODE_NAMES.get(d["mode"], str(d["mode"]))
        return d

    def adaptation(self):
        """dict of cheetah_controller_adaptation: the learned heuristic parameters in force (thesis 4.34)."""
        a = T.ControllerAdaptation()
        self._call("cheetah_controller_get_adaptation", C.byref(a))
        return struct_to_dict(a)

    def estimate(self):
        e = T.Estimate()
        self._call("cheetah_controller_get_estimate", C.byref(e))
        return estimate_dict(e)

    def plan(self):
        """The newest plan the controller has, or None before the first."""
        p = T.RpcPlan()
        s = _lib.fn("cheetah_controller_get_plan")(self._h, C.byref(p))
        if s == E.ERR_NOT_READY:
            return None
        self._check(s)
        return Plan(p)
