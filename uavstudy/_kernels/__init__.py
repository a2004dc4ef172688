"""The geometry kernels that collision detection and the take-off share (private).

Below both :mod:`uavstudy.icdab` (detection in either time model) and
:mod:`uavstudy.takeoff` (the forbidden shifts, the flight check): the uniform grid
of the broad phases and the squared distance summed in one order
(:mod:`.grid`), the closed-form closest approach of straight flight between samples
and continuous-time detection on it (:mod:`.continuous`), and their compiled
narrow phase (:mod:`.cells`). Nothing here knows a swarm, a batch or a schedule.
"""
