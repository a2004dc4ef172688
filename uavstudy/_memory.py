"""Refuse, before any allocation, a request that cannot fit in memory.

The estimate of what a request needs is the caller's (a lower bound from the
sizes of its arrays); the memory available is the kernel's ``MemAvailable``
(``/proc/meminfo``), where the system has one. Elsewhere nothing is refused.
"""
from __future__ import annotations

from ._checks import InputError

__all__ = ["available_memory", "format_bytes", "require_memory"]

MEMINFO = "/proc/meminfo"


def available_memory(meminfo: str = MEMINFO) -> int | None:
    """Bytes of memory available to a new process (``MemAvailable``), or None where unknown."""
    try:
        with open(meminfo, encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    parts = line.split()
                    scale = 1024 if len(parts) > 2 and parts[2].lower() == "kb" else 1
                    return int(parts[1]) * scale
    except (OSError, ValueError, IndexError):
        return None
    return None


def format_bytes(n: float) -> str:
    """``n`` bytes in a readable unit (B, KB, MB, GB, TB; powers of 1024).

    Examples
    --------
    >>> format_bytes(512), format_bytes(3 * 1024 ** 3)
    ('512 B', '3.0 GB')
    """
    for unit in ("B", "KB", "MB", "GB", "TB"):
        if n < 1024 or unit == "TB":
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1024
    raise AssertionError("unreachable")  # pragma: no cover


def require_memory(n_bytes: int, what: str, hint: str = "") -> None:
    """Raise a one-line :class:`InputError` when ``n_bytes`` exceed the memory available.

    Parameters
    ----------
    n_bytes : int
        Estimated bytes the request needs.
    what : str
        The request, for the message (e.g. ``"generate_swarm: 100000000 UAVs x 201 samples"``).
    hint : str, optional
        What to do instead, appended to the message.
    """
    available = available_memory()
    if available is None or n_bytes <= available:
        return
    tail = f"; {hint}" if hint else ""
    raise InputError(f"{what} needs about {format_bytes(n_bytes)} of memory, but "
                     f"{format_bytes(available)} is available (MemAvailable){tail}")
