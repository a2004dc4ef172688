"""Another machine, emulated: every trajectory set is changed by 1e-12 relative as it is made.

Another processor or BLAS kernel rounds the last digits of the study's sums
differently: the generated positions differ by about 1e-11 m, and everything
computed from them follows. This module, loaded at the start of a notebook's
kernel (an IPython startup file that ``tests/test_another_machine.py`` writes),
multiplies the positions of every :class:`TrajectorySet` the package makes or
reads by ``1 + 1e-12 s``, with ``s`` a random sign per value (seeded, so that a
failure can be replayed), a few times what a real change of processor does.
The waypoints stay: they are drawn by numpy's generator, the same bits on any
machine, and so are the sample times. A chapter whose printed numbers survive
it does not print the last digit.
"""
import json

import numpy as np

#: The relative size of the change (the issue's "another machine": 1e-12).
RELATIVE = 1e-12


def install(seed: int = 0, log: str | None = None) -> None:
    """Patch :class:`uavstudy.data.TrajectorySet` so that each new set is changed."""
    from uavstudy.data import trajectory_set

    cls = trajectory_set.TrajectorySet
    original = cls.__post_init__
    rng = np.random.default_rng(seed)
    count = {"sets": 0}

    def changed(a):
        a = np.asarray(a, dtype=float)
        return a * (1.0 + RELATIVE * rng.choice((-1.0, 1.0), size=a.shape))

    def post_init(self):
        object.__setattr__(self, "positions", changed(self.positions))
        original(self)
        count["sets"] += 1
        if log:
            with open(log, "w") as fh:
                json.dump(count, fh)

    cls.__post_init__ = post_init

