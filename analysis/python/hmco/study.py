"""Running studies from Python: hmco.Study (load, validate, plan) and hmco.run (run into a result file).

    study = hmco.Study.from_file("studies/thesis/<study>.toml", set={"study.replicates": 20})
    print(study.plan())                          # `hmco plan`'s text; .cells, .runs, .env_steps_bound, ...
    ds = hmco.run(study, threads=0, out="b10.h5")  # xarray.Dataset of the file (out=None: a temporary one)
    ds = hmco.run({"scenario": {"kind": KIND}, "study": {"replicates": 5}})   # a dict is a study too

Everything goes through the native module hmco._core (studies/python), which runs the CLI's own
code: the same validation and messages (hmco.ConfigError, hmco.UsageError, hmco.RunError), and the
same result file as `hmco run` with that config and seed, with its guarantees — the output's lock,
the journal OUT.h5.partial, the atomic publish, no existing file replaced without overwrite=True,
never the study file or another output's working file as out= (not even with overwrite=True),
resume=True to continue an interrupted run. Numbers out of range raise hmco.UsageError naming the
argument and its range, as the CLI's options do. The GIL is released while the engine runs. Ctrl-C stops
the study as SIGINT stops `hmco run` (the finished runs stay in the journal) and then raises
KeyboardInterrupt, with a note saying how to resume.

set= takes {key: value} as `--set key=value` (values in Python: 20, 0.5, "random", [0, 90]) and
seed= is `--seed`. plugins= (a list of paths) loads scenario plugins as `hmco --plugin` does, and
so does the environment variable HMCO_PLUGINS; a plugin loads before the first study of the
process (hmco.UsageError after it), so give plugins= to the first hmco.Study or hmco.run:

    study = hmco.Study.from_file("reach.toml", plugins=["build/libhmco_reach.so"])
    ds = hmco.run(study)              # hmco.load of its file needs no plugin

 The module is looked up as hmco._core, or at the path in the environment
variable HMCO_CORE (ctest points each build's tests at its own build).
"""
from __future__ import annotations

import importlib.util
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Mapping

from . import toml_write
from .errors import ConfigError, RunError, UsageError  # noqa: F401  (re-exported by hmco)

_HOW_TO_BUILD = ("hmco's native module hmco._core is not built: install python3-dev and pybind11-dev "
                 "(bash .ci/setup does) and build it (cmake --preset release && cmake --build --preset release; "
                 "it is copied to analysis/python/hmco/), or cmake --install the build")
_core_module = None


def _core():
    global _core_module
    if _core_module is None:
        path = os.environ.get("HMCO_CORE")
        try:
            if path:
                spec = importlib.util.spec_from_file_location("hmco._core", path)
                if spec is None or not os.path.isfile(path):
                    raise ImportError(f"HMCO_CORE={path}: no such module file")
                module = importlib.util.module_from_spec(spec)
                spec.loader.exec_module(module)
                sys.modules["hmco._core"] = module
            else:
                from . import _core as module
        except ImportError as e:
            raise ImportError(f"{_HOW_TO_BUILD} ({e})") from e
        _core_module = module
    return _core_module


def native_available() -> bool:
    """True when hmco._core can be imported (hmco.run, hmco.Study and hmco.keys need it)."""
    try:
        _core()
        return True
    except ImportError:
        return False


def engine_version() -> str:
    """The engine's version (hmco --version); equals hmco.__version__ for a consistent build."""
    return _core().__version__


def _plugin_paths(plugins) -> tuple:
    if isinstance(plugins, (str, os.PathLike)):
        raise TypeError("plugins must be a list of paths, not one path")
    return tuple(os.fspath(p) for p in (plugins or ()))


def _native(plugins=()):
    """hmco._core with HMCO_PLUGINS and `plugins` loaded (each once; hmco.UsageError if refused)."""
    core = _core()
    core.load_plugins(list(_plugin_paths(plugins)))
    return core


def keys(plugins=None) -> list[dict]:
    """Every config key as `hmco keys` shows it: dicts with key, type, unit, default, allowed, meaning."""
    return _native(plugins).keys()


def _overrides(set, seed) -> list[str]:
    if set is None:
        items = []
    elif isinstance(set, str):
        items = [set]
    elif isinstance(set, Mapping):
        items = [toml_write.override(k, v) for k, v in set.items()]
    else:
        items = list(set)  # "key=value" strings, as on the command line
    if seed is not None:
        if isinstance(seed, bool) or not isinstance(seed, int):
            raise TypeError(f"seed must be an int, not {type(seed).__name__}")
        items.append(f"study.seed={seed}")  # what `hmco run --seed` does
    return items


class Plan(str):
    """`hmco plan`'s text, with its numbers: cells, replicates, runs, env_steps_bound, and the
    memory_bytes / disk_bytes bounds of a run with the default threads and lanes."""

    def __new__(cls, text: str, numbers: dict):
        self = super().__new__(cls, text)
        for k, v in numbers.items():
            setattr(self, k, v)
        return self


class Study:
    """A validated, expanded study: a study file or a dict (or TOML text), with overrides.

    Construction validates everything `hmco run` does before any work (hmco.ConfigError naming the
    key). The study is read again from its source when it runs, like `hmco run STUDY.toml`.
    """

    def __init__(self, source, *, set=None, seed=None, name: str = "study", plugins=None):
        self._plugins = _plugin_paths(plugins)
        if isinstance(source, Study):
            self._path, self._text = source._path, source._text
            self._overrides = source._overrides + _overrides(set, seed)
            self._plugins = source._plugins + self._plugins
        elif isinstance(source, Mapping):
            self._path, self._text = name, toml_write.dumps(source)
            self._overrides = _overrides(set, seed)
        elif isinstance(source, (str, os.PathLike)):
            self._path, self._text = os.fspath(source), ""
            self._overrides = _overrides(set, seed)
        else:
            raise TypeError(f"a study is a file path, a dict or a hmco.Study, not {type(source).__name__}")
        self._native = _native(self._plugins).load_study(self._path, self._text, self._overrides)

    @classmethod
    def from_file(cls, path, *, set=None, seed=None, plugins=None) -> "Study":
        return cls(os.fspath(path), set=set, seed=seed, plugins=plugins)

    @classmethod
    def from_dict(cls, config: Mapping, *, set=None, seed=None, name: str = "study", plugins=None) -> "Study":
        """`name` is the default study.name (a file's stem for a file)."""
        return cls(config, set=set, seed=seed, name=name, plugins=plugins)

    @classmethod
    def from_toml(cls, text: str, *, set=None, seed=None, name: str = "study", plugins=None) -> "Study":
        self = cls.__new__(cls)
        self._path, self._text, self._overrides = name, text, _overrides(set, seed)
        self._plugins = _plugin_paths(plugins)
        if not text:
            raise ConfigError("config: the study text is empty", "")
        self._native = _native(self._plugins).load_study(self._path, self._text, self._overrides)
        return self

    def with_overrides(self, *, set=None, seed=None) -> "Study":
        return Study(self, set=set, seed=seed)

    name = property(lambda self: self._native.name)
    runs = property(lambda self: self._native.runs)
    cells = property(lambda self: self._native.cells)
    replicates = property(lambda self: self._native.replicates)
    seed = property(lambda self: self._native.seed)
    param_names = property(lambda self: self._native.param_names)
    config_toml = property(lambda self: self._native.config_toml, doc="the resolved config, as in the result file")

    def plan(self, directory=None) -> Plan:
        """What `hmco plan` prints; the disk check is against `directory` (default: the working one)."""
        where = os.fspath(directory) if directory is not None else _core().working_directory()
        return Plan(self._native.plan_text(where), self._native.plan_numbers())

    def _expression(self) -> str:
        # How the user would write this study again, for the resume hint and the lock's owner.
        if self._text:
            return f"<the same study ({self.name})>"
        extra = f", set={self._overrides!r}" if self._overrides else ""
        extra += f", plugins={list(self._plugins)!r}" if self._plugins else ""
        return f"hmco.Study.from_file({self._path!r}{extra})"

    def __repr__(self) -> str:
        return f"<hmco.Study {self.name}: {self.cells} cells × {self.replicates} replicates = {self.runs} runs>"


def _progress_bar(study: Study, show):
    """(callback, close) for the native run: a tqdm bar, or None when off or tqdm is missing."""
    if show is None:
        show = sys.stderr is not None and hasattr(sys.stderr, "isatty") and sys.stderr.isatty()
    if not show:
        return None, lambda: None
    try:
        from tqdm import tqdm
    except ImportError:
        return None, lambda: None
    bar = tqdm(total=study.runs, unit="run", desc=study.name, file=sys.stderr, dynamic_ncols=True)
    start = time.monotonic()

    def update(done, steps, final):
        bar.n = done
        elapsed = time.monotonic() - start
        if elapsed > 0:
            bar.set_postfix_str(f"{steps / elapsed:.3g} env-steps/s", refresh=False)
        bar.refresh()

    return update, bar.close


def _strip_prefix(message: str) -> str:
    return "\n".join(line.removeprefix("hmco run: ") for line in message.split("\n"))


def run(study, *, out=None, threads: int = 0, lanes: int = 0, overwrite: bool = False, resume: bool = False,
        progress=None, set=None, seed=None, checkpoint_seconds: float = 5.0, checkpoint_runs: int = 1000,
        ignore_resource_limits: bool = False, plugins=None):
    """Run `study` (a hmco.Study, a dict or a study file) like `hmco run` and return hmco.load of the file.

    out: the result file (None: a temporary file, deleted once loaded). threads / lanes: 0 =
    automatic. overwrite / resume: as --overwrite / --resume. progress: a tqdm bar on stderr; None =
    when stderr is a terminal. set / seed: as --set / --seed. checkpoint_seconds / checkpoint_runs /
    ignore_resource_limits: as the options of those names. plugins: scenario plugins to load first
    (module docstring), as --plugin.
    """
    for name, flag in (("overwrite", overwrite), ("resume", resume), ("ignore_resource_limits", ignore_resource_limits)):
        if not isinstance(flag, bool):  # overwrite="no" must not mean True
            raise TypeError(f"{name} must be True or False, not {type(flag).__name__}")
    if not isinstance(study, Study) or set is not None or seed is not None or plugins:
        study = Study(study, set=set, seed=seed, plugins=plugins)
    temporary = None
    if out is None:
        if resume:
            raise UsageError("resume=True needs out=, the result file of the interrupted run")
        temporary = tempfile.mkdtemp(prefix="hmco-run-")
        out = os.path.join(temporary, study.name + ".h5")
    out = os.fspath(out)
    call = f"hmco.run({study._expression()}, out={out!r}"
    callback, close = _progress_bar(study, progress)
    try:
        result = _core().run(study._path, study._text, study._overrides, out, threads, lanes, overwrite, resume,
                             checkpoint_seconds, checkpoint_runs, ignore_resource_limits, callback is None,
                             f"{sys.executable}: {call})", f"{call}, resume=True)", callback)
    finally:
        close()
    message = "\n".join(_strip_prefix(m) for m in result.messages)
    if result.pending is not None:  # Ctrl-C (or the callback raised): the journal is safe, say how to go on
        error = result.pending
        if message:
            error.add_note(message)
        raise error
    if result.code == 0:
        if message and callback is not None:
            print(message, file=sys.stderr)
        from .io import load
        ds = load(out, lazy=not temporary)  # a temporary file is read whole, then deleted
        if temporary:
            shutil.rmtree(temporary, ignore_errors=True)
        return ds
    if temporary and result.code == 2:  # refused before anything was written
        shutil.rmtree(temporary, ignore_errors=True)
    if result.code == 130:
        raise KeyboardInterrupt(message)
    raise (UsageError if result.code == 2 else RunError)(message)
