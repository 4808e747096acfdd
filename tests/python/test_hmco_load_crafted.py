"""hmco.load on crafted files whose whole-file checksum is valid (hmco.reader_process,
hmco.study_match): libhdf5 parses the file in a child process, so a structure that crashes it is a
FormatError naming the file, never the death of this process; a file holding more or other than
its own datasets, or whose config_toml does not describe its data, is a FormatError too.

Files: the schema-2 golden files, changed in their bytes (HDF5's metadata: the global heap of the
variable-length strings, object headers, B-trees, fractal heaps, the superblock; HDF5's lookup3
checksums recomputed, hmco_testfiles.crafted) or through h5py (hmco_testfiles.variant), re-stamped.
"""
import os
import random
import signal
import sys
import threading
import warnings

import numpy as np
import pytest

h5py = pytest.importorskip("h5py")
xr = pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")

import hmco  # noqa: E402  (conftest.py puts analysis/python on sys.path)
import hmco_testfiles  # noqa: E402
from hmco import io as hio  # noqa: E402
from hmco import reader_process  # noqa: E402

# The messages below are the Python checks' (the C++ ones refuse the same files: test_load_checks_agree.py).
pytestmark = pytest.mark.usefixtures("python_checks")


def expect(path, *fragments):
    with pytest.raises(hmco.FormatError) as e:
        hmco.load(path)
    msg = str(e.value)
    assert msg.startswith(str(path)), msg
    for f in fragments:
        assert f in msg, msg
    return msg


# --- the reader process -------------------------------------------------------------------------

def _crash(path, how):
    if how == "segfault":
        os.kill(os.getpid(), signal.SIGSEGV)
    elif how == "abort":
        os.write(2, b"free(): double free detected in tcache 2\n")
        os.abort()
    elif how == "exit":
        os._exit(3)
    elif how == "killed":
        os.kill(os.getpid(), signal.SIGKILL)
    return "unreachable"


@pytest.mark.parametrize("how, fragment", [
    ("segfault", "(signal 11, Segmentation fault)"),
    ("abort", "(signal 6, Aborted: free(): double free detected in tcache 2)"),
    ("exit", "(exit status 3)"),
])
def test_a_dying_reader_is_a_format_error(how, fragment):
    with pytest.raises(hmco.FormatError) as e:
        reader_process.run("/data/x.h5", _crash, how)
    msg = str(e.value)
    assert msg.startswith("/data/x.h5: libhdf5 failed while parsing the file ") and fragment in msg, msg
    assert "malformed although its checksum matches" in msg


def test_a_reader_killed_from_outside_is_not_the_files_fault():
    with pytest.raises(RuntimeError, match=r"/data/x.h5: the process reading it was stopped \(signal 9"):
        reader_process.run("/data/x.h5", _crash, "killed")


def _raise(path, kind):
    if kind == "format":
        raise hmco.FormatError(f"{path}: variable 'theta' missing")
    if kind == "key":
        raise KeyError("scenario")
    warnings.warn("a warning of the child", UserWarning)
    return np.arange(6.0).reshape(2, 3)


def test_exceptions_warnings_and_arrays_come_back():
    with pytest.raises(hmco.FormatError, match="/data/x.h5: variable 'theta' missing"):
        reader_process.run("/data/x.h5", _raise, "format")
    with pytest.raises(KeyError, match="scenario"):
        reader_process.run("/data/x.h5", _raise, "key")
    with pytest.warns(UserWarning, match="a warning of the child"):
        a = reader_process.run("/data/x.h5", _raise, "array")
    np.testing.assert_array_equal(a, np.arange(6.0).reshape(2, 3))
    a[0, 0] = 7.0  # a view of the data file, writable
    assert a[0, 0] == 7.0


def test_a_process_with_threads_reads_in_a_fresh_interpreter(monkeypatch, small_result):
    """With another thread alive the child is a fresh interpreter (a fork could hang on a lock the
    other thread holds): the same Dataset, and the same FormatError when the reader crashes."""
    here = os.path.dirname(os.path.abspath(__file__))  # so that the fresh interpreter finds _crash
    monkeypatch.setenv("PYTHONPATH", here + os.pathsep + os.environ.get("PYTHONPATH", ""))
    assert reader_process.can_fork()
    alone = hmco.load(small_result)
    stop = threading.Event()
    other = threading.Thread(target=stop.wait)
    other.start()
    try:
        assert not reader_process.can_fork()
        ds = hmco.load(small_result)
        with pytest.raises(hmco.FormatError, match=r"libhdf5 failed while parsing the file \(signal 11"):
            reader_process.run(small_result, _crash, "segfault")
    finally:
        stop.set()
        other.join()
    xr.testing.assert_identical(alone, ds)


# --- HDF5's metadata changed and made consistent again ------------------------------------------

def _change(rng, kinds):
    def change(data, regions):
        chosen = [r for r in regions if r[0] in kinds]
        assert chosen, kinds
        kind, begin, end, _ = chosen[rng.randrange(len(chosen))]
        at = rng.randrange(begin, end)
        how = rng.randrange(4)
        if how == 0:
            data[at] ^= rng.randrange(1, 256)
        elif how == 1:
            data[at] = 0
        else:
            for i in range(at, min(at + 8, end)):
                data[i] = 0xFF if how == 2 else rng.randrange(256)
    return change


@pytest.mark.parametrize("kinds", [("GCOL",), ("OHDR",), ("TREE",), ("BTHD", "FRHP", "SUPER")],
                         ids=["global_heap", "object_headers", "chunk_btrees", "btree_heap_superblock"])
def test_changed_metadata_never_kills_the_process(tmp_path, sweep_result, kinds):
    """Each change loads or is a FormatError naming the file; none ends this process."""
    rng = random.Random(20261222)
    outcomes = {"loaded": 0, "refused": 0, "libhdf5 failed": 0}
    for golden in (sweep_result, hmco_testfiles.golden("seesaw_duo_tiny")):
        for t in range(8):
            p = hmco_testfiles.crafted(golden, tmp_path / f"crafted{t}.h5", _change(rng, kinds))
            try:
                hmco.load(p)
                outcomes["loaded"] += 1
            except hmco.FormatError as e:
                assert str(e).startswith(str(p)), e
                outcomes["libhdf5 failed" if "libhdf5 failed" in str(e) else "refused"] += 1
    print(kinds, outcomes)
    assert outcomes["refused"] + outcomes["libhdf5 failed"] > 0


def test_global_heap_bytes_of_the_issue(tmp_path):
    """One byte of the global heap changed and the file re-stamped (h5py crashed on some such files
    with a segfault or a double free): every one loads or is a FormatError."""
    rng = random.Random(7)
    for name in ("seesaw_tiny", "joystick_fail"):
        good = hmco_testfiles.golden(name)
        data = open(good, "rb").read()
        heaps = [r for r in hmco_testfiles.metadata_regions(data) if r[0] == "GCOL"]
        for t in range(15):
            _, begin, end, _ = heaps[rng.randrange(len(heaps))]
            at = rng.randrange(begin, min(end, begin + 4096))
            b = bytearray(data)
            b[at] = (b[at] + rng.randrange(1, 256)) % 256
            p = tmp_path / f"{name}_{t}.h5"
            p.write_bytes(bytes(b))
            hmco_testfiles.stamp(p)
            try:
                hmco.load(p)
            except hmco.FormatError as e:
                assert str(e).startswith(str(p)), e


# --- more or other than the file's own datasets -------------------------------------------------

def _group(f):
    f.create_group("extra")


def _external_storage(tmp_path):
    raw = tmp_path / "raw.bin"
    raw.write_bytes(bytes(8 * 8))

    def mutate(f):
        del f["n_steps"]
        f.create_dataset("n_steps", shape=(8,), dtype="<i8", external=[(str(raw), 0, 64)])
    return mutate


def _virtual(other):
    def mutate(f):
        layout = h5py.VirtualLayout(shape=(8,), dtype="<i8")
        layout[:] = h5py.VirtualSource(str(other), "n_steps", shape=(8,))
        del f["n_steps"]
        f.create_virtual_dataset("n_steps", layout)
    return mutate


def _scaleoffset(f):
    del f["zeta"]
    f.create_dataset("zeta", data=np.zeros((8, 41)), chunks=(8, 41), scaleoffset=2)


def test_objects_that_are_not_the_files_own_datasets(tmp_path, hostile, small_result):
    other = tmp_path / "other.h5"
    other.write_bytes(open(small_result, "rb").read())
    expect(hostile(_group, name="group.h5"), "'extra' is not a dataset; a result file is a flat group of datasets")
    expect(hostile(_external_storage(tmp_path), name="ext.h5"), "'n_steps' stores its data in external files")
    expect(hostile(_virtual(other), name="virtual.h5"), "'n_steps' is a virtual dataset")
    expect(hostile(_scaleoffset, name="so.h5"),
           "'zeta' uses HDF5 filter 6; hmco writes only shuffle (2), deflate (1) and Fletcher-32 (3)")


# --- a config_toml that does not describe the data ----------------------------------------------

def _config_attr(f):
    v = f.attrs["config_toml"]
    return v.decode() if isinstance(v, bytes) else str(v)


def _replace_config(edit):
    def mutate(f):
        text = _config_attr(f)
        new = edit(text)
        assert new != text
        f.attrs["config_toml"] = new
    return mutate


def _seesaw_config(text):
    with h5py.File(hmco_testfiles.golden("seesaw_tiny"), "r") as f:
        return _config_attr(f)


# (id, edit of joystick_tiny's config_toml, fragment); test_load_checks_agree.py runs them too
CONFIG_EDITS = list(zip(
    ["seesaw_in_joystick", "replicates", "agent_name", "sweep_order", "seed", "max_updates", "rbf", "human",
     "streams", "kind", "type", "missing"], [
    (_seesaw_config, "does not match its own config_toml (study 'seesaw_tiny', scenario seesaw)"),
    (lambda t: t.replace("replicates = 8", "replicates = 4"), "dimension 'run' is 16 in the file but 8 by its config"),
    (lambda t: t.replace('name = "machine"', 'name = "robot"'),
     "param_name is [\"machine.theta\"] in the file but [\"robot.theta\"] by its config"),
    (lambda t: t.replace('"scenario.start" = ["fixed", "random"]', '"scenario.start" = ["random", "fixed"]'),
     "sweep axis 'start' is [\"fixed\", \"random\"] in the file but [\"random\", \"fixed\"] by its config"),
    (lambda t: t.replace("seed = 7", "seed = 8"), "root attribute 'seed' is 7 in the file but 8 by its config"),
    (lambda t: t.replace("max_updates = 40", "max_updates = 30"),
     "dimension 'update' is 41 in the file but 31 by its config"),
    (lambda t: t.replace('policy = "rotation"', 'policy = "rbf"').replace("rbf_grid = 1", "rbf_grid = 2"),
     "dimension 'param' is 1 in the file but 4 by its config"),
    (lambda t: t + '\n[human]\nadapt = "one_state"\n',
     "the file lacks the adapting human's variables (human_kp) that its config's adapting human has"),
    (lambda t: t.replace('streams = "paired"', 'streams = "independent"'),
     "root attribute 'streams' is 'paired' in the file but 'independent' by its config"),
    # A scenario this reader does not know is a plugin's, whose parameter layout is the file's
    # (hmco.study_match): refused when the config's agents do not own the file's parameters.
    (lambda t: t.replace('kind = "joystick"', 'kind = "bandit"').replace('name = "machine"', 'name = "m2"'),
     "has agent 'm2', which no parameter of the file (param_name) belongs to"),
    (lambda t: t.replace("max_updates = 40", 'max_updates = "40"'), "'learning.max_updates' is not an integer"),
    (lambda t: t.replace("[learning]", "[learning_]"), "lacks 'learning.max_updates'"),
]))


@pytest.mark.parametrize("edit, fragment", [c[1] for c in CONFIG_EDITS], ids=[c[0] for c in CONFIG_EDITS])
def test_a_config_that_does_not_describe_the_data(hostile, sweep_result, edit, fragment):
    expect(hostile(_replace_config(edit), good=sweep_result), fragment)


def test_the_golden_files_match_their_configs():
    for name in ("joystick_fail", "joystick_tiny", "seesaw_tiny", "seesaw_duo_tiny"):
        ds = hmco.load(hmco_testfiles.golden(name))
        assert ds.hmco.config["study"]["name"] == name
