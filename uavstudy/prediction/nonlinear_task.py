"""A prediction task that is not linear: the flight squeezed into T seconds (chapter 10).

Beyond the paper. Chapter 1's ``minjerk`` data are an exact linear function
of their waypoints, and its ``flight`` data at the paper's 200 s are linear up
to the gusts and the sensor noise, so no network can beat a least-squares
map on them (chapters 2 and 3). This task keeps chapter 1's closed-loop
``flight`` generator and its waypoints, and flies each route in ``T``
seconds instead of 200 (waypoint times 0, T/2 and T, still 201 samples), so
that the speed and tilt limits bind on the long routes:

* **inputs**: the five free waypoint numbers of a UAV (:data:`FREE_INPUTS`:
  start x, y, destination x, y and the intermediate altitude; the
  intermediate x, y are the mean of start and destination, and both ends
  are at z = 0);
* **outputs**: its 201 flown x positions;
* **splits**: one ``dividerand`` 70 / 15 / 15 division per training seed,
  from the seed's division stream, as chapter 2 divides
  (``seed_streams(seed)[0]``);
* **repeated flights**: the same waypoints flown again with other gust and
  sensor-noise draws; their variance is the **noise floor**, the test MSE of
  the best possible predictor of one flight from its waypoints.

:func:`make_nonlinear_task` builds the task, :class:`NonlinearTask` holds it
and writes and reads ``data/nonlinear_task.npz`` (exactly the arrays of
:data:`TASK_ARRAYS`), and :func:`check_duration` refuses a duration that the
generator cannot sample or at which every path is saturated.
"""
from __future__ import annotations

import io
import json
import math
import os
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .._checks import InputError, existing_file, positive_int, real, seed_list
from .._io import atomic_path, write_target
from .network import dividerand
from .training import RATIOS, seed_streams

__all__ = [
    "FREE_INPUTS",
    "N_SAMPLES",
    "TASK_ARRAYS",
    "TASK_FILE",
    "NonlinearTask",
    "axis_inputs",
    "check_duration",
    "free_inputs",
    "load_nonlinear_task",
    "make_nonlinear_task",
    "noise_floor",
    "saturated_share",
    "task_split",
    "write_nonlinear_task",
]

#: The five free waypoint numbers of a UAV, in the order of the task's ``inputs`` columns.
FREE_INPUTS = ("start_x", "start_y", "destination_x", "destination_y", "intermediate_z")
#: The arrays of ``nonlinear_task.npz``, exactly these.
TASK_ARRAYS = ("inputs", "outputs", "train_index", "val_index", "test_index", "seeds",
               "duration_s", "repeat_outputs", "noise_floor_m2")
#: Samples per path, as the paper's 201.
N_SAMPLES = 201
#: The task's file name in ``data/``.
TASK_FILE = "nonlinear_task.npz"


# --- inputs ---------------------------------------------------------------------------------
def free_inputs(waypoints: Any) -> np.ndarray:
    """The five free waypoint numbers of every UAV, shape (n_uavs, 5) (:data:`FREE_INPUTS`).

    Examples
    --------
    >>> wp = np.array([[[10.0, 20.0, 0.0], [105.0, 120.0, 35.0], [200.0, 220.0, 0.0]]])
    >>> free_inputs(wp).tolist()
    [[10.0, 20.0, 200.0, 220.0, 35.0]]
    """
    wp = np.asarray(waypoints, dtype=float)
    if wp.ndim != 3 or wp.shape[1:] != (3, 3):
        raise InputError(f"waypoints must have shape (n_uavs, 3, 3), got {wp.shape}")
    return np.column_stack([wp[:, 0, 0], wp[:, 0, 1], wp[:, 2, 0], wp[:, 2, 1], wp[:, 1, 2]])


def axis_inputs(inputs: Any) -> np.ndarray:
    """The x axis's own three waypoint values from the five free inputs: the paper's per-axis inputs.

    Start x, intermediate x (the mean of start and destination, as the
    authors draw it) and destination x, shape (n_uavs, 3): what chapter 2's
    x network sees (``inputs="axis"``).

    Examples
    --------
    >>> axis_inputs([[10.0, 20.0, 200.0, 220.0, 35.0]]).tolist()
    [[10.0, 105.0, 200.0]]
    """
    x = np.atleast_2d(np.asarray(inputs, dtype=float))
    if x.ndim != 2 or x.shape[1] != len(FREE_INPUTS):
        raise InputError(f"inputs must have shape (n_uavs, {len(FREE_INPUTS)}), got {x.shape}")
    return np.column_stack([x[:, 0], 0.5 * (x[:, 0] + x[:, 2]), x[:, 2]])


# --- the duration ---------------------------------------------------------------------------
def saturated_share(waypoints: Any, duration_s: float, max_horizontal_speed: float = 5.0,
                    max_vertical_speed: float = 2.0) -> float:
    """The share of paths that the speed limits keep from all their targets in ``duration_s``.

    A path is saturated when its route is longer than the horizontal limit
    allows in ``T`` (start to destination farther than
    ``max_horizontal_speed * T``) **and** its climb higher than the vertical
    limit allows in ``T / 2`` (intermediate altitude above
    ``max_vertical_speed * T / 2``): no flight within the limits then
    reaches its destination or its altitude in time, and the path is set by
    the limits instead of the waypoints' times. Computed from the waypoints,
    before any flight.

    Examples
    --------
    >>> wp = np.array([[[10.0, 10.0, 0.0], [130.0, 130.0, 35.0], [250.0, 250.0, 0.0]]])
    >>> saturated_share(wp, 200.0), saturated_share(wp, 20.0)
    (0.0, 1.0)
    """
    wp = np.asarray(waypoints, dtype=float)
    route = np.hypot(wp[:, 2, 0] - wp[:, 0, 0], wp[:, 2, 1] - wp[:, 0, 1])
    climb = wp[:, 1, 2] - wp[:, 0, 2]
    saturated = ((route > max_horizontal_speed * duration_s)
                 & (climb > max_vertical_speed * duration_s / 2.0))
    return float(np.mean(saturated))


def check_duration(duration_s: Any, waypoints: Any = None, time_step: float = 0.02,
                   max_horizontal_speed: float = 5.0, max_vertical_speed: float = 2.0) -> float:
    """The flight duration ``T`` (s), checked: sampled exactly, and not every path saturated.

    The 200 intervals between the 201 samples must each be a whole number
    of integration steps (with the default 0.02 s step: ``T`` a multiple of
    4 s); with ``waypoints``, a duration at which every path is saturated
    (:func:`saturated_share`) is refused too.

    Raises
    ------
    InputError
        One line naming the problem and the valid values.

    Examples
    --------
    >>> check_duration(120)
    120.0
    >>> check_duration(42)
    Traceback (most recent call last):
    ...
    uavstudy._checks.InputError: duration_s must be a multiple of 4 s (each of the 200 sample \
intervals a whole number of 0.02 s steps), got 42
    """
    T = real(duration_s, "duration_s", minimum=0.0, strict_minimum=True)
    intervals = N_SAMPLES - 1
    steps = T / intervals / time_step
    if abs(steps - round(steps)) > 1e-9 * max(1.0, steps) or round(steps) < 1:
        raise InputError(f"duration_s must be a multiple of {intervals * time_step:g} s (each "
                         f"of the {intervals} sample intervals a whole number of "
                         f"{time_step:g} s steps), got {T:g}")
    if waypoints is not None:
        share = saturated_share(waypoints, T, max_horizontal_speed, max_vertical_speed)
        if share >= 1.0:
            wp = np.asarray(waypoints, dtype=float)
            route = np.hypot(wp[:, 2, 0] - wp[:, 0, 0], wp[:, 2, 1] - wp[:, 0, 1]).min()
            climb = (wp[:, 1, 2] - wp[:, 0, 2]).min()
            need = min(route / max_horizontal_speed, 2.0 * climb / max_vertical_speed)
            unit = intervals * time_step
            least = unit * math.floor(need / unit + 1.0)
            raise InputError(f"duration_s = {T:g} s is too short for the speed limits: every "
                             f"path is saturated (no route of {wp.shape[0]} is within "
                             f"{max_horizontal_speed:g} m/s x {T:g} s, nor any climb within "
                             f"{max_vertical_speed:g} m/s x {T / 2:g} s); give at least "
                             f"{least:g} s")
    return T


# --- splits and the noise floor ---------------------------------------------------------------
def task_split(n_uavs: int, seed: int, ratios: Sequence[float] = RATIOS) -> tuple:
    """The (train, val, test) UAVs of one training seed: ``dividerand`` from its division stream.

    The same division as chapter 2's for that seed and size
    (:func:`uavstudy.prediction.dividerand` with ``seed_streams(seed)[0]``).

    Examples
    --------
    >>> [len(i) for i in task_split(500, 0)]
    [350, 75, 75]
    """
    return dividerand(n_uavs, ratios, seed_streams(seed)[0])


def noise_floor(repeat_outputs: Any) -> float:
    """The noise floor (m^2): the variance over repeated flights, averaged over UAVs and samples.

    For each UAV and sample, the unbiased variance (``ddof=1``) of its
    repeated flights (same waypoints, other gust and noise draws); their
    mean is the expected test MSE of the best predictor of one flight from
    its waypoints (the mean flight), which no model can beat.

    Parameters
    ----------
    repeat_outputs : array_like, shape (n_uavs, n_repeats, n_samples)
        ``n_repeats >= 2``.

    Examples
    --------
    >>> noise_floor([[[0.0, 1.0], [2.0, 3.0]]])  # one UAV, two flights, two samples
    2.0
    """
    r = np.asarray(repeat_outputs, dtype=float)
    if r.ndim != 3 or r.shape[1] < 2:
        raise InputError(f"repeat_outputs must have shape (n_uavs, n_repeats >= 2, n_samples), "
                         f"got {r.shape}")
    return float(r.var(axis=1, ddof=1).mean())


# --- the task -------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class NonlinearTask:
    """The task's arrays (:data:`TASK_ARRAYS`) and what made them.

    Attributes
    ----------
    inputs : numpy.ndarray, shape (n_uavs, 5)
        :data:`FREE_INPUTS`, metres.
    outputs : numpy.ndarray, shape (n_uavs, 201)
        Every UAV's flown x positions, metres.
    train_index, val_index, test_index : numpy.ndarray of int, shape (n_seeds, n_split)
        One row per seed of ``seeds``: that seed's division (:func:`task_split`).
    seeds : numpy.ndarray of int
    duration_s : float
    repeat_outputs : numpy.ndarray, shape (n_uavs, n_repeats, 201)
        The x positions of the repeated flights.
    noise_floor_m2 : float
        :func:`noise_floor` of ``repeat_outputs``.
    metadata : dict
        Generator, data seed, ratios, flight parameters, package version (not in
        the file: the manifest entry holds it).
    """

    inputs: np.ndarray
    outputs: np.ndarray
    train_index: np.ndarray
    val_index: np.ndarray
    test_index: np.ndarray
    seeds: np.ndarray
    duration_s: float
    repeat_outputs: np.ndarray
    noise_floor_m2: float
    metadata: dict

    @property
    def n_uavs(self) -> int:
        """Number of UAVs."""
        return int(self.inputs.shape[0])

    def waypoints(self) -> np.ndarray:
        """Every UAV's three waypoints from its five free numbers, shape (n_uavs, 3, 3)."""
        x = self.inputs
        wp = np.zeros((self.n_uavs, 3, 3))
        wp[:, 0, :2], wp[:, 2, :2] = x[:, 0:2], x[:, 2:4]
        wp[:, 1, :2] = 0.5 * (wp[:, 0, :2] + wp[:, 2, :2])
        wp[:, 1, 2] = x[:, 4]
        return wp

    def split(self, seed: int, ratios: Sequence[float] | None = None) -> tuple:
        """The (train, val, test) indices of a seed: its stored row, else :func:`task_split`.

        ``ratios`` (default: the task's, else the paper's 70 / 15 / 15) serve a
        seed the file does not hold.
        """
        seed = positive_int(seed, "seed", minimum=0)
        rows = np.flatnonzero(self.seeds == seed)
        if rows.size:
            r = int(rows[0])
            return self.train_index[r], self.val_index[r], self.test_index[r]
        if ratios is None:
            ratios = self.metadata.get("ratios", RATIOS)
        return task_split(self.n_uavs, seed, ratios)

    def save(self, path: str | os.PathLike) -> Path:
        """Write exactly :data:`TASK_ARRAYS` to ``path`` (``.npz``), atomically; same content, same bytes."""
        with atomic_path(path, suffix=".npz") as tmp:
            with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
                for name in TASK_ARRAYS:
                    buf = io.BytesIO()
                    arr = np.asarray(getattr(self, name))  # duration, floor: 0-d
                    arr = np.ascontiguousarray(arr) if arr.ndim else arr
                    np.lib.format.write_array(buf, arr, allow_pickle=False)
                    info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
                    info.compress_type = zipfile.ZIP_DEFLATED
                    zf.writestr(info, buf.getvalue())
        return write_target(path)

    def manifest_entry(self, file: str, sha256: str) -> dict:
        """The task's entry of ``data/MANIFEST.json`` (kind ``nonlinear_task``)."""
        m = self.metadata
        return {"file": file, "kind": "nonlinear_task", "generator": "flight",
                "seed": m["data_seed"], "n_uavs": self.n_uavs,
                "parameters": {"duration_s": self.duration_s,
                               "time_points": m["time_points"], "n_samples": N_SAMPLES,
                               "n_repeats": int(self.repeat_outputs.shape[1]),
                               "seeds": self.seeds.tolist(), "ratios": m["ratios"],
                               "inputs": list(FREE_INPUTS), "outputs": "x",
                               **m["flight"]},
                "sha256": sha256}

    def equals(self, other: "NonlinearTask") -> bool:
        """True when every array of the file is bit-identical."""
        return all(np.array_equal(getattr(self, k), getattr(other, k)) for k in TASK_ARRAYS)

    def __repr__(self) -> str:
        return (f"NonlinearTask(T = {self.duration_s:g} s, {self.n_uavs} UAVs, "
                f"{self.seeds.size} seeds, {self.repeat_outputs.shape[1]} repeats, noise floor "
                f"{self.noise_floor_m2:.3g} m^2)")


def make_nonlinear_task(duration_s: float, n_uavs: int = 500, seeds: Any = range(10), *,
                        data_seed: int = 0, n_repeats: int = 3,
                        ratios: Sequence[float] = RATIOS, repeats: bool = True,
                        **flight_parameters: Any) -> NonlinearTask:
    """Fly the task: chapter 1's ``flight`` swarm in ``duration_s`` seconds, and its repeats.

    The flights are ``generate_swarm(n_uavs, seed=data_seed, generator="flight",
    time_points=(0, T/2, T))``: chapter 1's generator and waypoints with the
    times squeezed. The repeated flights fly the same waypoints ``n_repeats``
    times more, in one simulation of ``n_repeats * n_uavs`` UAVs whose gusts
    and noise come from the data seed's third stream
    (``SeedSequence(data_seed).spawn(3)[2]``; the first two draw the
    waypoints and the main flight).

    Parameters
    ----------
    duration_s : float
        ``T``, seconds: a multiple of 4 s at which not every path is
        saturated (:func:`check_duration`).
    n_uavs : int
    seeds : range, list or text
        Training seeds, one split each.
    data_seed : int
        The swarm's seed (waypoints, gusts, noise).
    n_repeats : int
        Repeated flights per UAV for the noise floor (>= 2).
    ratios : (float, float, float)
        ``dividerand``'s train / validation / test ratios; every set needs a UAV.
    repeats : bool
        Fly the repeats (False: ``repeat_outputs`` is empty and the floor NaN,
        for the grid's cells, which need only the main flight).
    **flight_parameters
        Knobs of the flight model (:func:`uavstudy.data.generate_swarm`).

    Returns
    -------
    NonlinearTask

    Examples
    --------
    >>> task = make_nonlinear_task(120, n_uavs=12, seeds=[0, 1], n_repeats=2)
    >>> task.inputs.shape, task.outputs.shape, task.repeat_outputs.shape, task.train_index.shape
    ((12, 5), (12, 201), (12, 2, 201), (2, 8))
    """
    from ..data import generate_swarm
    from ..data.flight import flight_parameters as _flight_parameters
    from ..data.flight import simulate_flight
    from ..data.swarm import sample_waypoints

    n_uavs = positive_int(n_uavs, "n_uavs")
    data_seed = positive_int(data_seed, "data_seed", minimum=0)
    n_repeats = positive_int(n_repeats, "n_repeats", minimum=2)
    seeds = seed_list(seeds, "seeds")
    params = _flight_parameters(**flight_parameters)
    splits = [task_split(n_uavs, s, ratios) for s in seeds]  # a bad split: refused now
    ratios = [float(r) for r in ratios]
    waypoint_seq = np.random.SeedSequence(data_seed).spawn(3)[0]
    T = check_duration(duration_s, sample_waypoints(n_uavs, np.random.default_rng(waypoint_seq)),
                       params["time_step"], params["max_horizontal_speed"],
                       params["max_vertical_speed"])
    time_points = (0.0, T / 2.0, T)
    swarm = generate_swarm(n_uavs, seed=data_seed, generator="flight", time_points=time_points,
                           n_samples=N_SAMPLES, **params)
    if repeats:
        from .._memory import require_memory
        from ..data.swarm import swarm_memory

        require_memory(swarm_memory(n_repeats * n_uavs, N_SAMPLES, "flight"),
                       f"make_nonlinear_task: {n_repeats} x {n_uavs} repeated flights",
                       "use fewer UAVs or repeats")
        repeat_seq = np.random.SeedSequence(data_seed).spawn(3)[2]
        tiled = np.tile(swarm.waypoints, (n_repeats, 1, 1))
        flown = simulate_flight(tiled, swarm.time_points, swarm.times,
                                np.random.default_rng(repeat_seq), **params)
        repeat_outputs = np.ascontiguousarray(
            flown[:, :, 0].reshape(n_repeats, n_uavs, N_SAMPLES).transpose(1, 0, 2))
        floor = noise_floor(repeat_outputs)
    else:
        repeat_outputs, floor = np.zeros((n_uavs, 0, N_SAMPLES)), math.nan
    from .._version import package_version

    metadata = {"data_seed": data_seed, "time_points": list(time_points), "ratios": ratios,
                "flight": params, "uavstudy_version": package_version()}
    return NonlinearTask(
        inputs=free_inputs(swarm.waypoints), outputs=np.array(swarm.positions[:, :, 0]),
        train_index=np.array([s[0] for s in splits], dtype=np.int64),
        val_index=np.array([s[1] for s in splits], dtype=np.int64),
        test_index=np.array([s[2] for s in splits], dtype=np.int64),
        seeds=np.array(seeds, dtype=np.int64), duration_s=T, repeat_outputs=repeat_outputs,
        noise_floor_m2=floor, metadata=metadata)


def load_nonlinear_task(path: str | os.PathLike, metadata: dict | None = None) -> NonlinearTask:
    """Read a task file written by :meth:`NonlinearTask.save`; a corrupt or foreign file gives one line.

    ``metadata`` (what the manifest entry records) is attached when given.
    """
    path = existing_file(path, "task file")
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = sorted(set(TASK_ARRAYS) - set(z.files))
            if missing:
                raise InputError(f"not a nonlinear task file (missing {', '.join(missing)})")
            arrays = {k: z[k] for k in TASK_ARRAYS}
    except InputError as exc:
        raise InputError(f"cannot read {str(path)!r}: {exc}") from None
    except (OSError, ValueError, zipfile.BadZipFile, EOFError) as exc:
        raise InputError(f"cannot read {str(path)!r}: corrupt or not a .npz file "
                         f"({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})"
                         ) from None
    arrays["duration_s"] = float(arrays["duration_s"])
    arrays["noise_floor_m2"] = float(arrays["noise_floor_m2"])
    n = arrays["inputs"].shape[0]
    if (arrays["inputs"].shape != (n, len(FREE_INPUTS)) or arrays["outputs"].shape[0] != n
            or arrays["repeat_outputs"].shape[0] != n):
        raise InputError(f"cannot read {str(path)!r}: its arrays disagree on the number of UAVs")
    meta = json.loads(json.dumps(metadata or {}))
    return NonlinearTask(**arrays, metadata=meta)


def write_nonlinear_task(task: NonlinearTask, folder: str | os.PathLike,
                         name: str = TASK_FILE, manifest: bool = True) -> Path:
    """Save the task as ``folder/name`` and, with ``manifest``, its entry in ``MANIFEST.json``.

    The entry (kind ``nonlinear_task``: generator, data seed, every parameter,
    SHA-256) joins chapter 1's, which stay as they are
    (:func:`uavstudy.data.manifest.write_manifest_entry`).

    Returns
    -------
    Path
        The file written.
    """
    from .._checks import writable_dir
    from .._io import sha256
    from ..data.manifest import write_manifest_entry

    folder = writable_dir(folder, "data folder")
    written = task.save(folder / name)
    if manifest:
        write_manifest_entry(folder, task.manifest_entry(name, sha256(written)))
    return written
