"""Shared plumbing: handle lifetime, numpy <-> ctypes conversion, struct <-> dict."""
import ctypes as C

import numpy as np

from . import _lib


def vec(x, n, name):
    """A C double[n] from anything numpy turns into n floats (ValueError naming the argument otherwise)."""
    a = np.asarray(x, dtype=np.float64).reshape(-1)
    if a.size != n:
        raise ValueError(f"{name} must have {n} elements, got {a.size}")
    return (C.c_double * n)(*a.tolist())


def out(n):
    return (C.c_double * n)()


def arr(c_array, shape=None):
    """A numpy copy of a ctypes array (nested arrays keep their shape)."""
    a = np.ctypeslib.as_array(c_array).copy()
    if a.dtype != np.float64 and a.dtype.kind == "f":
        a = a.astype(np.float64)
    return a if shape is None else a.reshape(shape)


def struct_to_dict(s):
    """Every field of a ctypes struct: numbers as Python numbers, arrays as numpy arrays, strings as str."""
    d = {}
    for name, ctype in s._fields_:
        v = getattr(s, name)
        if isinstance(v, C.Array):
            if getattr(ctype, "_type_", None) is C.c_char:
                v = v.value.decode(errors="replace") if isinstance(v.value, bytes) else v
            else:
                v = arr(v)
        elif isinstance(v, bytes):
            v = v.decode(errors="replace")
        elif isinstance(v, C.Structure):
            v = struct_to_dict(v)
        d[name.rstrip("_")] = v
    return d


def heuristics_spec(heuristics):
    """The C API's `heuristics` option from Python: None (the heuristics file's own list), a string as the C API
    takes it ("none", "all", "NAME[,NAME...]"), or a list of names ([] = "none").  The library parses it."""
    if heuristics is None or isinstance(heuristics, str):
        return heuristics
    names = list(heuristics)
    return ",".join(str(n) for n in names) if names else "none"


def fill_struct(s, values, what):
    """Sets fields of a ctypes struct from a dict (arrays from anything array-like of the right size)."""
    types = dict(s._fields_)
    for key, v in values.items():
        name = key if key in types else key + "_"
        if name not in types:
            raise TypeError(f"{what} has no field '{key}' (fields: {', '.join(n.rstrip('_') for n, _ in s._fields_)})")
        ctype = types[name]
        if issubclass(ctype, C.Array):
            target = getattr(s, name)
            flat = np.ctypeslib.as_array(target).reshape(-1)
            a = np.asarray(v, dtype=flat.dtype).reshape(-1)
            if a.size > flat.size:
                raise ValueError(f"{what}.{key}: at most {flat.size} elements, got {a.size}")
            flat[: a.size] = a
        elif ctype is C.c_char_p:
            setattr(s, name, _lib.encode(v))
        elif ctype in (C.c_double,):
            setattr(s, name, float(v))
        else:
            setattr(s, name, int(v))
    return s


class Handle:
    """An owned C handle: close() (or the with-block's end, or garbage collection) destroys it once."""
    _destroy = None      # C function name
    _last_error = None   # C function name

    def __init__(self):
        self._ptr = C.c_void_p()

    @property
    def _h(self):
        if not self._ptr:
            raise ValueError(f"{type(self).__name__} is closed")
        return self._ptr

    def _check(self, status):
        _lib.check(status, self._ptr, self._last_error)

    def _call(self, name, *args):
        self._check(_lib.fn(name)(self._h, *args))

    @property
    def closed(self):
        return not self._ptr

    def close(self):
        if self._ptr:
            p, self._ptr = self._ptr, C.c_void_p()
            _lib.fn(self._destroy)(p)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:  # interpreter shutdown: the library may be gone
            pass
