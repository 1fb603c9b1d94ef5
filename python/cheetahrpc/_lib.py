"""Locating and loading libcheetahrpc.so, and binding its C functions lazily.

Nothing is loaded at import.  The library is opened on the first call, and each C function is looked up the
first time it is called: a function that this build of the library lacks (e.g. the controller in a library
older than lib/include/cheetahrpc/controller.h) raises MissingSymbolError then, naming the function and the
library file, while everything else keeps working.

Search order (the first that exists wins; see library_candidates()):
  1. the environment variable CHEETAHRPC_LIB: the library file, or a folder holding libcheetahrpc.so.0;
  2. the build folder recorded when the package was installed from a source tree (_build_info.py), then
     ../../build/lib relative to this file (the package used straight from the source tree);
  3. the system loader: ctypes.util.find_library("cheetahrpc"), then "libcheetahrpc.so.0" as is
     (LD_LIBRARY_PATH, an installed PREFIX/lib known to ld.so).
"""
import ctypes as C
import ctypes.util
import os
import threading

from . import _types as T
from . import errors as E

SONAME = "libcheetahrpc.so.0"
_PKG_DIR = os.path.dirname(os.path.abspath(__file__))

try:  # written by setup.py at install time
    from . import _build_info
except ImportError:  # used from the source tree, not installed
    _build_info = None

_P = C.POINTER
_c = C.c_char_p
_i = C.c_int
_d = C.c_double
_sz = C.c_size_t
_dp = _P(C.c_double)
_ip = _P(C.c_int)
_vp = C.c_void_p
_st = C.c_int  # cheetah_status

# name -> (restype, argtypes).  Handles are void pointers.
PROTOTYPES = {
    # common.h
    "cheetah_status_string": (_c, [_i]),
    "cheetah_version": (_c, []),
    # model.h
    "cheetah_model_load_ex": (_st, [_c, _P(_vp), _c, _sz]),
    "cheetah_model_destroy": (None, [_vp]),
    "cheetah_model_last_error": (_c, [_vp]),
    "cheetah_model_name": (_st, [_vp, _P(_c)]),
    "cheetah_model_num_legs": (_st, [_vp, _ip]),
    "cheetah_model_leg_name": (_st, [_vp, _i, _P(_c)]),
    "cheetah_model_mass": (_st, [_vp, _dp]),
    "cheetah_model_inertia": (_st, [_vp, _dp]),
    "cheetah_model_hip_position": (_st, [_vp, _i, _dp]),
    "cheetah_model_nominal_height": (_st, [_vp, _dp]),
    "cheetah_model_stand_angles": (_st, [_vp, _i, _dp]),
    "cheetah_model_joint_limits": (_st, [_vp, _i, _dp, _dp]),
    "cheetah_model_torque_limits": (_st, [_vp, _i, _dp]),
    "cheetah_model_foot_position_body": (_st, [_vp, _i, _dp, _dp]),
    "cheetah_model_foot_position_hip": (_st, [_vp, _i, _dp, _dp]),
    "cheetah_model_foot_jacobian": (_st, [_vp, _i, _dp, _dp]),
    "cheetah_model_foot_jdot_qdot": (_st, [_vp, _i, _dp, _dp, _dp]),
    "cheetah_model_leg_mass_matrix": (_st, [_vp, _i, _dp, _dp]),
    "cheetah_model_foot_op_space_inertia": (_st, [_vp, _i, _dp, _dp]),
    "cheetah_model_inverse_kinematics": (_st, [_vp, _i, _dp, _dp, _ip]),
    # estimation.h
    "cheetah_estimator_params_default": (_st, [_P(T.EstimatorParams)]),
    "cheetah_estimator_input_default": (_st, [_P(T.EstimatorInput)]),
    "cheetah_estimator_create": (_st, [_P(T.EstimatorParams), _P(_vp), _c, _sz]),
    "cheetah_estimator_destroy": (None, [_vp]),
    "cheetah_estimator_last_error": (_c, [_vp]),
    "cheetah_estimator_reset": (_st, [_vp, _dp, _dp, _dp, _dp]),
    "cheetah_estimator_update": (_st, [_vp, _P(T.EstimatorInput)]),
    "cheetah_estimator_get": (_st, [_vp, _P(T.Estimate)]),
    "cheetah_estimator_gyro_bias": (_st, [_vp, _dp]),
    # gait.h
    "cheetah_gait_table_size": (_st, [_ip]),
    "cheetah_gait_table_entry": (_st, [_i, _P(T.GaitDef)]),
    "cheetah_gait_table_find": (_st, [_c, _ip]),
    "cheetah_gait_params_default": (_st, [_P(T.GaitParams)]),
    "cheetah_gait_create": (_st, [_P(T.GaitParams), _P(_vp)]),
    "cheetah_gait_destroy": (None, [_vp]),
    "cheetah_gait_last_error": (_c, [_vp]),
    "cheetah_gait_set": (_st, [_vp, _c]),
    "cheetah_gait_set_custom": (_st, [_vp, _P(T.GaitDef)]),
    "cheetah_gait_set_period": (_st, [_vp, _d, _i]),
    "cheetah_gait_adapted_period": (_st, [_vp, _d, _dp, _d, _dp, _d, _dp]),
    "cheetah_gait_update": (_st, [_vp, _d]),
    "cheetah_gait_current": (_st, [_vp, _P(_c), _dp, _dp]),
    "cheetah_gait_leg": (_st, [_vp, _i, _P(T.GaitLegState)]),
    "cheetah_gait_contact_at": (_st, [_vp, _i, _d, _ip]),
    "cheetah_gait_phase_at": (_st, [_vp, _i, _d, _dp]),
    # legctl.h
    "cheetah_swing_sample": (_st, [_dp, _dp, _d, _d, _d, _dp, _dp, _dp]),
    "cheetah_legctl_params_default": (_st, [_P(T.LegctlParams)]),
    "cheetah_legctl_create": (_st, [_P(T.LegctlParams), _P(_vp), _c, _sz]),
    "cheetah_legctl_destroy": (None, [_vp]),
    "cheetah_legctl_last_error": (_c, [_vp]),
    "cheetah_legctl_num_legs": (_st, [_vp, _ip]),
    "cheetah_legctl_update_leg": (_st, [_vp, _i, _P(T.LegReference), _dp, _dp, _dp, _P(T.LegCommand)]),
    # rpc.h
    "cheetah_rpc_options_default": (_st, [_P(T.RpcOptions)]),
    "cheetah_rpc_input_default": (_st, [_P(T.RpcInput)]),
    "cheetah_rpc_create_ex": (_st, [_P(T.RpcOptions), _P(_vp), _c, _sz]),
    "cheetah_rpc_destroy": (None, [_vp]),
    "cheetah_rpc_last_error": (_c, [_vp]),
    "cheetah_rpc_gait_index": (_st, [_c, _ip]),
    "cheetah_rpc_solve": (_st, [_vp, _P(T.RpcInput), _P(T.RpcPlan)]),
    "cheetah_rpc_request": (_st, [_vp, _P(T.RpcInput)]),
    "cheetah_rpc_poll": (_st, [_vp, _P(T.RpcPlan), _ip]),
    "cheetah_rpc_statistics": (_st, [_vp, _P(T.RpcStats)]),
    "cheetah_rpc_solve_instance_file": (_st, [_c, _P(T.RpcPlan), _c, _sz]),
    # controller.h
    "cheetah_controller_options_default": (_st, [_P(T.ControllerOptions)]),
    "cheetah_sensors_default": (_st, [_P(T.Sensors)]),
    "cheetah_command_default": (_st, [_P(T.Command)]),
    "cheetah_controller_create_ex": (_st, [_P(T.ControllerOptions), _P(_vp), _c, _sz]),
    "cheetah_controller_destroy": (None, [_vp]),
    "cheetah_controller_last_error": (_c, [_vp]),
    "cheetah_controller_set_command": (_st, [_vp, _P(T.Command)]),
    "cheetah_controller_set_mode": (_st, [_vp, _i]),
    "cheetah_controller_step": (_st, [_vp, _P(T.Sensors), _P(T.JointCommands)]),
    "cheetah_controller_get_status": (_st, [_vp, _P(T.ControllerStatus)]),
    "cheetah_controller_get_adaptation": (_st, [_vp, _P(T.ControllerAdaptation)]),
    "cheetah_controller_get_estimate": (_st, [_vp, _P(T.Estimate)]),
    "cheetah_controller_get_plan": (_st, [_vp, _P(T.RpcPlan)]),
}

# Names a plan-status naming function may have (being added in parallel); looked up at call time.
PLAN_STATUS_NAME_FUNCTIONS = ("cheetah_solve_status_name",)


def _repo_build_lib_dirs():
    dirs = []
    if _build_info is not None and getattr(_build_info, "BUILD_LIB_DIR", None):
        dirs.append(_build_info.BUILD_LIB_DIR)
    # python/cheetahrpc -> python -> repository root
    dirs.append(os.path.join(os.path.dirname(os.path.dirname(_PKG_DIR)), "build", "lib"))
    return dirs


def library_candidates():
    """[(how, path-or-name)] in search order; a path entry is tried only when the file exists."""
    out = []
    env = os.environ.get("CHEETAHRPC_LIB")
    if env:
        out.append(("CHEETAHRPC_LIB", os.path.join(env, SONAME) if os.path.isdir(env) else env))
    for d in _repo_build_lib_dirs():
        out.append(("build folder", os.path.join(d, SONAME)))
    found = ctypes.util.find_library("cheetahrpc")
    if found:
        out.append(("find_library", found))
    out.append(("system loader", SONAME))
    return out


class Library:
    """The loaded library: .path, and fn(name) -> the bound C function (MissingSymbolError if absent)."""

    def __init__(self, cdll, path):
        self.cdll = cdll
        self.path = path
        self._fns = {}

    def has(self, name):
        try:
            getattr(self.cdll, name)
            return True
        except AttributeError:
            return False

    def fn(self, name):
        f = self._fns.get(name)
        if f is not None:
            return f
        try:
            f = getattr(self.cdll, name)
        except AttributeError:
            raise E.MissingSymbolError(
                f"{name} is not in {self.path}: that library was built from sources older than this package "
                f"(rebuild it with `make`, or point CHEETAHRPC_LIB at a newer one)") from None
        restype, argtypes = PROTOTYPES.get(name, (_st, None))
        f.restype = restype
        if argtypes is not None:
            f.argtypes = argtypes
        self._fns[name] = f
        return f


_lock = threading.Lock()
_library = None


def load_library():
    """The library, loaded on first use (LibraryNotFoundError, listing every place tried, if none works)."""
    global _library
    with _lock:
        if _library is not None:
            return _library
        tried = []
        env = os.environ.get("CHEETAHRPC_LIB")
        for how, cand in library_candidates():
            is_path = os.sep in cand
            if is_path and not os.path.exists(cand):
                tried.append(f"{how}: {cand} (no such file)")
                if how == "CHEETAHRPC_LIB":  # an explicit choice that does not exist is an error, not a hint
                    break
                continue
            try:
                cdll = C.CDLL(cand)
            except OSError as e:
                tried.append(f"{how}: {cand} ({e})")
                if how == "CHEETAHRPC_LIB":
                    break
                continue
            path = cand
            if not is_path:  # ask the loader where it found it
                path = _loaded_path(cdll) or cand
            _library = Library(cdll, path)
            return _library
        hint = " (CHEETAHRPC_LIB is set: fix it or unset it)" if env else ""
        raise E.LibraryNotFoundError("cannot load libcheetahrpc" + hint + "; tried: " + "; ".join(tried))


def _loaded_path(cdll):
    try:
        with open("/proc/self/maps") as f:
            for line in f:
                if "libcheetahrpc" in line:
                    return line.split()[-1]
    except OSError:
        pass
    return None


def fn(name):
    return load_library().fn(name)


def data_root():
    """Folder the library's default config paths ("config/...") are relative to, when the current directory
    does not hold them: the source tree of a build/lib library, or PREFIX/share/cheetahrpc of an installed one."""
    lib_dir = os.path.dirname(os.path.realpath(load_library().path))
    for root in (os.path.dirname(os.path.dirname(lib_dir)),  # ROOT/build/lib
                 os.path.join(os.path.dirname(lib_dir), "share", "cheetahrpc")):  # PREFIX/lib
        if os.path.isdir(os.path.join(root, "config")):
            return root
    if _build_info is not None and getattr(_build_info, "SOURCE_ROOT", None):
        return _build_info.SOURCE_ROOT
    return None


def resolve_data_file(path):
    """A relative default such as "config/robots/mini_cheetah.yaml" as is when it exists from the current
    directory, else under data_root(); absolute paths and user-given ones are not touched by callers."""
    if path is None or os.path.isabs(path) or os.path.exists(path):
        return path
    root = data_root()
    if root and os.path.exists(os.path.join(root, path)):
        return os.path.join(root, path)
    return path


# ---- status checking ----
def status_string(status):
    return fn("cheetah_status_string")(status).decode()


def raise_for(status, message):
    """Raises the exception class of a non-OK status with the API's message."""
    name = status_string(status)
    raise E.exception_class(status)(message or name, status, name)


def check(status, handle=None, last_error=None):
    """Raises for a non-OK status; the message is last_error(handle) ("" -> the status name)."""
    if status == E.OK:
        return
    msg = ""
    if handle is not None and last_error is not None:
        raw = fn(last_error)(handle)
        msg = raw.decode(errors="replace") if raw else ""
    raise_for(status, msg)


def check_err(status, buf):
    """Raises for a non-OK status of a constructor; the message is in the caller's err buffer."""
    if status != E.OK:
        raise_for(status, buf.value.decode(errors="replace"))


def err_buffer():
    return C.create_string_buffer(1024)


def encode(s):
    return None if s is None else os.fsencode(s)
