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
from test_hmco_load_crafted import CONFIG_EDITS, _external_storage, _group, _replace_config, _scaleoffset, _virtual
from test_hmco_load_hostile import SMALL_CASES, SWEEP_CASES, _config, _key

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


def _fixed(mutate):
    return lambda tmp_path: mutate


def _cases():
    """(id, make(tmp_path) -> mutate or None, golden file)"""
    yield from ((f"golden-{n}", _fixed(None), n) for n in GOLDEN)
    yield from ((f"small-{c[0]}", _fixed(c[1]), "joystick_fail") for c in SMALL_CASES)
    yield from ((f"sweep-{c[0]}", _fixed(c[1]), "joystick_tiny") for c in SWEEP_CASES)
    yield from ((f"config-{c[0]}", _fixed(_replace_config(c[1][0])), "joystick_tiny") for c in CONFIG_EDITS)
    toml = {"parts_16": lambda t: t + f"\n[extra]\n{_key(16)} = 1\n",
            "parts_17": lambda t: t + f"\n[extra]\n{_key(17)} = 1\n",
            "nesting_17": lambda t: t + "\n[extra]\nx = " + "[" * 17 + "2" + "]" * 17 + "\n",
            "invalid": lambda t: t + "\n[study\n", "table_twice": lambda t: t + "\n[study]\n"}
    yield from ((f"toml-{k}", _fixed(_config(edit)), "joystick_fail") for k, edit in toml.items())
    yield from (("objects-group", _fixed(_group), "joystick_fail"),
                ("objects-scaleoffset", _fixed(_scaleoffset), "joystick_fail"),
                ("objects-external", _external_storage, "joystick_fail"),
                ("objects-virtual", lambda tmp_path: _virtual(_copy(tmp_path / "other.h5")), "joystick_fail"))


def _copy(dst):
    return hmco_testfiles.variant(hmco_testfiles.golden("joystick_fail"), dst, lambda f: None)


CASES = list(_cases())
# Known to differ: the C++ reader loads the stored config as a study and refuses a key it does not
# know ([extra]); hmco.study_match checks only the keys that shape the file and accepts it.
DIFFER = {"toml-parts_16": "an unknown config key: refused by C++, accepted by hmco.study_match"}


@needs_core
@pytest.mark.parametrize("make, golden", [
    pytest.param(*c[1:], marks=pytest.mark.xfail(strict=True, reason=DIFFER[c[0]])) if c[0] in DIFFER else c[1:]
    for c in CASES], ids=[c[0] for c in CASES])
def test_python_and_cpp_checks_agree(tmp_path, make, golden):
    good = hmco_testfiles.golden(golden)
    mutate = make(tmp_path)
    path = good if mutate is None else hmco_testfiles.variant(good, tmp_path / "v.h5", mutate)
    assert _outcome(_python, path) == _outcome(_cpp, path) == _outcome(_load, path)
    # and both refuse at open the same files (the rest when their values are read)
    assert _outcome(_opened(_python), path) == _outcome(_opened(_load), path)
