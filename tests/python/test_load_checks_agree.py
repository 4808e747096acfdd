"""The file's checks exist twice: hmco.load's Python checks (hmco.checks, hmco.check_values, with
libhdf5 through h5py) and the C++ readers' (analysis/results/result_reader.cpp and study_match,
reached through hmco._core.check_result_file, which `hmco summarize` uses as well, and which hmco.load
uses when the module is built). They must accept
and refuse the same files, with the same class of error (FormatError, or MemoryError for a valid
file too large to hold): on the golden files and on every hostile variant of
test_hmco_load_hostile.py; hmco.load once its Dataset is read (values are checked when read,
hmco.run_blocks), and at open alone the Python and the native checks refuse the same files."""
import os

import pytest

import hmco
import hmco_testfiles
from python_study_files import needs_core
from test_hmco_load_hostile import SMALL_CASES, SWEEP_CASES

GOLDEN = ("joystick_fail", "joystick_tiny", "seesaw_tiny", "seesaw_duo_tiny")


def _outcome(check, path):
    try:
        check(path)
        return "accepted"
    except hmco.FormatError:
        return "FormatError"
    except MemoryError:
        return "MemoryError"


def _python(path, read=True):
    os.environ["HMCO_PYTHON_CHECKS"] = "1"  # hmco.reading.native_checks: the Python checks
    try:
        ds = hmco.load(path)
        if read:
            ds.load()  # the values checked when read (hmco.run_blocks)
    finally:
        del os.environ["HMCO_PYTHON_CHECKS"]


def _cpp(path):
    from hmco.study import _core

    _core().check_result_file(str(path), True)


def _load(path, read=True):  # hmco.load as it is used: the C++ checks of the structure, then the Dataset
    assert hmco.reading.native_checks() is not None
    ds = hmco.load(path)
    if read:
        ds.load()


def _opened(check):
    return lambda path: check(path, read=False)


def _cases():
    yield from ((f"golden-{n}", None, n) for n in GOLDEN)
    yield from ((f"small-{c[0]}", c[1], "joystick_fail") for c in SMALL_CASES)
    yield from ((f"sweep-{c[0]}", c[1], "joystick_tiny") for c in SWEEP_CASES)


CASES = list(_cases())


@needs_core
@pytest.mark.parametrize("mutate, golden", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_python_and_cpp_checks_agree(tmp_path, mutate, golden):
    good = hmco_testfiles.golden(golden)
    path = good if mutate is None else hmco_testfiles.variant(good, tmp_path / "v.h5", mutate)
    assert _outcome(_python, path) == _outcome(_cpp, path) == _outcome(_load, path)
    # and both refuse at open the same files (the rest when their values are read)
    assert _outcome(_opened(_python), path) == _outcome(_opened(_load), path)
