"""Shared fixtures: the authors' dataset (skipped where absent) and small swarms."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
AUTHORS_MAT = REPO.parent / "shared" / "data" / "authors" / "Data_generate_30_12_24.mat"


@pytest.fixture(scope="session")
def authors_mat() -> dict:
    """The authors' published MATLAB file, read with scipy; skip where it is absent."""
    if not AUTHORS_MAT.is_file():
        pytest.skip(f"the authors' dataset is not at {AUTHORS_MAT}")
    from scipy.io import loadmat

    return loadmat(AUTHORS_MAT)


@pytest.fixture(scope="session")
def authors_path() -> Path:
    """Path of the authors' dataset; skip where it is absent."""
    if not AUTHORS_MAT.is_file():
        pytest.skip(f"the authors' dataset is not at {AUTHORS_MAT}")
    return AUTHORS_MAT


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)
