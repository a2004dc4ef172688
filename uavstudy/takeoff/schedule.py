"""The take-off schedule: one launch time and one planned path per UAV, and its three files.

Beyond the paper: the study's own take-off. Every planner of the study
returns a :class:`TakeoffSchedule`. UAV ``i`` launches at ``launch_s[i]``
and flies ``positions[i]`` on its own flight clock ``times``
(shared by all UAVs, starting at 0), straight between samples, for
``flight_s[i]`` seconds: it is in the air over
``[launch_s[i], launch_s[i] + flight_s[i]]``. Under the ``"absent"`` ground
rule (the default) it takes part in conflicts only then; under
``"present"`` or ``"occupied"`` (``settings["ground"]``, :mod:`.ground`) it is
an obstacle on its pad before and on its destination after. After its flight
its samples hold its landing point. The flight clock is any strictly
increasing clock from 0, shared by all UAVs: the data's samples, or a finer
or non-uniform one (the climb-first paths, :mod:`.climb`), stated in
``paths.npz``.

On disk, in a folder of its own (:meth:`TakeoffSchedule.save`,
:func:`read_schedule`):

* ``launch.json``: ``launch_s`` and ``flight_s`` (one number per UAV, in UAV
  order), the ground rule (with ``occupied_height_m`` where grounded UAVs
  count), threshold, collision radius, margin, launch tolerance, time model
  and planner;
* ``paths.npz``: the planned paths and their flight clock, in the project's
  trajectory format (:func:`uavstudy.data.load_trajectories` reads it);
* ``summary.json``: the makespans, the lower bound, the closest approach,
  the pairs below the threshold, the planner's settings and its timings.

Anyone can check a schedule from ``launch.json`` and ``paths.npz`` alone.
"""
from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._checks import InputError, existing_file, finite_array, real
from .._display import SummaryDisplay
from .._io import atomic_path, json_default

__all__ = [
    "LAUNCH_FILE",
    "PATHS_FILE",
    "SUMMARY_FILE",
    "TakeoffSchedule",
    "read_schedule",
]

LAUNCH_FILE = "launch.json"
PATHS_FILE = "paths.npz"
SUMMARY_FILE = "summary.json"
FLOWN_FILE = "flown.npz"

#: Settings every schedule carries (metres, seconds), with their defaults.
CORE_SETTINGS = {"collision_radius_m": 0.5, "margin_m": 0.0, "launch_tolerance_s": 0.0}


@dataclass(frozen=True, eq=False, repr=False)
class TakeoffSchedule(SummaryDisplay):
    """A launch time and a planned path per UAV (the format every planner shares).

    Attributes
    ----------
    launch_s : numpy.ndarray, shape (n,)
        Each UAV's launch time, seconds (the first launch is 0).
    positions : numpy.ndarray, shape (n, m, 3)
        Each UAV's planned path on its own flight clock, metres.
    times : numpy.ndarray, shape (m,)
        That flight clock, shared by all UAVs: strictly increasing, from 0.
    flight_s : numpy.ndarray, shape (n,)
        Each UAV's flight duration, seconds, in ``(0, times[-1]]``; after it
        the UAV's samples hold its landing point and do not count.
    planner : str
    settings : dict
        The planner's parameters (JSON-able): ``collision_radius_m``,
        ``margin_m`` and ``launch_tolerance_s`` at least (defaults 0.5, 0, 0).
    """

    launch_s: np.ndarray
    positions: np.ndarray
    times: np.ndarray
    flight_s: np.ndarray
    planner: str
    settings: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        pos = finite_array(self.positions, "positions", shape=(None, None, 3))
        n, m, _ = pos.shape
        if m < 2:
            raise InputError(f"positions must hold at least 2 samples per UAV, got {m}")
        times = finite_array(self.times, "times", shape=(m,))
        if times[0] != 0.0 or np.any(np.diff(times) <= 0):
            raise InputError("times must be the flight clock: strictly increasing from 0")
        launch = finite_array(self.launch_s, "launch_s", shape=(n,))
        flight = finite_array(self.flight_s, "flight_s", shape=(n,))
        if np.any(flight <= 0) or np.any(flight > times[-1]):
            bad = int(np.flatnonzero((flight <= 0) | (flight > times[-1]))[0])
            raise InputError(f"flight_s must lie in (0, {times[-1]:g}] s (the flight clock); "
                             f"UAV {bad} has {flight[bad]:g}")
        if not isinstance(self.planner, str) or not self.planner:
            raise InputError("planner must be a non-empty name")
        try:
            settings = json.loads(json.dumps({**CORE_SETTINGS, **dict(self.settings)}))
        except (TypeError, ValueError) as exc:
            raise InputError(f"settings must be JSON-able: {exc}") from None
        real(settings["collision_radius_m"], "collision_radius_m", minimum=0.0,
             strict_minimum=True)
        real(settings["margin_m"], "margin_m", minimum=0.0)
        real(settings["launch_tolerance_s"], "launch_tolerance_s", minimum=0.0)
        if "ground" in settings:
            from .ground import ground_rule

            ground_rule(settings["ground"], settings.get("occupied_height_m"))
        for name, arr in (("positions", pos), ("times", times), ("launch_s", launch),
                          ("flight_s", flight)):
            arr = np.array(arr, dtype=float, order="C")
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "settings", settings)

    # --- derived ---------------------------------------------------------------
    @property
    def n_uavs(self) -> int:
        """Number of UAVs."""
        return int(self.launch_s.size)

    @property
    def takeoff_makespan_s(self) -> float:
        """Last launch minus first launch, seconds."""
        return float(self.launch_s.max() - self.launch_s.min())

    @property
    def mission_makespan_s(self) -> float:
        """Last landing minus first launch, seconds."""
        return float((self.launch_s + self.flight_s).max() - self.launch_s.min())

    @property
    def threshold_m(self) -> float:
        """The distance to keep: ``2R + margin``, metres."""
        return 2.0 * self.settings["collision_radius_m"] + self.settings["margin_m"]

    @property
    def launch_tolerance_s(self) -> float:
        """Seconds by which every launch may err and the schedule stays safe (as planned)."""
        return float(self.settings["launch_tolerance_s"])

    def with_launches(self, launch_s, **settings) -> "TakeoffSchedule":
        """The same paths launched at other times (for example with launch errors)."""
        return TakeoffSchedule(launch_s, self.positions, self.times, self.flight_s, self.planner,
                               {**self.settings, **settings})

    def positions_at(self, t: float) -> np.ndarray:
        """Every UAV's position at time ``t`` of the schedule (NaN when it is not in the air)."""
        tau = float(t) - self.launch_s
        out = np.full((self.n_uavs, 3), np.nan)
        air = (tau >= 0) & (tau <= self.flight_s)
        for c in range(3):
            out[air, c] = [np.interp(tau[i], self.times, self.positions[i, :, c])
                           for i in np.flatnonzero(air)]
        return out

    def _display_items(self) -> list:
        return [("planner", self.planner), ("n_uavs", self.n_uavs),
                ("takeoff_makespan_s", self.takeoff_makespan_s),
                ("mission_makespan_s", self.mission_makespan_s),
                ("threshold_m", self.threshold_m), ("launch_tolerance_s", self.launch_tolerance_s)]

    # --- files -----------------------------------------------------------------
    @property
    def ground(self) -> str:
        """The ground rule (:mod:`.ground`), ``"absent"`` unless the settings say otherwise."""
        return str(self.settings.get("ground", "absent"))

    def launch_record(self) -> dict:
        """The content of ``launch.json``."""
        extra = ({"occupied_height_m": self.settings.get("occupied_height_m")}
                 if self.ground != "absent" else {})
        return {"launch_s": self.launch_s.tolist(), "flight_s": self.flight_s.tolist(),
                "ground": self.ground, **extra, "threshold_m": self.threshold_m,
                "collision_radius_m": self.settings["collision_radius_m"],
                "margin_m": self.settings["margin_m"],
                "launch_tolerance_s": self.settings["launch_tolerance_s"],
                "time_model": "linear", "planner": self.planner}

    def time_grid(self) -> str:
        """The flight clock in words: its steps (a stated time grid for ``paths.npz``).

        Examples
        --------
        >>> p = np.zeros((1, 4, 3)); p[0, :, 2] = [0.0, 0.1, 0.2, 1.2]
        >>> TakeoffSchedule([0.0], p, [0.0, 0.1, 0.2, 1.2], [1.2], "example").time_grid()
        'non-uniform: steps of 0.1 and 1 s, straight flight between samples'
        """
        steps = np.unique(np.round(np.diff(self.times), 9))
        if steps.size == 1:
            return f"uniform: every {steps[0]:g} s, straight flight between samples"
        names = [f"{x:g}" for x in steps.tolist()]
        return (f"non-uniform: steps of {', '.join(names[:-1])} and {names[-1]} s, straight "
                f"flight between samples")

    def trajectories(self, source=None):
        """The planned paths as a :class:`uavstudy.data.TrajectorySet` on the flight clock.

        With ``source`` (the set the paths were planned from, on the same
        clock and with unchanged paths) its waypoints and metadata are kept;
        otherwise the waypoints are the first and last samples.
        """
        from ..data import TrajectorySet

        meta = {"generator": "takeoff schedule", "planner": self.planner,
                "clock": "each UAV's own flight clock; launch times in launch.json",
                "time_grid": self.time_grid(), "waypoints_known": False}
        if source is not None and source.waypoints.shape[0] == self.n_uavs and \
                np.array_equal(source.positions, self.positions):
            meta = {**source.metadata, "planner": self.planner, "clock": meta["clock"],
                    "time_grid": meta["time_grid"]}
            return TrajectorySet(self.positions, self.times, source.waypoints,
                                 source.time_points, meta)
        ends = [0, self.times.size - 1]
        return TrajectorySet(self.positions, self.times, self.positions[:, ends],
                             self.times[ends], meta)

    def save(self, out_dir, summary: dict | None = None, *, force: bool = False,
             source=None, flown=None) -> list:
        """Write ``launch.json``, ``paths.npz`` and (given) ``summary.json`` into ``out_dir``.

        Parameters
        ----------
        out_dir : str or Path
            A new folder (its parent must exist). An existing one is refused
            unless ``force``, and then its files are replaced.
        summary : dict, optional
            The record for ``summary.json`` (see :func:`.planners.summarize`).
        force : bool
        source : TrajectorySet, optional
            The set the paths come from (see :meth:`trajectories`).
        flown : numpy.ndarray or callable, optional
            Positions as flown, the shape of :attr:`positions`, written to
            ``flown.npz`` on the same flight clock; or a writer ``flown(path)``
            of that file (a kept draw, ``uavstudy.takeoff.acceptance.write_draw``).

        Returns
        -------
        list of Path
            The files written. Every file goes to a temporary name and is
            renamed only when all of them are written.
        """
        folder = Path(out_dir)
        if folder.exists() and not force:
            raise InputError(f"output folder {str(folder)!r} exists; give a new folder or "
                             f"--force to replace its files")
        if folder.exists() and not folder.is_dir():
            raise InputError(f"output folder {str(folder)!r} is not a folder")
        parent = folder.parent if str(folder.parent) else Path(".")
        if not parent.is_dir():
            raise InputError(f"the parent of output folder {str(folder)!r} does not exist")
        files = {LAUNCH_FILE: lambda p: p.write_text(
                     json.dumps(self.launch_record(), indent=1) + "\n", encoding="utf-8"),
                 PATHS_FILE: lambda p: self.trajectories(source).save(p, format="npz")}
        if summary is not None:
            text = json.dumps(summary, indent=1, default=json_default) + "\n"
            files[SUMMARY_FILE] = lambda p: p.write_text(text, encoding="utf-8")
        if callable(flown):
            files[FLOWN_FILE] = flown
        elif flown is not None:
            files[FLOWN_FILE] = lambda p: self.with_positions(flown).trajectories().save(
                p, format="npz")
        if folder.exists():  # --force: each file renamed into place once all are written
            return _write_all(folder, files)
        tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", dir=parent))
        try:
            _write_all(tmp, files)
            os.chmod(tmp, 0o777 & ~_umask())
            os.rename(tmp, folder)  # the new folder appears whole, or not at all
        except BaseException:
            for p in tmp.glob("*"):
                p.unlink()
            tmp.rmdir()
            raise
        return [folder / name for name in files]

    def with_positions(self, positions) -> "TakeoffSchedule":
        """The same launches and flights with other positions (e.g. as flown)."""
        return TakeoffSchedule(self.launch_s, positions, self.times, self.flight_s,
                               self.planner, self.settings)


def _write_all(folder: Path, files: dict) -> list:
    import contextlib

    with contextlib.ExitStack() as stack:
        for name, write in files.items():
            write(stack.enter_context(atomic_path(folder / name)))
    return [folder / name for name in files]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def read_schedule(folder) -> TakeoffSchedule:
    """Read a schedule from its ``launch.json`` and ``paths.npz``.

    Raises
    ------
    InputError
        A file is missing or malformed, or the two files disagree (one line).
    """
    from ..data import load_trajectories

    folder = Path(folder)
    launch_path = existing_file(folder / LAUNCH_FILE, "launch file")
    try:
        record = json.loads(launch_path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot read {str(launch_path)!r}: {exc}") from None
    missing = [k for k in ("launch_s", "flight_s", "planner") if k not in record]
    if not isinstance(record, dict) or missing:
        raise InputError(f"{str(launch_path)!r} is not a launch file (missing "
                         f"{', '.join(missing) or 'its fields'})")
    from .ground import GROUND_RULES

    if record.get("ground", "absent") not in GROUND_RULES or \
            record.get("time_model", "linear") != "linear":
        raise InputError(f"{str(launch_path)!r}: only the ground rules "
                         f"{', '.join(GROUND_RULES)} and the 'linear' time model are defined "
                         f"for a take-off schedule")
    paths = load_trajectories(existing_file(folder / PATHS_FILE, "paths file"))
    n = paths.n_uavs
    for key in ("launch_s", "flight_s"):
        if len(record[key]) != n:
            raise InputError(f"{key} in {str(launch_path)!r} has {len(record[key])} values, "
                             f"but {PATHS_FILE} holds {n} UAVs")
    settings = {k: record[k] for k in CORE_SETTINGS if k in record}
    if record.get("ground", "absent") != "absent":
        settings.update(ground=record["ground"],
                        occupied_height_m=record.get("occupied_height_m"))
    schedule = TakeoffSchedule(record["launch_s"], paths.positions, paths.times,
                               record["flight_s"], record["planner"], settings)
    thr = record.get("threshold_m")
    if thr is not None and abs(float(thr) - schedule.threshold_m) > 1e-12 * max(1.0, thr):
        raise InputError(f"threshold_m {thr:g} in {str(launch_path)!r} is not 2R + margin "
                         f"= {schedule.threshold_m:g}")
    return schedule
