"""Shared fixtures: the authors' dataset (skipped where absent), the built book, a clean
activation registry."""
from __future__ import annotations

import os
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


@pytest.fixture(scope="module")
def html_dir() -> Path:
    """The built HTML book; skip where it is not built, fail in CI (``CI`` set)."""
    from uavstudy.book import built_html

    html = built_html()
    if html is None:
        message = "the book is not built: run jupyter-book build . -W -n --keep-going first"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return html


@pytest.fixture
def clean_registry():
    """The activation registry as it was: a test's registrations do not leak into the next."""
    from uavstudy.prediction import activations as registry

    saved = dict(registry._REGISTRY), dict(registry._CLASSES)
    yield
    registry._REGISTRY.clear()
    registry._REGISTRY.update(saved[0])
    registry._CLASSES.clear()
    registry._CLASSES.update(saved[1])
