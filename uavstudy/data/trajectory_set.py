"""The trajectory-set type and its readers and writers (:ref:`methods-data-files`).

Formats:

* ``.npz`` -- the project's own: every array plus a JSON metadata record;
* ``.csv`` -- long form ``uav, t, x, y, z``, one row per UAV and sample, with
  the metadata (waypoints included) on a first ``#`` line;
* ``.mat`` -- the authors' MATLAB layout (``X, Y, Z`` of shape samples x UAVs,
  ``X_input, Y_input, Z_input`` of shape UAVs x 3, ``tsamples``, ``tpts``).

Every write goes to a temporary name beside the target and is then renamed,
so a failed write never leaves a half-written or replaced file.
"""
from __future__ import annotations

import io
import json
import os
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._checks import InputError, choice, existing_file, finite_array
from .._io import atomic_path, write_target

__all__ = ["TrajectorySet", "load_trajectories", "trajectory_shape", "FORMATS"]

FORMATS = ("npz", "csv", "mat")
_CSV_TAG = "# uavstudy-metadata: "


def _package_version() -> str:
    from .._version import package_version

    return package_version()


@dataclass(frozen=True, eq=False)
class TrajectorySet:
    """A swarm's trajectories with the waypoints and metadata that made them.

    Parameters
    ----------
    positions : numpy.ndarray, shape (n_uavs, n_samples, 3)
        Position of every UAV at every sample, metres (x, y, z).
    times : numpy.ndarray, shape (n_samples,)
        Sample times, seconds, strictly increasing.
    waypoints : numpy.ndarray, shape (n_uavs, n_waypoints, 3)
        Each UAV's [start, intermediate, ..., destination] positions.
    time_points : numpy.ndarray, shape (n_waypoints,)
        Waypoint times, seconds.
    metadata : dict
        Generator, seed, every parameter and the package version (JSON-able).
    """

    positions: np.ndarray
    times: np.ndarray
    waypoints: np.ndarray
    time_points: np.ndarray
    metadata: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        pos = finite_array(self.positions, "positions", shape=(None, None, 3))
        n_uavs, n_samples, _ = pos.shape
        times = finite_array(self.times, "times", shape=(n_samples,))
        if n_samples > 1 and np.any(np.diff(times) <= 0):
            raise InputError("times must be strictly increasing")
        wp = finite_array(self.waypoints, "waypoints", shape=(n_uavs, None, 3))
        tp = finite_array(self.time_points, "time_points", shape=(wp.shape[1],))
        if not isinstance(self.metadata, dict):
            raise InputError(f"metadata must be a dict, got {type(self.metadata).__name__}")
        arrays = (("positions", pos), ("times", times), ("waypoints", wp), ("time_points", tp))
        for name, arr in arrays:
            # a writeable array may be the caller's: copy it rather than freeze theirs
            arr = np.array(arr, order="C") if arr.flags.writeable else np.ascontiguousarray(arr)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "metadata", json.loads(json.dumps(self.metadata)))

    # --- views in the paper's words -------------------------------------------------
    @property
    def n_uavs(self) -> int:
        """Number of UAVs."""
        return self.positions.shape[0]

    @property
    def n_samples(self) -> int:
        """Number of samples (waypoints of the paper's 201-point trajectories)."""
        return self.positions.shape[1]

    def axis(self, name: str) -> np.ndarray:
        """Positions along one axis, shape (n_uavs, n_samples); ``name`` in x, y, z."""
        return self.positions[:, :, "xyz".index(choice(name, "axis", ("x", "y", "z")))]

    def axis_waypoints(self, name: str) -> np.ndarray:
        """That axis's [start, intermediate, destination], shape (n_uavs, n_waypoints)."""
        return self.waypoints[:, :, "xyz".index(choice(name, "axis", ("x", "y", "z")))]

    def with_positions(self, positions: np.ndarray, **metadata: object) -> "TrajectorySet":
        """A copy with new positions (same times and waypoints) and extra metadata."""
        return TrajectorySet(positions, self.times, self.waypoints, self.time_points,
                             {**self.metadata, **metadata})

    def equals(self, other: "TrajectorySet") -> bool:
        """True when every array is bit-identical and the metadata are equal."""
        return (
            isinstance(other, TrajectorySet)
            and all(np.array_equal(getattr(self, n), getattr(other, n))
                    for n in ("positions", "times", "waypoints", "time_points"))
            and self.metadata == other.metadata
        )

    def allclose(self, other: "TrajectorySet", atol: float = 1e-9) -> bool:
        """True when every array agrees to ``atol`` (metres, seconds) and the metadata are equal.

        The test of a regenerated dataset: another processor or BLAS kernel
        rounds the generator's sums differently, by about 1e-11 m
        (:ref:`methods-record`); on one machine the arrays are the same bits.
        """
        return (
            isinstance(other, TrajectorySet)
            and all(getattr(self, n).shape == getattr(other, n).shape
                    and np.allclose(getattr(self, n), getattr(other, n), rtol=0.0, atol=atol)
                    for n in ("positions", "times", "waypoints", "time_points"))
            and self.metadata == other.metadata
        )

    def __repr__(self) -> str:
        gen = self.metadata.get("generator", "?")
        return f"TrajectorySet(n_uavs={self.n_uavs}, n_samples={self.n_samples}, generator={gen!r})"

    # --- writing --------------------------------------------------------------------
    def save(self, path: str | os.PathLike, format: str | None = None) -> Path:
        """Write the set to ``path`` atomically; the format follows the suffix unless given.

        Parameters
        ----------
        path : str or Path
            Target file. Its folder must exist.
        format : {'npz', 'csv', 'mat'}, optional
            Defaults to the file's suffix.

        Returns
        -------
        Path
            The file written (elsewhere than ``path`` only under a read-only
            record, ``uavstudy._io``).
        """
        path = Path(path)
        fmt = choice(format or path.suffix.lstrip(".").lower(), "format", FORMATS)
        writer = {"npz": self._write_npz, "csv": self._write_csv, "mat": self._write_mat}[fmt]
        with atomic_path(path) as tmp:
            writer(tmp)
        return write_target(path)

    def _write_npz(self, tmp: Path) -> None:
        meta = np.frombuffer(json.dumps(self.metadata, sort_keys=True).encode(), dtype=np.uint8)
        # Fixed zip timestamps keep the bytes identical for identical content.
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
            for name, arr in (("positions", self.positions), ("times", self.times),
                              ("waypoints", self.waypoints), ("time_points", self.time_points),
                              ("metadata", meta)):
                buf = io.BytesIO()
                np.lib.format.write_array(buf, np.ascontiguousarray(arr), allow_pickle=False)
                info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
                info.compress_type = zipfile.ZIP_DEFLATED
                zf.writestr(info, buf.getvalue())

    def _write_csv(self, tmp: Path) -> None:
        meta = {"metadata": self.metadata, "waypoints": self.waypoints.tolist(),
                "time_points": self.time_points.tolist()}
        n, s = self.n_uavs, self.n_samples
        table = np.column_stack([
            np.repeat(np.arange(n), s), np.tile(self.times, n), self.positions.reshape(-1, 3)])
        with open(tmp, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(_CSV_TAG + json.dumps(meta, sort_keys=True) + "\n")
            fh.write("uav,t,x,y,z\n")
            np.savetxt(fh, table, delimiter=",", fmt=["%d", "%.17g", "%.17g", "%.17g", "%.17g"])

    def _write_mat(self, tmp: Path) -> None:
        from scipy.io import savemat

        wp = self.waypoints
        savemat(tmp, {
            "X": self.positions[:, :, 0].T, "Y": self.positions[:, :, 1].T,
            "Z": self.positions[:, :, 2].T,
            "X_input": wp[:, :, 0], "Y_input": wp[:, :, 1], "Z_input": wp[:, :, 2],
            "tsamples": self.times[None, :], "tpts": self.time_points[None, :],
            "uavstudy_metadata": json.dumps(self.metadata, sort_keys=True),
        }, do_compression=True)


# --- reading ------------------------------------------------------------------------
def load_trajectories(path: str | os.PathLike) -> TrajectorySet:
    """Read a trajectory set from ``.npz``, ``.csv`` or the authors' ``.mat`` layout.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    TrajectorySet

    Raises
    ------
    InputError
        The file is missing, unreadable, corrupt or not one of the formats.
    """
    path = existing_file(path, "data file")
    fmt = path.suffix.lstrip(".").lower()
    if fmt not in FORMATS:
        raise InputError(f"cannot read {str(path)!r}: unknown format {fmt!r}; "
                         f"valid: .npz, .csv, .mat")
    reader = {"npz": _read_npz, "csv": _read_csv, "mat": _read_mat}[fmt]
    try:
        return reader(path)
    except InputError as exc:
        raise InputError(f"cannot read {str(path)!r}: {exc}") from None
    except (OSError, ValueError, KeyError, TypeError, IndexError, zipfile.BadZipFile,
            NotImplementedError, EOFError) as exc:
        detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(f"cannot read {str(path)!r}: corrupt or not a {fmt} trajectory file "
                         f"({detail})") from None


def trajectory_shape(path: str | os.PathLike) -> tuple[int, int] | None:
    """``(n_uavs, n_samples)`` of a trajectory file from its header, without reading the paths.

    For ``.npz`` (the array header) and ``.mat`` (``scipy.io.whosmat``); None
    for ``.csv`` or a file whose header cannot be read (then loading it says why).
    """
    p = Path(path)
    fmt = p.suffix.lstrip(".").lower()
    try:
        if fmt == "npz":
            with zipfile.ZipFile(p) as zf, zf.open("positions.npy") as fh:
                version = np.lib.format.read_magic(fh)
                read = (np.lib.format.read_array_header_1_0 if version == (1, 0)
                        else np.lib.format.read_array_header_2_0)
                shape, _, _ = read(fh)
            return (int(shape[0]), int(shape[1])) if len(shape) == 3 else None
        if fmt == "mat":
            from scipy.io import whosmat

            shapes = {name: shape for name, shape, _ in whosmat(p)}
            if "X" in shapes and len(shapes["X"]) == 2:
                samples, uavs = shapes["X"]
                return int(uavs), int(samples)
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, NotImplementedError, EOFError):
        return None
    return None


def _read_npz(path: Path) -> TrajectorySet:
    if not zipfile.is_zipfile(path):
        raise InputError("corrupt or not a .npz file (not a zip archive)")
    with np.load(path, allow_pickle=False) as z:
        missing = {"positions", "times", "waypoints", "time_points", "metadata"} - set(z.files)
        if missing:
            raise InputError(f"not a uavstudy .npz file (missing {', '.join(sorted(missing))})")
        meta = json.loads(bytes(z["metadata"]).decode())
        return TrajectorySet(z["positions"], z["times"], z["waypoints"], z["time_points"], meta)


def _read_csv(path: Path) -> TrajectorySet:
    with open(path, encoding="utf-8") as fh:
        first = fh.readline()
        header = first if not first.startswith("#") else fh.readline()
        if [h.strip() for h in header.split(",")] != ["uav", "t", "x", "y", "z"]:
            raise InputError("the header must be 'uav,t,x,y,z'")
        table = np.loadtxt(fh, delimiter=",", ndmin=2)
    if table.shape[1] != 5 or table.shape[0] == 0:
        raise InputError("expected rows of 5 numbers: uav, t, x, y, z")
    uav = table[:, 0]
    ids = np.unique(uav)
    if not np.array_equal(ids, np.arange(ids.size)) or table.shape[0] % ids.size:
        raise InputError("uav must number 0..n-1 with the same samples for every UAV")
    n = ids.size
    order = np.lexsort((table[:, 1], uav))
    table = table[order].reshape(n, -1, 5)
    times = table[0, :, 1]
    if not np.all(table[:, :, 1] == times):
        raise InputError("every UAV must have the same sample times")
    positions = table[:, :, 2:]
    record = json.loads(first[len(_CSV_TAG):]) if first.startswith(_CSV_TAG) else {}
    if "waypoints" in record:
        waypoints = np.asarray(record["waypoints"], dtype=float)
        time_points = np.asarray(record["time_points"], dtype=float)
        meta = record["metadata"]
    else:  # a plain CSV: take start, middle and end samples as the waypoints
        idx = np.array([0, times.size // 2, times.size - 1])
        waypoints, time_points = positions[:, idx], times[idx]
        meta = {"generator": "unknown", "source": "csv without uavstudy metadata"}
    return TrajectorySet(positions, times, waypoints, time_points, meta)


def _read_mat(path: Path) -> TrajectorySet:
    from scipy.io import loadmat

    m = loadmat(path)
    missing = [k for k in ("X", "Y", "Z", "X_input", "Y_input", "Z_input") if k not in m]
    if missing:
        raise InputError(f"not the authors' MATLAB layout (missing {', '.join(missing)})")
    X, Y, Z = (np.asarray(m[k], dtype=float) for k in ("X", "Y", "Z"))
    if not (X.ndim == 2 and X.shape == Y.shape == Z.shape):
        raise InputError(f"X, Y and Z must be equal 2-D (samples x UAVs), "
                         f"got {X.shape}, {Y.shape}, {Z.shape}")
    positions = np.stack([X.T, Y.T, Z.T], axis=-1)
    waypoints = np.stack([np.asarray(m[k], dtype=float) for k in ("X_input", "Y_input", "Z_input")],
                         axis=-1)
    if "tsamples" in m:
        times = np.asarray(m["tsamples"], dtype=float).ravel()
    else:
        times = np.arange(X.shape[0], dtype=float)
    if "tpts" in m:
        time_points = np.asarray(m["tpts"], dtype=float).ravel()
    else:
        time_points = np.linspace(times[0], times[-1], waypoints.shape[1])
    if "uavstudy_metadata" in m:
        meta = json.loads(str(np.asarray(m["uavstudy_metadata"]).ravel()[0]))
    else:
        meta = {"generator": "authors", "source": path.name}
    return TrajectorySet(positions, times, waypoints, time_points, meta)
