"""The default datasets of ``data/`` and their manifest (chapter 1).

The manifest records, for each file, the generator, seed and size that made it
and the file's SHA-256, so that anyone can regenerate it and check that the
arrays and metadata come out identical.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

from .._checks import InputError, writable_dir
from .._io import sha256, write_text_atomic
from .swarm import generate_swarm
from .trajectory_set import TrajectorySet, load_trajectories

__all__ = ["MANIFEST_NAME", "write_datasets", "read_manifest", "regenerate"]

MANIFEST_NAME = "MANIFEST.json"


def write_datasets(swarms: dict, folder: str | os.PathLike) -> list[dict]:
    """Save each ``name -> TrajectorySet`` as ``folder/name.npz`` and write the manifest.

    Returns
    -------
    list of dict
        One entry per file: ``file``, ``generator``, ``seed``, ``n_uavs``,
        ``parameters`` (the generator's keyword arguments) and ``sha256``.
    """
    folder = writable_dir(folder, "data folder")
    entries = []
    for name, swarm in swarms.items():
        if not isinstance(swarm, TrajectorySet):
            raise InputError(f"{name} must be a TrajectorySet, got {type(swarm).__name__}")
        path = swarm.save(folder / f"{name}.npz")
        meta = swarm.metadata
        entries.append({
            "file": path.name,
            "generator": meta.get("generator"),
            "seed": meta.get("seed"),
            "n_uavs": swarm.n_uavs,
            "parameters": _generator_kwargs(meta),
            "sha256": sha256(path),
        })
    write_text_atomic(folder / MANIFEST_NAME, json.dumps(entries, indent=2) + "\n")
    return entries


def _generator_kwargs(meta: dict) -> dict:
    kwargs = {k: meta[k] for k in ("start_range", "destination_range", "altitude_range",
                                   "time_points", "n_samples") if k in meta}
    kwargs.update(meta.get("flight", {}))
    return kwargs


def read_manifest(folder: str | os.PathLike) -> list[dict]:
    """Read ``folder/MANIFEST.json``."""
    path = Path(folder) / MANIFEST_NAME
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(f"no manifest at {str(path)!r}") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"corrupt manifest {str(path)!r}: {exc.msg} "
                         f"at line {exc.lineno}") from None


def regenerate(entry: dict) -> TrajectorySet:
    """Regenerate the dataset a manifest entry describes."""
    return generate_swarm(entry["n_uavs"], seed=entry["seed"], generator=entry["generator"],
                          **entry["parameters"])


def check_folder(folder: str | os.PathLike, atol: float = 1e-9) -> dict:
    """Regenerate every manifest entry and compare it with the stored file.

    Parameters
    ----------
    folder : path
    atol : float
        Largest difference of any array value, metres or seconds
        (:meth:`TrajectorySet.allclose`: another processor differs from the
        record's by about 1e-11 m).

    Returns
    -------
    dict
        ``file -> True`` when the metadata are equal and the arrays agree to ``atol``.
    """
    return {e["file"]: regenerate(e).allclose(load_trajectories(Path(folder) / e["file"]),
                                              atol=atol)
            for e in read_manifest(folder)}
