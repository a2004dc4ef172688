"""Run BLAS single-threaded while training: the matrices are small.

The products in a training epoch are at most 201 x 350; OpenBLAS's threads
cost more than they save on them, and on a machine shared with other work
they can slow an epoch down a hundredfold. :func:`single_threaded_blas` sets
every OpenBLAS loaded in the process to one thread and restores the previous
count afterwards (Linux; elsewhere it does nothing).
"""
from __future__ import annotations

import contextlib
import ctypes
import os

_NAMES = (("scipy_openblas_get_num_threads64_", "scipy_openblas_set_num_threads64_"),
          ("scipy_openblas_get_num_threads", "scipy_openblas_set_num_threads"),
          ("openblas_get_num_threads64_", "openblas_set_num_threads64_"),
          ("openblas_get_num_threads", "openblas_set_num_threads"))
_CONTROLS = None


def _controls():
    """(get, set) function pairs of every OpenBLAS mapped into this process."""
    global _CONTROLS
    if _CONTROLS is not None:
        return _CONTROLS
    found = []
    try:
        with open("/proc/self/maps", encoding="utf-8") as fh:
            paths = sorted({line.split()[-1] for line in fh if "openblas" in line.lower()
                            and line.split()[-1].startswith("/")})
    except OSError:
        paths = []
    for path in paths:
        if not os.path.isfile(path):
            continue
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for get_name, set_name in _NAMES:
            get = getattr(lib, get_name, None)
            put = getattr(lib, set_name, None)
            if get is not None and put is not None:
                get.restype = ctypes.c_int
                put.argtypes = [ctypes.c_int]
                found.append((get, put))
                break
    _CONTROLS = found
    return found


@contextlib.contextmanager
def single_threaded_blas():
    """Context manager: OpenBLAS on one thread inside, as before outside."""
    controls = _controls()
    before = [get() for get, _ in controls]
    try:
        for _, put in controls:
            put(1)
        yield
    finally:
        for (_, put), n in zip(controls, before):
            put(max(int(n), 1))
