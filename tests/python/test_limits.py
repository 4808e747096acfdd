"""The study limits (engine/limits.hpp) in Python: hmco.limits is generated from the C++ table and
must equal it; hmco.load accepts a file at the limits and refuses one past them, before reading
what it claims; and a study at the agent and parameter limits runs through hmco.run (its journal,
then its result file) and loads back, while one past each limit is refused by validation naming
the key and the range."""
import os

import numpy as np
import pytest

import hmco
from hmco import limits
import hmco_testfiles
from python_study_files import needs_core

# The messages below are the Python checks' (the C++ ones refuse the same files: test_load_checks_agree.py).
pytestmark = pytest.mark.usefixtures("python_checks")

h5py = pytest.importorskip("h5py")
pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")


def _core():
    from hmco.study import _core as core
    return core()


@needs_core
def test_the_module_is_generated_from_the_cpp_table():
    path = os.path.join(os.path.dirname(limits.__file__), "limits.py")
    with open(path) as f:
        text = f.read()
    assert text == _core().limits_module(), (
        "analysis/python/hmco/limits.py is stale: regenerate it as its docstring says")
    for row in _core().limits():
        assert limits.LIMITS[row["name"]] == (row["max"], row["dimension"], row["meaning"]), row
        assert getattr(limits, "MAX_" + row["name"].upper()) == row["max"]
    assert set(limits.DIMENSION_MAX) == set(hmco.io.DIMENSIONS)


def test_toml_limits_are_the_tables():
    from hmco import toml_limits
    assert (toml_limits.MAX_TEXT_BYTES, toml_limits.MAX_KEY_PARTS, toml_limits.MAX_NESTING) == (
        limits.MAX_TEXT_BYTES, limits.MAX_KEY_PARTS, limits.MAX_NESTING)


def _set_dimension(f, dim, n):
    """Dimension scale `dim` replaced by an (unallocated, chunked) int64 dataset of length n."""
    if dim in f:
        del f[dim]
    f.create_dataset(dim, shape=(n,), dtype="i8", chunks=(1024,)).make_scale(dim)


def _load_error(path):
    with pytest.raises(hmco.FormatError) as e:
        hmco.load(path)
    return str(e.value)


@pytest.mark.parametrize("dim", sorted(limits.DIMENSION_MAX))
def test_load_refuses_each_dimension_past_its_limit_before_reading_it(tmp_path, dim):
    good = hmco_testfiles.golden("joystick_fail")
    n = limits.DIMENSION_MAX[dim]
    past = hmco_testfiles.variant(good, tmp_path / "past.h5", lambda f: _set_dimension(f, dim, n + 1))
    msg = _load_error(past)
    assert f"dimension '{dim}' has length {n + 1}, allowed at most {n}" in msg, msg
    # At the limit the length itself is accepted: the edited file then fails elsewhere, or, where the
    # dimension is too long to hold (1e12 runs or episodes), before anything of its size is read.
    at = hmco_testfiles.variant(good, tmp_path / "at.h5", lambda f: _set_dimension(f, dim, n))
    # hmco.load is lazy: what it must hold is what its checks hold (hmco.memory.check_bytes).
    need = hmco.memory.check_bytes({"run": 8, "update": 41, "param": 1, "cell": 1, "agent": 1, dim: n})
    if need < (1 << 30) or need <= (hmco.io._available_memory() or need):
        assert "allowed at most" not in _load_error(at)
    else:
        with pytest.raises(MemoryError, match=r"at\.h5: holding its \d+ runs in memory needs \d+ bytes"):
            hmco.load(at)


def test_load_refuses_other_values_past_the_limits(tmp_path, hostile):
    def attr(name, value):
        return lambda f: f.attrs.__setitem__(name, value)
    msg = _load_error(hostile(attr("replicates", np.int32(limits.MAX_REPLICATES + 1))))
    assert f"allowed [1, {limits.MAX_REPLICATES}]" in msg, msg
    msg = _load_error(hostile(attr("sweep_axes", " ".join(f"a{i}" for i in range(limits.MAX_SWEEP_AXES + 1)))))
    assert f"allowed at most {limits.MAX_SWEEP_AXES}" in msg, msg
    msg = _load_error(hostile(attr("study_name", "s" * (limits.MAX_NAME_LENGTH + 1))))
    assert f"'study_name' has {limits.MAX_NAME_LENGTH + 1} bytes, allowed at most {limits.MAX_NAME_LENGTH}" in msg
    msg = _load_error(hostile(attr("command_line", "c" * (limits.MAX_TEXT_BYTES + 1))))
    assert f"'command_line' has {limits.MAX_TEXT_BYTES + 1} bytes" in msg, msg

    def long_agent(f):
        hmco_testfiles.replace_dataset(f, "agent_name", np.array(["a" * (limits.MAX_NAME_LENGTH + 1)], dtype=object),
                                       dims=("agent",), dtype=h5py.string_dtype())
    msg = _load_error(hostile(long_agent))
    assert f"a name of {limits.MAX_NAME_LENGTH + 1} bytes, allowed at most {limits.MAX_NAME_LENGTH}" in msg, msg


def _agents_study(n, name_length=0):
    names = [f"m{i}" for i in range(n)]
    if name_length:
        names = ["a" * (name_length - len(x)) + x for x in names]
    text = ('[study]\nname = "limits"\n[scenario]\nkind = "joystick"\nhorizon = 1\n'
            "[learning]\nmax_updates = 1\nsync = true\nn_min = 2\nn_max = 2\n")
    return text + "".join(f'[[agents]]\nname = "{x}"\n' for x in names)


@needs_core
def test_a_study_at_the_agent_and_parameter_limits_runs_and_loads_back(tmp_path):
    study = hmco.Study.from_toml(_agents_study(limits.MAX_AGENTS, name_length=limits.MAX_NAME_LENGTH))
    ds = hmco.run(study, out=tmp_path / "limits.h5", threads=1, lanes=1, progress=False)
    assert ds.sizes["agent"] == limits.MAX_AGENTS and ds.sizes["param"] == limits.MAX_PARAMS
    assert all(len(str(a)) == limits.MAX_NAME_LENGTH for a in ds["agent_name"].values)
    assert int(ds["status"].values[0]) >= 0
    assert not os.path.exists(tmp_path / "limits.h5.partial")


_JOYSTICK = '[scenario]\nkind = "joystick"\n'


def _axes(n):
    """n one-value sweep axes: the sigma of agents m0 .. m(n-1)."""
    return "[sweep]\n" + "".join(f'"agents.m{i}.sigma" = [0.5]\n' for i in range(n))


@needs_core
@pytest.mark.parametrize("text, overrides, fragments", [
    (_JOYSTICK, {"study.replicates": limits.MAX_REPLICATES + 1}, ["study.replicates = 10000001", "allowed [1, 1e7]"]),
    (_JOYSTICK, {"learning.max_updates": limits.MAX_UPDATES + 1},
     ["learning.max_updates = 100001", "allowed [1, 100000]"]),
    (_JOYSTICK, {"learning.max_episodes": limits.MAX_EPISODES + 1},
     ["learning.max_episodes = 1000000000001", "allowed [1, 1e12]"]),
    (_agents_study(limits.MAX_AGENTS + 1), {}, ["agents: 4097 agents", "allowed at most 4096"]),
    (_agents_study(1, name_length=limits.MAX_NAME_LENGTH + 1), {},
     ["agents[0].name", "101 characters long", "1 to 100 characters"]),
    (_agents_study(limits.MAX_SWEEP_AXES + 1) + _axes(limits.MAX_SWEEP_AXES + 1), {},
     ["sweep has 65 axes", "allowed at most 64"]),
], ids=["replicates", "max_updates", "max_episodes", "agents", "name_length", "sweep_axes"])
def test_validation_one_past_each_limit_names_the_key_and_range(text, overrides, fragments):
    with pytest.raises(hmco.ConfigError) as e:
        hmco.Study.from_toml(text, set=overrides)
    for f in fragments:
        assert f in str(e.value), str(e.value)


@needs_core
def test_validation_accepts_each_limit():
    hmco.Study.from_toml(_JOYSTICK, set={"study.replicates": limits.MAX_REPLICATES,
                                         "learning.max_updates": limits.MAX_UPDATES,
                                         "learning.max_episodes": limits.MAX_EPISODES})
    study = hmco.Study.from_toml(_agents_study(limits.MAX_SWEEP_AXES) + _axes(limits.MAX_SWEEP_AXES))
    assert study.cells == 1
