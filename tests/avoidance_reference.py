"""The avoidance loop of the Methods page written out plainly: the tests' reference.

Every check is a full pairwise scan in plain Python, so it shares nothing with
the package's fast checkers. The manoeuvre itself is given by the caller
(``move``), so that the same loop checks the paper's triangle, the authors'
alignment and any user strategy.
"""
import numpy as np


def first_hit(pos, u, listed, thr2):
    """UAV ``u``'s lowest-indexed partner not on the list, at their earliest colliding sample."""
    n, s, _ = pos.shape
    for v in range(n):
        if v == u or listed[v]:
            continue
        for w in range(s):
            d = pos[u, w] - pos[v, w]
            if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < thr2:
                return v, w
    return None


def reference_avoidance(pos, radius, limit, move, budget=None):
    """Modified (``limit``) or standard (``limit=None``, up to ``budget``) avoidance.

    ``move(pos, mover, other, w)`` changes ``pos`` in place for one manoeuvre.

    Returns
    -------
    (positions, counts, batching_list, log, converged)
    """
    pos = np.array(pos, dtype=float)
    n = pos.shape[0]
    thr2 = (2 * radius) ** 2
    counts, listed, blist, log = [0] * n, [False] * n, [], []
    while True:
        changed = False
        for i in range(n):
            stack = [i]
            while stack:
                u = stack[-1]
                hit = None if listed[u] else first_hit(pos, u, listed, thr2)
                if hit is None:
                    stack.pop()
                    continue
                v, w = hit
                changed = True
                if limit is None or counts[u] < limit:
                    mover, other = u, v
                elif counts[v] < limit:
                    mover, other = v, u
                    stack.append(v)
                else:
                    listed[u] = listed[v] = True
                    blist += [u, v]
                    continue
                move(pos, mover, other, w)
                counts[mover] += 1
                log.append((mover, other, w))
                if budget is not None and len(log) >= budget:
                    return pos, counts, blist, log, False
        if not changed:
            return pos, counts, blist, log, True
