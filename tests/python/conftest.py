"""Fixtures for the Python tests: schema-2 result files and hostile variants of them.

The files come from hmco_testfiles (this folder): the schema-2 golden files of data/golden and
`variant()`, which changes a copy with h5py and re-stamps the whole-file checksum so the change
reaches the schema checks behind it.
"""
import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))
for p in (HERE, os.path.join(REPO, "analysis", "python")):
    if p not in sys.path:
        sys.path.insert(0, p)

import hmco_testfiles  # noqa: E402


@pytest.fixture(scope="session")
def small_result():
    """joystick_fail, schema 2: 8 runs in 1 cell (8 replicates), 41 trace rows, 1 param, every run
    converged after 3 updates; about 67 KB."""
    pytest.importorskip("h5py")
    return hmco_testfiles.golden("joystick_fail")


@pytest.fixture(scope="session")
def sweep_result():
    """joystick_tiny, schema 2: 16 runs in 2 cells (sweep axis `start`), 8 replicates."""
    pytest.importorskip("h5py")
    return hmco_testfiles.golden("joystick_tiny")


@pytest.fixture
def hostile(tmp_path, small_result):
    """hostile(mutate, good=small_result, name="hostile.h5") -> path of a re-stamped variant."""
    def make(mutate, good=None, name="hostile.h5"):
        return hmco_testfiles.variant(good or small_result, tmp_path / name, mutate)
    return make


@pytest.fixture
def python_checks(monkeypatch):
    """hmco.load with its Python checks (hmco.checks, hmco.check_values), whose messages the tests
    using this fixture spell out; with hmco._core built load uses the C++ reader's checks, which
    refuse the same files (test_load_checks_agree.py)."""
    monkeypatch.setenv("HMCO_PYTHON_CHECKS", "1")
