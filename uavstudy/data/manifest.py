"""The default datasets of ``data/`` and their manifest (chapter 1).

The manifest records, for each file, the generator, seed and size that made it
and the file's SHA-256, so that anyone can regenerate it and check that the
arrays and metadata come out identical. Chapter 1's trajectory sets are its
entries without a ``kind``; a data set of another kind (beyond the paper:
chapter 10's ``nonlinear_task``) names it, is written beside them by
:func:`write_manifest_entry`, and is kept when chapter 1 rewrites its own.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

from .._checks import InputError, writable_dir
from .._io import sha256, write_text_atomic
from .swarm import generate_swarm
from .trajectory_set import TrajectorySet, load_trajectories

__all__ = ["MANIFEST_NAME", "TRAJECTORIES", "write_datasets", "write_manifest_entry",
           "read_manifest", "regenerate"]

MANIFEST_NAME = "MANIFEST.json"
#: The kind of chapter 1's entries (trajectory sets), which carry no ``kind`` key.
TRAJECTORIES = "trajectories"


def _kind(entry: dict) -> str:
    return entry.get("kind", TRAJECTORIES)


def _others(folder: Path) -> list:
    """The entries of other kinds already in ``folder``'s manifest (none if it has none)."""
    if not (folder / MANIFEST_NAME).is_file():
        return []
    return [e for e in read_manifest(folder, kind="all") if _kind(e) != TRAJECTORIES]


def write_datasets(swarms: dict, folder: str | os.PathLike) -> list[dict]:
    """Save each ``name -> TrajectorySet`` as ``folder/name.npz`` and write the manifest.

    A file that already holds the same set to the record's tolerance is kept as
    it is (:func:`_unchanged`): a rerun on another machine does not change it.

    Entries of other kinds in the folder's manifest (:func:`write_manifest_entry`)
    are kept after these.

    Returns
    -------
    list of dict
        One entry per file: ``file``, ``generator``, ``seed``, ``n_uavs``,
        ``parameters`` (the generator's keyword arguments) and ``sha256``.
    """
    folder = writable_dir(folder, "data folder")
    others = _others(folder)
    entries = []
    for name, swarm in swarms.items():
        if not isinstance(swarm, TrajectorySet):
            raise InputError(f"{name} must be a TrajectorySet, got {type(swarm).__name__}")
        target = folder / f"{name}.npz"
        path = target if _unchanged(target, swarm) else swarm.save(target)
        meta = swarm.metadata
        entries.append({
            "file": path.name,
            "generator": meta.get("generator"),
            "seed": meta.get("seed"),
            "n_uavs": swarm.n_uavs,
            "parameters": _generator_kwargs(meta),
            "sha256": sha256(path),
        })
    kept = [e for e in others if e["file"] not in {x["file"] for x in entries}]
    write_text_atomic(folder / MANIFEST_NAME, json.dumps(entries + kept, indent=2) + "\n")
    return entries


def _unchanged(path: Path, swarm: TrajectorySet) -> bool:
    """The file already holds this set, to :meth:`TrajectorySet.allclose`'s tolerance.

    Regenerated on another processor, a dataset differs from the record's in its
    last digits (about 1e-11 m): the record's file is kept, so that its digest,
    and every record that names the file by it, stays valid.
    """
    if not path.is_file():
        return False
    try:
        return load_trajectories(path).allclose(swarm)
    except (InputError, OSError, ValueError):
        return False


def write_manifest_entry(folder: str | os.PathLike, entry: dict) -> list[dict]:
    """Add or replace (by ``file``) one entry of a kind other than chapter 1's.

    Beyond the paper. The entry must name its ``kind``; chapter 1's entries
    and their order are left as they are, and this one follows them.

    Returns
    -------
    list of dict
        Every entry of the manifest written.
    """
    folder = writable_dir(folder, "data folder")
    if not isinstance(entry, dict) or not entry.get("file") or _kind(entry) == TRAJECTORIES:
        raise InputError("a manifest entry of another kind needs a 'file' and a 'kind' other "
                         f"than {TRAJECTORIES!r}")
    current = read_manifest(folder, kind="all") if (folder / MANIFEST_NAME).is_file() else []
    kept = [e for e in current if e["file"] != entry["file"]]
    entries = ([e for e in kept if _kind(e) == TRAJECTORIES] + [e for e in kept
               if _kind(e) != TRAJECTORIES] + [entry])
    write_text_atomic(folder / MANIFEST_NAME, json.dumps(entries, indent=2) + "\n")
    return entries


def _generator_kwargs(meta: dict) -> dict:
    kwargs = {k: meta[k] for k in ("start_range", "destination_range", "altitude_range",
                                   "time_points", "n_samples") if k in meta}
    kwargs.update(meta.get("flight", {}))
    return kwargs


def read_manifest(folder: str | os.PathLike, kind: str = TRAJECTORIES) -> list[dict]:
    """Read ``folder/MANIFEST.json``: the entries of one kind (default chapter 1's), or ``"all"``."""
    path = Path(folder) / MANIFEST_NAME
    try:
        entries = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError(f"no manifest at {str(path)!r}") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"corrupt manifest {str(path)!r}: {exc.msg} "
                         f"at line {exc.lineno}") from None
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        raise InputError(f"corrupt manifest {str(path)!r}: not a list of entries")
    return entries if kind == "all" else [e for e in entries if _kind(e) == kind]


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
