"""Run BLAS single-threaded while training: the matrices are small.

The products in a training epoch are at most 201 x 350; BLAS threads cost
more than they save on them, and on a machine shared with other work they
can slow an epoch down a hundredfold. :func:`single_threaded_blas` limits
every BLAS loaded in the process to one thread (with ``threadpoolctl``) and
restores the previous counts afterwards.
"""
from __future__ import annotations

import contextlib
from functools import lru_cache
from typing import Any, Iterator


@lru_cache(maxsize=1)
def _controller() -> Any:
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


@contextlib.contextmanager
def single_threaded_blas() -> Iterator[None]:
    """Context manager: BLAS on one thread inside, as before outside."""
    with _controller().limit(limits=1, user_api="blas"):
        yield
