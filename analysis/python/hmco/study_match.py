"""A result file against the study its own config_toml describes (hmco.load).

The checksum says the bytes are the ones that were stamped, the schema checks say the file is
well-formed; this says its structure is the one hmco's writer gives the study of its stored config,
so a file whose config_toml was replaced (another scenario's config, a replicate count that
disagrees with the data) is refused instead of read under the wrong config. The C++ readers check
the same facts against the study the config loads to (analysis/results/study_match.hpp); the rules
are those of analysis/results/FORMAT.md:

* dimensions: run = cells × study.replicates; cell = the product of the [sweep] axes' lengths;
  update = max over cells of 1 + learning.max_updates × (1 if learning.sync or one agent, else the
  number of agents); param and agent from [[agents]]; episode only with record.episodes, of length
  max(1, max over cells of learning.max_episodes, or min(that, (update_c − 1)·learning.n_max) with
  learning.update_on_nmax);
* root attributes study_name, seed, replicates, streams, cells_correlated (1 with paired streams);
* param_name / param_units: per agent in [[agents]] order, the layout its scenario module states
  (`agent_params` of hmco.scenarios.<kind>, from the agent's config); agent_name the agents' names;
* sweep axes: in key order (as the config layer iterates [sweep]), each named by its key without
  the section (`agents.machine.sigma` → `machine_sigma`), or by the whole key with `.` → `_` when
  that name is reserved or shared; its config_key; numeric exactly when its values are numbers;
  its value in every cell (first axis slowest; strings and booleans as text);
* a [design] (FORMAT.md §4.3): its factors after the sweep axes (names by the same rule, applied to
  both together), cell = sweep_cell * P + point; each factor numeric, within its [design.ranges]
  range, whole for an integer key, equal at every cell of one point (the sequence itself only the
  engine computes: the C++ readers compare the values); the design attributes and design_point;
* the adapting human's variables (human_kp, human_kp_final) exactly when some cell has
  human.adapt other than "none" (a config without [human] predates them: none).
A scenario whose module states no layout (a plugin's, read without the plugin: DESIGN.md "Writing a
scenario") is checked the same way except its parameter layout, which only its own code knows: that
is the file's param_name / param_units, and they must be `<agent>.<parameter>` for the agents of
[[agents]] in order (the C++ readers: studies/config/study_shape.hpp).
A resolved config states every key; one that lacks a key needed here is refused.
"""
from __future__ import annotations

import math

import numpy as np

from . import scenarios

_LIST_SHOWN = 6
_NON_COORD_PREFIX = "_nc4_non_coord_"


class ConfigProblem(ValueError):
    """The config lacks a key the structure depends on, or holds a value of the wrong type there."""


_TYPES = {int: "an integer", bool: "true or false", str: "a string", list: "an array"}


def _get(node, key: str, kind=None):
    """Value of the dotted `key` in `node` (agents addressed by name), of type `kind` if given."""
    for part in key.split("."):
        if isinstance(node, list):
            match = [a for a in node if isinstance(a, dict) and a.get("name") == part]
            if len(match) != 1:
                raise ConfigProblem(f"lacks '{key}' (a resolved config states every key)")
            node = match[0]
        elif isinstance(node, dict) and part in node:
            node = node[part]
        else:
            raise ConfigProblem(f"lacks '{key}' (a resolved config states every key)")
    return node if kind is None else _typed(node, key, kind)


def _typed(value, key: str, kind):
    if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
        raise ConfigProblem(f"'{key}' is not {_TYPES[kind]}")
    return value


def _number_text(v) -> str:
    return "%.17g" % v


def _list_text(values) -> str:
    values = list(values)
    shown = [f'"{v}"' if isinstance(v, str) else _number_text(v) for v in values[:_LIST_SHOWN]]
    more = f", ... ({len(values)} values)" if len(values) > _LIST_SHOWN else ""
    return "[" + ", ".join(shown) + more + "]"


def _differs(what: str, found: str, expected: str) -> str:
    return f"{what} is {found} in the file but {expected} by its config"


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _label(v) -> str | None:
    """A non-numeric sweep value as the writer stores it; None for a kind this reader does not render."""
    if isinstance(v, str):
        return v
    if isinstance(v, bool):
        return "true" if v else "false"
    return None


def axis_variables(keys: list[str], reserved: set[str]) -> list[str]:
    """Result-file variable of each sweep key (studies/config/grid.cpp axis_variables)."""
    short = ["_".join(k.split(".")[1:]) for k in keys]
    return [k.replace(".", "_") if s in reserved or s.startswith(_NON_COORD_PREFIX) or short.count(s) > 1 else s
            for k, s in zip(keys, short)]


def _agent_params(kind):
    """The scenario module's agent_params(agent, get) (module docstring), or None."""
    return getattr(scenarios.module(kind), "agent_params", None)


class Expected:
    """The structure hmco's writer gives the study of `config` (a tomllib dict). `file_params`, the
    file's (param_name, param_units), is the parameter layout of a scenario whose module states none."""

    def __init__(self, config: dict, reserved: set[str], file_params=None, file_axes=None):
        self.kind = _get(config, "scenario.kind", str)
        agent_params = _agent_params(self.kind)
        if agent_params is None and file_params is None:
            known = [n for n in scenarios.names() if _agent_params(n)]
            raise ConfigProblem(f"'scenario.kind' = {self.kind!r} is not a scenario this reader knows "
                                f"({', '.join(known)})")
        self.name = _get(config, "study.name", str)
        self.seed = _get(config, "study.seed", int)
        self.replicates = _get(config, "study.replicates", int)
        self.streams = _get(config, "study.streams", str)
        agents = _get(config, "agents", list)
        if not agents or not all(isinstance(a, dict) for a in agents):
            raise ConfigProblem("'agents' is not an array of agent tables")
        self.agent_names = [_get(a, "name", str) for a in agents]
        if agent_params is not None:
            self._layout = [(name, agent_params(a, _get)) for a, name in zip(agents, self.agent_names)]
        else:
            self._layout = self._file_layout(*file_params)
        self.params = sum(len(p) if isinstance(p, list) else p[1] for _, p in self._layout)
        sweep = config.get("sweep", {})
        if not isinstance(sweep, dict) or not all(isinstance(v, list) and v for v in sweep.values()):
            raise ConfigProblem("'sweep' is not a table of non-empty arrays")
        self.design = _design(config)
        factors = sorted(self.design["ranges"]) if self.design else []
        for key in factors:
            if key in sweep:
                raise ConfigProblem(f"has '{key}' both in [sweep] and in [design.ranges]")
        sweep_keys = sorted(sweep)
        self.n_sweep = len(sweep_keys)
        self.axis_keys = sweep_keys + factors  # the design's factors after the sweep's axes
        self.axis_values = [sweep[k] for k in sweep_keys]
        self.axis_names = axis_variables(self.axis_keys, reserved)
        self.points = self.design["points"] if self.design else 1
        self.cells = math.prod(len(v) for v in self.axis_values) * self.points
        self.runs = self.cells * self.replicates
        # [study.precision] (FORMAT.md §4.4): its rule as the file's root attributes state it; the
        # file's run dimension is then the sum of cell_replicates (hmco.checks), at most self.runs.
        self.precision = config.get("study", {}).get("precision")
        if self.precision is not None and not isinstance(self.precision, dict):
            raise ConfigProblem("'study.precision' is not a table")
        self._file_axes = file_axes or {}
        self._config = config
        # The grid is a product of independent axes, so the maxima over the cells are those over
        # each key's values (no loop over the cells, whose number a config can make huge).
        values = {key: self._values(config, sweep, key, kind) for key, kind in (
            ("learning.max_updates", int), ("learning.sync", bool), ("learning.max_episodes", int),
            ("learning.update_on_nmax", bool), ("learning.n_max", int), ("human.adapt", str))}
        n_agents = len(agents)
        unsynced = n_agents > 1 and False in values["learning.sync"]
        self.updates = 1 + max(values["learning.max_updates"]) * (n_agents if unsynced else 1)
        max_episodes = max(values["learning.max_episodes"])
        bounds = [max_episodes] if False in values["learning.update_on_nmax"] else []
        if True in values["learning.update_on_nmax"]:
            bounds.append(min(max_episodes, (self.updates - 1) * max(values["learning.n_max"])))
        self.episodes = max(max(bounds), 1) if _get(config, "record.episodes", bool) else 0
        self.human = any(v != "none" for v in values["human.adapt"])

    def _values(self, config: dict, sweep: dict, key: str, kind) -> list:
        """The values `key` takes over the cells (human.adapt: "none" in a config without [human]);
        a design factor's are the file's (checked against its range by mismatch)."""
        if self.design and key in self.design["ranges"]:
            low, high = self.design["ranges"][key]
            values = self._file_axes.get(key, np.asarray([low, high]))
            if kind is int and not all(float(v).is_integer() for v in values):
                raise ConfigProblem(f"design factor '{key}' holds a value that is not an integer")
            return [int(v) for v in np.unique(values)] if kind is int else list(np.unique(values))
        if key in sweep:
            return [_typed(v, f"sweep.{key}", kind) for v in sweep[key]]
        if key == "human.adapt" and "human" not in config:
            return ["none"]
        return [_get(config, key, kind)]

    def _file_layout(self, names, units):
        """[(agent, [(name, units)])] of a scenario this reader does not know, from the file's lists."""
        names, units, layout, h = list(names), list(units), [], 0
        for agent in self.agent_names:
            params = []
            while h < len(names) and names[h].startswith(agent + ".") and len(names[h]) > len(agent) + 1:
                params.append((names[h][len(agent) + 1:], units[h] if h < len(units) else ""))
                h += 1
            if not params:
                raise ConfigProblem(f"has agent '{agent}', which no parameter of the file (param_name) belongs to")
            layout.append((agent, params))
        if h != len(names):
            raise ConfigProblem(f"has no agent of the file's parameter '{names[h]}'")
        return layout

    def param_lists(self) -> tuple[list[str], list[str]]:
        """param_name and param_units (call after the `param` length matched)."""
        names, units = [], []
        for agent, params in self._layout:
            pairs = params if isinstance(params, list) else [(f"w{i}", "rad") for i in range(params[1])]
            names += [f"{agent}.{p}" for p, _ in pairs]
            units += [u for _, u in pairs]
        return names, units

    def axis_cells(self, i: int) -> list | None:
        """Axis i's value in every cell, first axis slowest; None for a design factor (its values are
        a sequence only the engine computes: mismatch checks them against their range)."""
        if i >= self.n_sweep:
            return None
        sizes = [len(v) for v in self.axis_values]
        inner = math.prod(sizes[i + 1:]) * self.points
        index = (np.arange(self.cells) // inner) % sizes[i]
        return [self.axis_values[i][j] for j in index]


def mismatch(found: dict, expected: Expected) -> str | None:
    """The first difference between the file's structure `found` and `expected`, or None.

    found: lengths (dict of dimension lengths, episode absent when the file has none), study_name,
    seed, replicates, streams, cells_correlated, param_name, param_units, agent_name (lists of
    str), axes (list of (variable, config_key, values as a numpy array)), human (bool)."""
    lengths = found["lengths"]
    precision = found.get("precision")
    if (precision is None) != (expected.precision is None):
        return _differs("the precision rule", "absent" if precision is None else "present",
                        "none" if expected.precision is None else "[study.precision]")
    if precision is not None:
        for key in ("metric", "half_width", "max_replicates", "batch"):
            if precision.get(key) != expected.precision.get(key):
                return _differs(f"root attribute 'precision_{key}'", repr(precision.get(key)),
                                repr(expected.precision.get(key)))
    for dim, want in (("run", lengths.get("run", 0) if precision is not None else expected.runs), ("update", expected.updates), ("param", expected.params),
                      ("cell", expected.cells), ("agent", len(expected.agent_names)),
                      ("episode", expected.episodes)):
        got = lengths.get(dim, 0)
        if got != want:
            return _differs(f"dimension '{dim}'", str(got), str(want))
    for attr, want in (("replicates", expected.replicates), ("study_name", expected.name), ("seed", expected.seed),
                       ("streams", expected.streams)):
        got = found[attr]
        if got != want:
            text = (lambda v: f"'{v}'") if isinstance(want, str) else str
            return _differs(f"root attribute '{attr}'", text(got), text(want))
    paired = expected.streams == "paired"
    if found["cells_correlated"] != paired:
        return _differs("root attribute 'cells_correlated'", str(int(found["cells_correlated"])), str(int(paired)))
    names, units = expected.param_lists()
    for attr, want in (("param_name", names), ("param_units", units), ("agent_name", expected.agent_names)):
        if list(found[attr]) != want:
            return _differs(attr, _list_text(found[attr]), _list_text(want))
    axes = found["axes"]
    if len(axes) != len(expected.axis_keys):
        return _differs("the number of sweep axes", str(len(axes)), str(len(expected.axis_keys)))
    for i, ((variable, key, values), want_name, want_key) in enumerate(zip(axes, expected.axis_names,
                                                                        expected.axis_keys)):
        if variable != want_name:
            return _differs(f"sweep axis {i + 1}", f"'{variable}'", f"'{want_name}'")
        if key != want_key:
            return _differs(f"the config_key of sweep axis '{variable}'", f"'{key}'", f"'{want_key}'")
        want = expected.axis_cells(i)
        if want is None:
            problem = _factor_mismatch(variable, key, values, expected)
            if problem:
                return problem
            continue
        numeric_file = values.dtype.kind in "iuf"
        numeric_config = all(_is_number(v) for v in want)
        if numeric_file != numeric_config:
            return _differs(f"sweep axis '{variable}'", "numeric" if numeric_file else "text",
                            "numeric" if numeric_config else "text")
        if numeric_file:
            got = values.astype(np.float64)
            if not np.array_equal(got, np.asarray(want, dtype=np.float64)):
                return _differs(f"sweep axis '{variable}'", _list_text(got.tolist()), _list_text(want))
        else:
            labels = [_label(v) for v in want]
            if all(x is not None for x in labels) and list(values) != labels:
                return _differs(f"sweep axis '{variable}'", _list_text(values), _list_text(labels))
    problem = _design_mismatch(found.get("design"), expected)
    if problem:
        return problem
    if found["human"] != expected.human:
        return ("the file has the adapting human's variables (human_kp) but its config has no adapting human"
                if found["human"] else
                "the file lacks the adapting human's variables (human_kp) that its config's adapting human has")
    return None


_DESIGN_METHODS = ("grid", "sobol", "saltelli", "lhs", "random", "morris")


def _design(config: dict) -> dict | None:
    """The [design] of a resolved config (studies/config/design_config.hpp), None without one or for
    method = "grid": method, samples, seed, scramble, levels, ranges {key: (low, high)}, points P."""
    design = config.get("design")
    if design is None:
        return None
    if not isinstance(design, dict):
        raise ConfigProblem("'design' is not a table")
    method = _get(design, "method", str)
    if method not in _DESIGN_METHODS:
        raise ConfigProblem(f"'design.method' = {method!r} is not a design method")
    if method == "grid":
        return None
    out = {"method": method, "samples": _get(design, "samples", int), "seed": _get(design, "seed", int),
           "scramble": _get(design, "scramble", bool) if method in ("sobol", "saltelli") else False,
           "levels": _get(design, "levels", int) if method == "morris" else None, "ranges": {}}
    ranges = _get(design, "ranges", dict)
    for key, r in ranges.items():
        if not isinstance(r, dict) or not all(_is_number(r.get(b)) for b in ("low", "high")):
            raise ConfigProblem(f"'design.ranges.{key}' is not {{ low, high }}")
        out["ranges"][key] = (float(r["low"]), float(r["high"]))
    n, d = out["samples"], len(ranges)
    out["points"] = n * (d + 2) if method == "saltelli" else n * (d + 1) if method == "morris" else n
    return out


def _integer_key(key: str) -> bool:
    """Whether `key` is an integer key, from the key table (`hmco keys`) when hmco._core is built. The
    stored config cannot tell: a float key may be written as `twist_deg = 40`. Without the module (or
    for a plugin's key it has not loaded) no whole-number check is made; the C++ readers make it."""
    try:
        from .study import _core
        rows = _core().keys()
    except Exception:  # no native module: nothing to look the type up in
        return False
    return any(r["key"] == key and r["type"] == "integer" for r in rows)


def _factor_mismatch(variable: str, key: str, values, expected: Expected) -> str | None:
    """A design factor: numbers within its range, whole for an integer key, the same at every cell of
    one design point (cell = sweep_cell * P + point)."""
    if values.dtype.kind not in "iuf":
        return _differs(f"design factor '{variable}'", "text", "numeric")
    low, high = expected.design["ranges"][key]
    got = values.astype(np.float64)
    if not (np.isfinite(got).all() and (got >= low).all() and (got <= high).all()):
        return f"design factor '{variable}' holds a value outside its range [{low:g}, {high:g}] ([design.ranges])"
    if _integer_key(key) and not all(float(v).is_integer() for v in got):
        return f"design factor '{variable}' holds a value that is not an integer ({key} is an integer key)"
    P = expected.points
    if got.size and not np.array_equal(got, np.tile(got[:P], got.size // P)):
        return f"design factor '{variable}' differs between two cells of one design point"
    return None


def _design_mismatch(found: dict | None, expected: Expected) -> str | None:
    """The design's root attributes and design_point against the config's [design]."""
    want = expected.design
    if want is None or found is None:
        if (want is None) != (found is None):
            return ("the file has design attributes (design_method) but its config no [design]" if found else
                    "the file lacks the design attributes (design_method) of its config's [design]")
        return None
    names = expected.axis_names[expected.n_sweep:]
    for attr, got, exp in (("design_method", found["method"], want["method"]),
                           ("design_factors", found["factors"], names),
                           ("design_samples", found["samples"], want["samples"]),
                           ("design_seed", found["seed"], want["seed"]),
                           ("design_scramble", found["scramble"], int(want["scramble"])),
                           ("design_levels", found.get("levels"), want["levels"])):
        if got != exp:
            return _differs(f"root attribute '{attr}'", str(got), str(exp))
    point = np.arange(expected.cells, dtype=np.int64) % expected.points
    if not np.array_equal(found["point"].astype(np.int64), point):
        return _differs("variable 'design_point'", _list_text(found["point"].tolist()), _list_text(point.tolist()))
    return None
