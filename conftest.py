"""Every pytest run in this repository, whatever it collects, keeps the record read-only.

The root of the repository, so that ``pytest notebooks/01_data_generation.ipynb`` alone
loads it too: writes aimed at ``data/`` land in a scratch folder (:mod:`uavstudy._io`),
here and in every kernel nbval starts, since kernels inherit the environment.
"""
import os
import tempfile


def pytest_configure(config):
    from uavstudy._io import READ_ONLY_RECORD

    if not os.environ.get(READ_ONLY_RECORD):
        os.environ[READ_ONLY_RECORD] = tempfile.mkdtemp(prefix="uavstudy-record-")
