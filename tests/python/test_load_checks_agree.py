"""The file's checks exist twice: hmco.load's Python checks (hmco.checks, hmco.check_values, with
libhdf5 through h5py) and the C++ readers' (analysis/results/result_reader.cpp and study_match,
reached through hmco._core.check_result_file, which `hmco summarize` uses as well). They must accept
and refuse the same files, with the same class of error (FormatError, or MemoryError for a valid
file too large to hold): on the golden files and on every hostile variant of
test_hmco_load_hostile.py."""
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


def _python(path):
    hmco.load(path)


def _cpp(path):
    from hmco.study import _core

    _core().check_result_file(str(path), True)


def _cases():
    yield from ((f"golden-{n}", None, n) for n in GOLDEN)
    yield from ((f"small-{c[0]}", c[1], "joystick_fail") for c in SMALL_CASES)
    yield from ((f"sweep-{c[0]}", c[1], "joystick_tiny") for c in SWEEP_CASES)


CASES = list(_cases())
# What only the Python checks refuse today; the C++ reader accepts these files (the checks to add to
# analysis/results/result_reader.cpp before hmco.load can use it alone). Strict: a gap that closes
# must leave this list.
CPP_ACCEPTS = {
    "small-zeta_missing": "a schema-2 file without zeta",
    "small-dimension_values": "a dimension scale that does not hold 0..n-1",
    "small-episode_return_without_episode": "episode_return without the episode dimension",
    "small-flag_values": "status flag_values other than -1..3",
    "small-flag_values_float": "status flag_values of floats",
    "small-flag_meanings_short": "status flag_meanings other than the schema's",
    "small-flag_meanings_renamed": "status flag_meanings other than the schema's",
    "small-flag_meanings_missing": "status without flag_meanings",
    "small-fill_value_theta_0": "a _FillValue other than the schema's",
    "small-fill_value_missing": "a missing _FillValue",
    "small-fill_value_status": "a _FillValue the schema does not have",
    "small-scale_factor": "scale_factor (xarray would change the values read)",
    "small-add_offset": "add_offset (xarray would change the values read)",
    "small-unsigned": "_Unsigned (xarray would change the values read)",
    "small-time_units": "time units on a count (xarray would decode it as a timedelta)",
    "sweep-pending_cell_out_of_range": "a pending run's cell outside -1 and run // replicates",
    "sweep-pending_n_updates": "a pending run's n_updates below -1",
}


@needs_core
@pytest.mark.parametrize("mutate, golden", [
    pytest.param(*c[1:], marks=[pytest.mark.xfail(strict=True, reason="the C++ reader accepts " + CPP_ACCEPTS[c[0]])]
                 if c[0] in CPP_ACCEPTS else []) for c in CASES], ids=[c[0] for c in CASES])
def test_python_and_cpp_checks_agree(tmp_path, mutate, golden):
    good = hmco_testfiles.golden(golden)
    path = good if mutate is None else hmco_testfiles.variant(good, tmp_path / "v.h5", mutate)
    assert _outcome(_python, path) == _outcome(_cpp, path)
