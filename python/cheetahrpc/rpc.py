"""Regularized Predictive Control (lib/include/cheetahrpc/rpc.h): the solver handle, plans as numpy arrays,
and rpc-bench instance files."""
import ctypes as C
import json

import numpy as np

from . import _lib
from . import _types as T
from . import errors as E
from ._handle import Handle, arr, fill_struct, heuristics_spec, struct_to_dict

DEFAULT_RPC_FILE = "config/rpc/rpc.yaml"


def plan_status_name(status):
    """The library's name of a plan status, when this build has a naming function (looked up at call time:
    the plan status is moving from IPOPT's raw code to a library enum); None otherwise."""
    lib = _lib.load_library()
    for name in _lib.PLAN_STATUS_NAME_FUNCTIONS:
        if lib.has(name):
            f = getattr(lib.cdll, name)
            f.restype, f.argtypes = C.c_char_p, [C.c_int]
            s = f(int(status))
            return s.decode() if s else None
    return None


class Plan:
    """A solved plan.  Segment k runs from knot k to k + 1 over dt[k].

    Arrays (N segments, F legs): dt (N,), contact (N, F) bool, states (N + 1, 12) = (p, rpy, v, rpy rates),
    footsteps (N, F, 3) = foot vector from the CoM r_W [m], forces (N, F, 3) = ground reaction force f_W [N];
    plus times (N + 1,) knot times from t_start and com (N + 1, 3) CoM positions."""

    def __init__(self, c_plan):
        p = c_plan
        n, f = p.num_segments, p.num_legs
        self.id, self.status, self.iterations, self.cost = int(p.id), p.status, p.iterations, p.cost
        self.solve_time_s, self.t_request, self.t_start = p.solve_time_s, p.t_request, p.t_start
        self.predicted_delay_s, self.num_segments, self.num_legs = p.predicted_delay_s, n, f
        self.dt = arr(p.dt)[:n]
        self.contact = arr(p.contact)[:n, :f].astype(bool)
        self.states = arr(p.x)[: n + 1]
        self.footsteps = arr(p.r_W)[:n, :f]
        self.forces = arr(p.f_W)[:n, :f]
        # Fields a newer header may add (e.g. ipopt_status) are copied when the mirror has them.
        for name, _ in p._fields_:
            if not hasattr(self, name) and name not in ("x", "r_W", "f_W"):
                setattr(self, name, getattr(p, name))

    @property
    def times(self):
        return self.t_start + np.concatenate([[0.0], np.cumsum(self.dt)])

    @property
    def com(self):
        return self.states[:, 0:3]

    @property
    def footstep_positions(self):
        """(N, F, 3) world foot positions p_k + r_k [m] (the CoM at the segment's start knot)."""
        return self.states[:-1, None, 0:3] + self.footsteps

    @property
    def status_name(self):
        return plan_status_name(self.status)

    def to_dict(self):
        d = {"id": self.id, "status": self.status, "iterations": self.iterations, "cost": self.cost,
             "solve_time_s": self.solve_time_s, "t_request": self.t_request, "t_start": self.t_start,
             "predicted_delay_s": self.predicted_delay_s, "num_segments": self.num_segments,
             "num_legs": self.num_legs, "dt": self.dt.tolist(), "contact": self.contact.astype(int).tolist(),
             "states": self.states.tolist(), "footsteps": self.footsteps.tolist(), "forces": self.forces.tolist()}
        if hasattr(self, "ipopt_status"):
            d["ipopt_status"] = self.ipopt_status
        return d

    def __repr__(self):
        return (f"Plan(status={self.status}, iterations={self.iterations}, cost={self.cost:.6g}, "
                f"num_segments={self.num_segments})")


def gait_index(name):
    """Index of a Table 6.1 gait for RpcInput.gait (InvalidArgumentError naming it when unknown)."""
    i = C.c_int()
    s = _lib.fn("cheetah_rpc_gait_index")(_lib.encode(name), C.byref(i))
    if s != E.OK:
        _lib.raise_for(s, f"unknown gait '{name}'")
    return i.value


def make_input(**fields):
    """A cheetah_rpc_input from the library's default (zero state at the default height, stand gait, all
    feet in contact) and fields: t, p_W, rpy, v_W, rpy_rate, gait (index or name), num_legs, leg_phase,
    p_foot_W (F, 3), foot_in_contact, f_applied_W (F, 3), v_des_B, yaw_rate_des, height_des, ground_z."""
    i = T.RpcInput()
    _lib.check(_lib.fn("cheetah_rpc_input_default")(C.byref(i)))
    if isinstance(fields.get("gait"), str):
        fields["gait"] = gait_index(fields["gait"])
    for key in ("p_foot_W", "f_applied_W"):  # per-leg rows, padded to the C capacity
        if key in fields:
            a = np.asarray(fields[key], dtype=float)
            full = np.zeros((T.NUM_LEGS_MAX, 3))
            full[: a.reshape(-1, 3).shape[0]] = a.reshape(-1, 3)
            fields[key] = full
    return fill_struct(i, fields, "rpc input")


class Rpc(Handle):
    """The RPC solver.  Rpc(robot_file=None, rpc_file=None, heuristics_file=None, async_=True,
    delay_compensation=True, print_level=0, heuristics=None); None = the C API's default file.  heuristics:
    the locomotion heuristics on, "none", "all", "NAME[,NAME...]" or a list of names (None: the heuristics
    file's `enabled` list; a bad name raises InvalidArgumentError naming the valid ones)."""
    _destroy = "cheetah_rpc_destroy"
    _last_error = "cheetah_rpc_last_error"

    def __init__(self, robot_file=None, rpc_file=None, heuristics_file=None, async_=True, delay_compensation=True,
                 print_level=0, heuristics=None):
        super().__init__()
        o = T.RpcOptions()
        _lib.check(_lib.fn("cheetah_rpc_options_default")(C.byref(o)))
        files = {}
        for key, given in (("robot_file", robot_file), ("rpc_file", rpc_file), ("heuristics_file", heuristics_file)):
            files[key] = str(given) if given is not None else _lib.resolve_data_file(getattr(o, key).decode())
        fill_struct(o, dict(files, async_=bool(async_), delay_compensation=bool(delay_compensation),
                            print_level=print_level, heuristics=heuristics_spec(heuristics)), "rpc options")
        self._keep = (o.robot_file, o.rpc_file, o.heuristics_file, o.heuristics)
        self.files = files
        self.async_ = bool(async_)
        err = _lib.err_buffer()
        _lib.check_err(_lib.fn("cheetah_rpc_create_ex")(C.byref(o), C.byref(self._ptr), err, len(err)), err)

    make_input = staticmethod(make_input)

    def solve(self, inp=None, **fields):
        """Synchronous solve of an input (a make_input() struct, or fields for make_input).  SolverError (with
        .plan) when IPOPT did not succeed."""
        if inp is None:
            inp = make_input(**fields)
        p = T.RpcPlan()
        s = _lib.fn("cheetah_rpc_solve")(self._h, C.byref(inp), C.byref(p))
        if s == E.ERR_SOLVER:
            e = E.SolverError(_lib.fn(self._last_error)(self._ptr).decode(), s, _lib.status_string(s))
            e.plan = Plan(p)
            raise e
        self._check(s)
        return Plan(p)

    def request(self, inp=None, **fields):
        """Hands an input to the solver thread.  True: accepted; False: busy this instant (try next tick)."""
        if inp is None:
            inp = make_input(**fields)
        s = _lib.fn("cheetah_rpc_request")(self._h, C.byref(inp))
        if s == E.ERR_BUSY:
            return False
        self._check(s)
        return True

    def poll(self):
        """(plan, is_new): the newest published plan, or (None, False) before the first."""
        p, new = T.RpcPlan(), C.c_int()
        s = _lib.fn("cheetah_rpc_poll")(self._h, C.byref(p), C.byref(new))
        if s == E.ERR_NOT_READY:
            return None, False
        self._check(s)
        return Plan(p), bool(new.value)

    def statistics(self):
        """Solver-thread counters as a dict; status_counts maps each solve status name to its solve count,
        ipopt_status_counts each IPOPT code (the detail) to its count."""
        st = T.RpcStats()
        self._call("cheetah_rpc_statistics", C.byref(st))
        d = struct_to_dict(st)
        counts = d.pop("status_count")
        d["status_counts"] = {plan_status_name(s) or str(s): int(counts[s]) for s in range(T.SOLVE_STATUS_COUNT)}
        n = d.pop("num_ipopt_status")
        codes, icounts = d.pop("ipopt_status_code"), d.pop("ipopt_status_count")
        d["ipopt_status_counts"] = {int(codes[i]): int(icounts[i]) for i in range(n)}
        return d


# ---- rpc-bench instance files ----
def load_instance(path):
    """An instance file (rpc-bench --write-instances) as a dict, arrays as numpy (dt (N,), contact (N, F),
    x0 (12,), x_ref (N, 12), p_foot0_W (F, 3), ...).  FileError / ParseError with the file name."""
    path = str(path)
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise E.FileError(f"{path}: cannot open ({e.strerror})", E.ERR_FILE, "file error") from None
    try:
        d = json.loads(text)
    except json.JSONDecodeError as e:
        raise E.ParseError(f"{path}: not JSON ({e})", E.ERR_PARSE, "parse error") from None
    if not isinstance(d, dict) or not str(d.get("format", "")).startswith("cheetah-rpc-instance"):
        raise E.ParseError(f"{path}: not an RPC instance (key 'format' is not cheetah-rpc-instance-*)", E.ERR_PARSE,
                           "parse error")
    return {k: (np.asarray(v) if isinstance(v, list) else v) for k, v in d.items()}


def solve_instance_file(path):
    """Solves an instance file exactly as rpc-bench does (same options, cold start from the references): its
    cost equals rpc-bench --json's.  SolverError (with .plan) when IPOPT did not succeed."""
    p = T.RpcPlan()
    err = _lib.err_buffer()
    s = _lib.fn("cheetah_rpc_solve_instance_file")(_lib.encode(str(path)), C.byref(p), err, len(err))
    if s == E.ERR_SOLVER:
        e = E.SolverError(err.value.decode(errors="replace"), s, _lib.status_string(s))
        e.plan = Plan(p)
        raise e
    _lib.check_err(s, err)
    return Plan(p)
