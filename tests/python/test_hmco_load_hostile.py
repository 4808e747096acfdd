"""hmco.load on hostile result files of schema 2: every one ends in hmco.FormatError naming the path
and the problem (never IndexError / KeyError / a crash / a hang), except the few harmless changes
that must load unchanged.

Files: conftest.py's schema-2 versions of the golden files and `hostile(mutate)` variants, changed
with h5py and re-stamped so that the change reaches the schema checks behind the checksum.
"""
import os
import shutil

import numpy as np
import pytest

h5py = pytest.importorskip("h5py")
xr = pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")

import hmco  # noqa: E402  (conftest.py puts analysis/python on sys.path)
import hmco_testfiles  # noqa: E402
from hmco import io as hio  # noqa: E402

# The messages below are the Python checks' (the C++ ones refuse the same files: test_load_checks_agree.py).
pytestmark = pytest.mark.usefixtures("python_checks")


def expect(path, *fragments, **load_kwargs):
    """hmco.load(path) raises FormatError whose message starts with the path and holds every fragment:
    when it opens the file, or, for a value checked when it is read (hmco.run_blocks; which faults
    open and are refused when read: test_hmco_load_lazy_checks.py), when the Dataset is read."""
    with pytest.raises(hmco.FormatError) as e:
        hmco.load(path, **load_kwargs).load()
    msg = str(e.value)
    assert msg.startswith(str(path)), msg
    for f in fragments:
        assert f in msg, msg
    assert isinstance(e.value, ValueError)
    return msg


def assert_same_data(a, b):
    a, b = a.copy(), b.copy()
    a.attrs.pop("path")
    b.attrs.pop("path")
    xr.testing.assert_identical(a, b)


@pytest.fixture(scope="module")
def small_ds(small_result):
    return hmco.load(small_result)


@pytest.fixture(scope="module")
def sweep_ds(sweep_result):
    return hmco.load(sweep_result)


def test_schema2_files_load(small_ds, sweep_ds):
    assert small_ds.attrs["hmco_schema_version"] == 2 and sweep_ds.attrs["hmco_schema_version"] == 2
    assert sweep_ds.sizes["cell"] == 2 and list(sweep_ds["start_run"].values[[0, 15]]) == ["fixed", "random"]


# --- 1. the checksum ----------------------------------------------------------------------------

def test_random_byte_flips(tmp_path, small_result, small_ds):
    """300 random single-byte changes plus every byte of the block's text, its first NUL and the
    start of HDF5's data: each is a FormatError, except one inside the NUL padding after the text
    (not covered by the checksum), which must load the very same data."""
    data = open(small_result, "rb").read()
    text_end = data.index(b"\0")
    rng = np.random.default_rng(20261215)
    offsets = rng.integers(0, len(data), 300).tolist()
    offsets += list(range(text_end + 1)) + [511, 512, 513, 520, len(data) - 1]
    padding = [o for o in range(text_end + 1, 512)]
    offsets += rng.choice(padding, 3, replace=False).tolist()
    p = tmp_path / "flipped.h5"
    fine = 0
    for off in offsets:
        b = bytearray(data)
        b[off] = (b[off] + int(rng.integers(1, 256))) % 256
        p.write_bytes(bytes(b))
        if text_end < off < 512:
            assert_same_data(hmco.load(p), small_ds)
            fine += 1
        else:
            expect(p)
    assert fine >= 3


@pytest.mark.parametrize("variable", ["theta", "grad", "sigma", "status", "n_updates"])
def test_fletcher32_catches_a_changed_chunk_without_the_checksum(tmp_path, small_result, variable):
    data = bytearray(open(small_result, "rb").read())
    with h5py.File(small_result, "r") as f:
        assert f[variable].fletcher32
        info = f[variable].id.get_chunk_info(0)
        _, raw = f[variable].id.read_direct_chunk((0,) * f[variable].ndim)
        at = f.userblock_size + info.byte_offset  # chunk addresses count from HDF5's base address
    assert bytes(data[at:at + info.size]) == raw
    data[at + len(raw) // 2] ^= 0x20
    p = tmp_path / "chunk.h5"
    p.write_bytes(bytes(data))
    expect(p, "checksum mismatch")
    expect(p, verify_checksum=False)


@pytest.mark.parametrize("keep", [0, 7, 8, 100, 511, 512, 513, 4096, -1000, -1])
def test_truncated(tmp_path, small_result, keep):
    data = open(small_result, "rb").read()
    p = tmp_path / "truncated.h5"
    p.write_bytes(data[:keep] if keep >= 0 else data[:len(data) + keep])
    if keep == 0:
        expect(p, "empty file")
    elif 0 < keep < 512:
        expect(p, f"the file has {keep} bytes, fewer than its 512-byte HMCO-RESULT block (truncated)")
    else:
        expect(p, "truncated or appended to")


@pytest.mark.parametrize("extra", [b"\0", b"x" * 4096, b"\0" * (1 << 20)], ids=["1_byte", "4_KiB", "1_MiB"])
def test_appended(tmp_path, small_result, extra):
    p = tmp_path / "appended.h5"
    p.write_bytes(open(small_result, "rb").read() + extra)
    expect(p, "truncated or appended to")


@pytest.mark.parametrize("body", [b"", b"\x01\x00\x00\x00" * 300], ids=["magic_only", "with_records"])
def test_journal_of_an_unfinished_run(tmp_path, body):
    p = tmp_path / "OUT.h5.partial"
    p.write_bytes(b"HMCOJRNL" + body)
    for kwargs in ({}, {"verify_checksum": False}):
        expect(p, "journal of an unfinished", "hmco summarize", "hmco run ... --resume", **kwargs)


def test_plain_hdf5_file(tmp_path, small_result):
    p = tmp_path / "plain.h5"
    with h5py.File(p, "w") as f:
        f.attrs["hmco_schema_version"] = np.int32(2)
        f["theta"] = np.zeros((1, 1, 1))
    expect(p, "not an hmco result file of schema 2")
    q = tmp_path / "blank_block.h5"  # a user block, but not hmco's
    with h5py.File(q, "w", userblock_size=512) as f:
        f.attrs["hmco_schema_version"] = np.int32(2)
    expect(q, "not an hmco result file of schema 2")


def test_not_a_result_file(tmp_path):
    p = tmp_path / "text.h5"
    p.write_bytes(b"hello\n" * 200)
    expect(p, "not an hmco result file", "not an HDF5 file")
    expect(tmp_path / "missing.h5", "no such file")
    expect(tmp_path, "not a regular file")
    fifo = tmp_path / "fifo.h5"
    os.mkfifo(fifo)
    expect(fifo, "not a regular file")  # and no wait for a writer


def _restamp_text(path, text):
    with open(path, "r+b") as f:
        f.write(text.ljust(512, b"\0"))


@pytest.mark.parametrize("how", ["upper_hex", "size_leading_zero", "size_plus", "no_newline", "extra_line",
                                 "short_crc", "nul_inside", "magic_case"])
def test_damaged_block(tmp_path, small_result, how):
    p = tmp_path / "block.h5"
    shutil.copy(small_result, p)
    size, crc = os.path.getsize(p), hmco_testfiles.file_crc(p)
    good = hmco_testfiles.block_text(crc, size)
    text = {
        "upper_hex": good.replace(b"%08x" % crc, b"%08X" % crc),
        "size_leading_zero": good.replace(b"size %d" % size, b"size 0%d" % size),
        "size_plus": good.replace(b"size %d" % size, b"size +%d" % size),
        "no_newline": good[:-1],
        "extra_line": good + b"more\n",
        "short_crc": good.replace(b"crc32 %08x" % crc, b"crc32 %07x" % (crc & 0xFFFFFFF)),
        "nul_inside": good[:20] + b"\0" + good[21:],
        "magic_case": good.replace(b"HMCO-RESULT", b"HMCO-Result"),
    }[how]
    if how == "upper_hex" and text == good:
        pytest.skip("this CRC has no hex letters")
    _restamp_text(p, text)
    if how == "magic_case":
        expect(p, "an HDF5 file without hmco's HMCO-RESULT checksum block", "not an hmco result file of schema 2")
    else:
        expect(p, "the HMCO-RESULT block at the file's start is damaged")


def test_recorded_size_and_crc(tmp_path, small_result):
    p = tmp_path / "block.h5"
    shutil.copy(small_result, p)
    size, crc = os.path.getsize(p), hmco_testfiles.file_crc(p)
    _restamp_text(p, hmco_testfiles.block_text(crc, size + 1))
    expect(p, f"the file has {size} bytes but was written with {size + 1}")
    _restamp_text(p, hmco_testfiles.block_text(crc ^ 1, size))
    expect(p, "checksum mismatch", "damaged or modified after hmco wrote it")


def test_modified_after_writing(tmp_path, small_result, small_ds):
    """A change with h5py and no new stamp: a checksum mismatch, although the schema would accept it."""
    p = tmp_path / "modified.h5"
    shutil.copy(small_result, p)
    with h5py.File(p, "r+") as f:
        f["status"][0] = 1
    expect(p, "checksum mismatch")
    ds = hmco.load(p, verify_checksum=False)
    assert ds["status"].values[0] == 1 and ds["status_label"].values[0] == "max_updates"


# --- 2. the schema ------------------------------------------------------------------------------

def _set(name, index, value):
    def mutate(f):
        f[name][index] = value
    return mutate


def _attr(name, key, value):
    def mutate(f):
        obj = f if name == "/" else f[name]
        if value is None:
            del obj.attrs[key]
        else:
            obj.attrs[key] = value
    return mutate


def _replace(name, make, dims):
    def mutate(f):
        hmco_testfiles.replace_dataset(f, name, make(f), dims)
    return mutate


def _delete(name):
    def mutate(f):
        del f[name]
    return mutate


def _both(*mutations):
    def mutate(f):
        for m in mutations:
            m(f)
    return mutate


def _link(kind):
    def mutate(f):
        f["extra"] = h5py.ExternalLink("/etc/hostname", "/x") if kind == "external" else h5py.SoftLink("/theta")
    return mutate


def _episode_return(f):
    f.create_dataset("episode_return", data=np.zeros((8, 3)))


RUN3 = ("run", "update", "param")
# (id, mutation of joystick_fail: 8 runs, 1 cell, 8 replicates, 41 rows, n_updates 3, fragments)
SMALL_CASES = [
    ("status_7", _set("status", 2, 7), ["variable 'status' holds 7 at run 2", "outside the flag values"]),
    ("status_-2", _set("status", 0, -2), ["variable 'status' holds -2 at run 0"]),
    ("status_int32", _replace("status", lambda f: f["status"][()].astype(np.int32), ["run"]),
     ["variable 'status' has element type int32, expected int8"]),
    ("replicate", _set("replicate", 2, 9), ["variable 'replicate' is 9 at run 2", "run % replicates"]),
    ("cell", _set("_nc4_non_coord_cell", 4, 1), ["variable 'cell' is 1 at run 4", "run // replicates"]),
    ("n_updates_41", _set("n_updates", 1, 41), ["variable 'n_updates' is 41 at run 1, outside 0..40"]),
    ("n_updates_-1", _set("n_updates", 1, -1), ["variable 'n_updates' is -1 at run 1, outside 0..40"]),
    ("n_updates_huge", _set("n_updates", 1, 2**31 - 1), ["variable 'n_updates' is 2147483647 at run 1"]),
    ("n_steps", _set("n_steps", 0, -1), ["variable 'n_steps' is -1 at run 0, negative"]),
    ("n_episodes", _set("n_episodes", 3, -5), ["variable 'n_episodes' is -5 at run 3, negative"]),
    ("n_skipped_loops", _set("n_skipped_loops", 7, -1), ["variable 'n_skipped_loops' is -1 at run 7"]),
    ("theta_nan", _set("theta", (4, 2, 0), np.nan), ["variable 'theta' is not finite at run 4, update 2"]),
    ("theta_inf", _set("theta", (4, 0, 0), np.inf), ["variable 'theta' is not finite at run 4, update 0"]),
    ("theta_after_n", _set("theta", (4, 10, 0), 1.0),
     ["variable 'theta' holds values at run 4, update 10, after n_updates = 3"]),
    ("grad_after_n_updates", _set("grad", (4, 10, 0), 1.0),
     ["variable 'grad' holds values at run 4, update 10, after n_updates = 3 (must be NaN)"]),
    ("sigma_after_n_updates", _set("sigma", (2, 40, 0), 0.5), ["variable 'sigma' holds values at run 2, update 40"]),
    ("return_mean_after_n_updates", _set("return_mean", (1, 4), 0.0), ["variable 'return_mean' holds values at run 1"]),
    ("n_loop_episodes_after_n_updates", _set("n_loop_episodes", (0, 5), 2),
     ["variable 'n_loop_episodes' holds values at run 0, update 5, after n_updates = 3 (must be -1)"]),
    ("zeta_after_n_updates", _set("zeta", (3, 20), 1.0), ["variable 'zeta' holds values at run 3, update 20"]),
    ("theta_final_differs", lambda f: f["theta_final"].__setitem__((5, 0), f["theta_final"][5, 0] + 1e-12),
     ["variable 'theta_final' at run 5 differs from theta at update n_updates = 3"]),
    ("theta_final_nan", _set("theta_final", (5, 0), np.nan), ["variable 'theta_final' is not finite at run 5"]),
    ("theta_shape", _replace("theta", lambda f: np.zeros((8, 9, 1)), RUN3),
     ["variable 'theta' has shape (8, 9, 1), expected (8, 41, 1)"]),
    ("theta_int32", _replace("theta", lambda f: np.zeros((8, 41, 1), np.int32), RUN3),
     ["variable 'theta' has element type int32, expected float64"]),
    ("theta_float32", _replace("theta", lambda f: f["theta"][()].astype(np.float32), RUN3),
     ["variable 'theta' has element type float32, expected float64"]),
    ("theta_rank", _replace("theta", lambda f: f["theta"][()][:, :, 0], RUN3[:2]),
     ["variable 'theta' has shape (8, 41), expected (8, 41, 1)"]),
    ("cell_int64", _replace("_nc4_non_coord_cell", lambda f: f["_nc4_non_coord_cell"][()].astype(np.int64), ["run"]),
     ["variable 'cell' has element type int64, expected int32"]),
    ("n_steps_uint64", _replace("n_steps", lambda f: f["n_steps"][()].astype(np.uint64), ["run"]),
     ["variable 'n_steps' has element type uint64, expected int64"]),
    ("n_episodes_float", _replace("n_episodes", lambda f: f["n_episodes"][()].astype(np.float64), ["run"]),
     ["variable 'n_episodes' has element type float64, expected int64"]),
    ("param_name_ints", _replace("param_name", lambda f: np.zeros(1, np.int64), ["param"]),
     ["variable 'param_name' has element type int64, expected strings"]),
    ("theta_missing", _delete("theta"), ["lacks required variable(s): theta"]),
    ("zeta_missing", _delete("zeta"), ["lacks required variable(s): zeta"]),
    ("dimension_missing", _delete("agent"), ["dimension 'agent' is missing"]),
    ("dimension_values", _set("run", 2, 7), ["dimension 'run' holds 7 at index 2, expected 0..7"]),
    ("episode_return_without_episode", _episode_return, ["'episode_return' exists but dimension 'episode'"]),
    ("version_missing", _attr("/", "hmco_schema_version", None),
     ["not an hmco result file", "'hmco_schema_version' is missing"]),
    ("version_1", _attr("/", "hmco_schema_version", np.int32(1)), ["schema version 1, but this reader supports versions 2 to 3"]),
    ("version_text", _attr("/", "hmco_schema_version", "2"), ["'hmco_schema_version' is not one integer"]),
    ("replicates_3", _attr("/", "replicates", np.int32(3)), ["8 runs, but 1 cells × 3 replicates = 3"]),
    ("replicates_0", _attr("/", "replicates", np.int32(0)), ["'replicates' is 0, expected at least 1"]),
    ("replicates_missing", _attr("/", "replicates", None), ["root attribute 'replicates' is missing"]),
    ("flag_values", _attr("status", "flag_values", np.array([-1, 0, 1, 2, 3, 7], np.int8)), ["flag_values"]),
    ("flag_values_float", _attr("status", "flag_values", np.array([-1.0, 0, 1, 2, 3])), ["flag_values"]),
    ("flag_meanings_short", _attr("status", "flag_meanings", "pending converged"), ["flag_meanings"]),
    ("flag_meanings_renamed", _attr("status", "flag_meanings", "pending ok max_updates budget diverged"),
     ["flag_meanings"]),
    ("flag_meanings_missing", _attr("status", "flag_meanings", None), ["lacks its flag_values / flag_meanings"]),
    ("fill_value_theta_0", _attr("theta", "_FillValue", 0.0), ["variable 'theta' has _FillValue [0.0], expected nan"]),
    ("fill_value_missing", _attr("n_loop_episodes", "_FillValue", None),
     ["variable 'n_loop_episodes' lacks its _FillValue attribute"]),
    ("fill_value_status", _attr("status", "_FillValue", np.int8(-1)),
     ["variable 'status' has a _FillValue attribute"]),
    ("scale_factor", _attr("zeta", "scale_factor", 2.0), ["variable 'zeta' has attribute 'scale_factor'"]),
    ("add_offset", _attr("theta_final", "add_offset", 1.0), ["variable 'theta_final' has attribute 'add_offset'"]),
    ("unsigned", _attr("n_updates", "_Unsigned", "true"), ["variable 'n_updates' has attribute '_Unsigned'"]),
    ("time_units", _attr("n_steps", "units", "seconds"), ["variable 'n_steps' has units 'seconds', which the schema"]),
    ("units_on_count", _attr("n_episodes", "units", "1"), ["variable 'n_episodes' has units '1', which the schema"]),
    ("units_other", _attr("theta", "units", "m"), ["variable 'theta' has units 'm', expected 'engine units"]),
    ("external_link", _link("external"), ["'extra' is a ExternalLink"]),
    ("soft_link", _link("soft"), ["'extra' is a SoftLink"]),
    ("config_missing", _attr("/", "config_toml", None), ["root attribute 'config_toml' is missing"]),
    ("config_not_utf8", _attr("/", "config_toml", np.bytes_(b"[study]\nname = \"\xff\"\n")),
     ["root attribute 'config_toml' is not UTF-8 text"]),
]

SWEEP_CASES = [  # joystick_tiny: 16 runs, 2 cells, 8 replicates, sweep axis `start`
    ("cell_out_of_range", _set("_nc4_non_coord_cell", 3, 5), ["variable 'cell' is 5 at run 3"]),
    ("cell_negative", _set("_nc4_non_coord_cell", 12, -1), ["variable 'cell' is -1 at run 12"]),
    ("pending_cell_out_of_range", _both(_set("status", 3, -1), _set("_nc4_non_coord_cell", 3, 5)),
     ["variable 'cell' is 5 at pending run 3"]),
    ("pending_n_updates", _both(_set("status", 3, -1), _set("n_updates", 3, -7)),
     ["variable 'n_updates' is -7 at pending run 3"]),
    ("axis_missing", _attr("/", "sweep_axes", "start nope"), ["sweep axis 'nope'", "has no variable"]),
    ("axis_reserved", _attr("/", "sweep_axes", "theta"), ["sweep axis 'theta'", "reserved name"]),
    ("axis_twice", _attr("/", "sweep_axes", "start start"), ["sweep axis 'start'", "repeats"]),
    ("axis_shape", _replace("start", lambda f: np.array(["a", "b", "c"], dtype=object), None),
     ["sweep axis 'start' has shape (3,), expected (2,)"]),
    ("axis_config_key", _attr("start", "config_key", None), ["sweep axis 'start': attribute 'config_key' is missing"]),
    ("replicates_4", _attr("/", "replicates", np.int32(4)), ["16 runs, but 2 cells × 4 replicates = 8"]),
]


@pytest.mark.parametrize("mutate, fragments", [c[1:] for c in SMALL_CASES], ids=[c[0] for c in SMALL_CASES])
def test_hostile_value(hostile, mutate, fragments):
    p = hostile(mutate)
    expect(p, *fragments)
    expect(p, *fragments, verify_checksum=False)


@pytest.mark.parametrize("mutate, fragments", [c[1:] for c in SWEEP_CASES], ids=[c[0] for c in SWEEP_CASES])
def test_hostile_value_sweep(hostile, sweep_result, mutate, fragments):
    expect(hostile(mutate, good=sweep_result), *fragments)


def _pending(run):
    def mutate(f):
        for name in ("status", "_nc4_non_coord_cell", "replicate", "n_updates", "n_episodes", "n_steps",
                     "n_skipped_loops"):
            f[name][run] = -1
        for name in ("theta", "theta_final", "grad", "return_mean", "sigma", "zeta"):
            f[name][run] = np.nan
        f["n_loop_episodes"][run] = -1
    return mutate


def test_pending_run_of_a_shard_file(hostile, sweep_result):
    """A run not written (status -1, every value its fill): loads, and its per-run axis value is
    that of its cell run // replicates (cell(run) is -1: before, it silently took the last cell)."""
    ds = hmco.load(hostile(_pending(3), good=sweep_result))
    assert ds["status_label"].values[3] == "pending" and ds["cell"].values[3] == -1
    assert ds["start_run"].values[3] == "fixed"
    assert hmco.per_run(ds, "scenario.start")[3] == "fixed"
    assert list(hmco.per_cell(ds, "start")) == ["fixed", "random"]


# --- 3. config_toml -----------------------------------------------------------------------------

def _config(edit):
    def mutate(f):
        f.attrs["config_toml"] = edit(f.attrs["config_toml"])
    return mutate


def _key(parts):
    return ".".join(f"k{i}" for i in range(parts))


def test_config_deep_dotted_key(hostile):
    """50 000 dotted parts: tomllib alone would take minutes; the limit answers at once."""
    p = hostile(_config(lambda t: t + f"\n[extra]\n{_key(50_000)} = 1\n"))
    expect(p, "root attribute 'config_toml' exceeds a limit (dotted key parts)",
           "key has 50000 dotted parts, at most 16 allowed")


def test_config_deep_nesting(hostile):
    p = hostile(_config(lambda t: t + "\n[extra]\nx = " + "[" * 50_000 + "]" * 50_000 + "\n"))
    expect(p, "root attribute 'config_toml' exceeds a limit (nesting depth)", "nested 17 deep, at most 16 allowed")
    p = hostile(_config(lambda t: t + "\n[extra]\nx = " + "{ a = " * 17 + "1" + " }" * 17 + "\n"), name="inline.h5")
    expect(p, "nested 17 deep, at most 16 allowed")


def test_config_limits_are_inclusive(hostile):
    p = hostile(_config(lambda t: t + f"\n[extra]\n{_key(16)} = 1\nx = {'[' * 16}2{']' * 16}\n"
                                      '"a.b.c.d.e.f.g.h.i.j.k.l.m.n.o.p.q" = "r.s.t.u.v.w.x.y.z.0.1.2.3.4.5.6.7.8"\n'))
    ds = hmco.load(p)
    node = ds.hmco.config["extra"]
    for i in range(16):
        node = node[f"k{i}"]
    assert node == 1
    p = hostile(_config(lambda t: t + f"\n[extra]\n{_key(17)} = 1\n"), name="17.h5")
    expect(p, "key has 17 dotted parts, at most 16 allowed")
    p = hostile(_config(lambda t: t + f"\n[{_key(17)}]\n"), name="header.h5")
    expect(p, "key has 17 dotted parts, at most 16 allowed")
    p = hostile(_config(lambda t: t + f"\n[extra]\nx = {'[' * 17}2{']' * 17}\n"), name="17n.h5")
    expect(p, "nested 17 deep, at most 16 allowed")


def test_config_too_large(hostile):
    p = hostile(_config(lambda t: t + "\n#" + "x" * (16 * 1024 * 1024) + "\n"))
    expect(p, "root attribute 'config_toml' exceeds a limit (text size)", "at most 16777216 (16 MiB) allowed")


@pytest.mark.parametrize("edit, fragments", [
    (lambda t: t + "\n[study\n", ["'config_toml' is not valid TOML"]),
    (lambda t: t + '\n[extra]\ns = """never closed\n', ["'config_toml' is not valid TOML"]),
    (lambda t: t + "\n[study]\n", ["'config_toml' is not valid TOML"]),
], ids=["invalid", "unterminated", "table_twice"])
def test_config_invalid(hostile, edit, fragments):
    expect(hostile(_config(edit)), *fragments)


# --- cell indices -------------------------------------------------------------------------------

def test_cell_label_out_of_range(sweep_ds, sweep_result):
    assert hio.cell_label(sweep_ds, 1) == "start=random"
    assert hio.cell_label(sweep_ds, np.int64(0)) == "start=fixed"
    for c in (2, -1, 10**9):
        with pytest.raises(hio.CellIndexError) as e:
            hio.cell_label(sweep_ds, c)
        assert isinstance(e.value, IndexError)
        assert str(e.value) == f"{sweep_result}: cell {c} is out of range: the file has cells 0..1"
    with pytest.raises(TypeError, match="cell index must be an integer"):
        hio.cell_label(sweep_ds, 1.0)


def test_per_run_with_a_cell_out_of_range(sweep_ds):
    ds = sweep_ds.copy(deep=True)
    ds["cell"].values[5] = 7
    for f in (hmco.per_run, hmco.per_cell):
        with pytest.raises(hio.CellIndexError, match="run 5 has cell 7, out of range: the file has cells 0..1"):
            f(ds, "start")
