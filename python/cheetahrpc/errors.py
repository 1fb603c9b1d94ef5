"""Exceptions: one class per cheetah_status (lib/include/cheetahrpc/common.h), all under CheetahError.

Every exception raised for a failed C call carries the status code (.status), its name (.status_name) and
the API's own one-line message (the handle's *_last_error or the constructor's err buffer) as str(e)."""

OK = 0
ERR_NULL_ARGUMENT = 1
ERR_INVALID_ARGUMENT = 2
ERR_NOT_FINITE = 3
ERR_FILE = 4
ERR_PARSE = 5
ERR_SOLVER = 6
ERR_TIMEOUT = 7
ERR_NOT_READY = 8
ERR_BUSY = 9
ERR_INTERNAL = 10


class CheetahError(Exception):
    """Base class; .status is the cheetah_status (None for errors of the package itself)."""

    def __init__(self, message, status=None, status_name=None):
        super().__init__(message)
        self.message = message
        self.status = status
        self.status_name = status_name


class LibraryNotFoundError(CheetahError):
    """libcheetahrpc.so could not be located or loaded (the message lists where it was looked for)."""


class MissingSymbolError(CheetahError, AttributeError):
    """The loaded library has no such C function (built from an older source tree)."""


class NullArgumentError(CheetahError):
    pass


class InvalidArgumentError(CheetahError, ValueError):
    pass


class NotFiniteError(InvalidArgumentError):
    pass


class FileError(CheetahError, OSError):
    pass


class ParseError(CheetahError, ValueError):
    pass


class SolverError(CheetahError):
    """The optimizer did not succeed; .plan holds the plan that was still written (when there is one)."""
    plan = None


class SolverTimeoutError(CheetahError, TimeoutError):
    pass


class NotReadyError(CheetahError):
    pass


class BusyError(CheetahError):
    pass


class InternalError(CheetahError):
    pass


_BY_STATUS = {
    ERR_NULL_ARGUMENT: NullArgumentError, ERR_INVALID_ARGUMENT: InvalidArgumentError, ERR_NOT_FINITE: NotFiniteError,
    ERR_FILE: FileError, ERR_PARSE: ParseError, ERR_SOLVER: SolverError, ERR_TIMEOUT: SolverTimeoutError,
    ERR_NOT_READY: NotReadyError, ERR_BUSY: BusyError, ERR_INTERNAL: InternalError,
}


def exception_class(status):
    """The exception class of a cheetah_status (CheetahError for an unknown one)."""
    return _BY_STATUS.get(status, CheetahError)
