"""cheetahrpc: Python bindings (ctypes, numpy) of libcheetahrpc.so's C API (docs/api.md, docs/python.md).

Importing loads nothing; the library is located and opened on the first call (see cheetahrpc._lib for the
search order: CHEETAHRPC_LIB, the source tree's build/lib, the system loader)."""
from . import errors
from .controller import Controller, JointCommands
from .errors import (BusyError, CheetahError, FileError, InternalError, InvalidArgumentError, LibraryNotFoundError,
                     MissingSymbolError, NotFiniteError, NotReadyError, NullArgumentError, ParseError, SolverError,
                     SolverTimeoutError)
from .estimation import Estimator, default_estimator_params
from .gait import GaitScheduler, gait_index, gait_table
from .legctl import LegController, swing_sample
from .model import Model
from .rpc import Plan, Rpc, load_instance, make_input, plan_status_name, solve_instance_file

__version__ = "0.1.0"


def library_version():
    """The loaded library's version string ("MAJOR.MINOR.PATCH")."""
    from . import _lib
    return _lib.fn("cheetah_version")().decode()


def library_path():
    """The file the library was loaded from."""
    from . import _lib
    return _lib.load_library().path


__all__ = ["BusyError", "CheetahError", "Controller", "Estimator", "FileError", "GaitScheduler", "InternalError",
           "InvalidArgumentError", "JointCommands", "LegController", "LibraryNotFoundError", "MissingSymbolError",
           "Model", "NotFiniteError", "NotReadyError", "NullArgumentError", "ParseError", "Plan", "Rpc",
           "SolverError", "SolverTimeoutError", "default_estimator_params", "errors", "gait_index", "gait_table",
           "library_path", "library_version", "load_instance", "make_input", "plan_status_name",
           "solve_instance_file", "swing_sample"]
