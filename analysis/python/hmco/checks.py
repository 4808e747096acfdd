"""Steps 2 and 3 of hmco.io's checks: an open h5py.File against the schema (structure here, values
in hmco.check_values) and against the study its own config_toml describes (hmco.study_match).
They run in the reader process (hmco.reader_process): libhdf5 crashes on some malformed structures."""
from __future__ import annotations

import tomllib

import numpy as np

from . import limits, memory, study_match, toml_limits
from .check_values import ValueChecks
from .errors import FormatError
from .schema import (DECODING_ATTRIBUTES, DIMENSIONS, H5_NAMES, MAX_OUTPUTS, OLDEST_SCHEMA_VERSION, RUN_ATTRIBUTES, RUN_VARIABLES,
                     SCHEMA2_EVERY_FILE, SCHEMA2_OUTPUTS, SCHEMA_VERSION, STATUS_CODES, STATUS_LABELS_DEFAULT,
                     DESIGN_POINT, PRECISION_CELL_VARIABLES, STRING_VARIABLES, WRITTEN_FILTERS, human_outputs)


class Checker(ValueChecks):
    """Checks an open h5py.File against the schema; `fail` makes the FormatError."""

    def __init__(self, path: str, f, lazy: bool = True, values: bool = True):
        self.path, self.f, self.lazy = path, f, lazy  # lazy: the data stay in the file (hmco.memory)
        self.check_values = values  # False: the C++ reader checked the structure (hmco.reading.validate)

    def fail(self, what: str) -> FormatError:
        return FormatError(f"{self.path}: {what}")

    # --- access ---------------------------------------------------------------------------------

    def dataset(self, name: str):
        """The dataset `name` of the root group, or None; FormatError if it is something else."""
        import h5py

        if name not in self.f:
            return None
        obj = self.f[name]
        if not isinstance(obj, h5py.Dataset):
            raise self.fail(f"'{name}' is a {type(obj).__name__}, not a dataset")
        if obj.shape is None:
            raise self.fail(f"dataset '{name}' has no dataspace (HDF5 null dataspace)")
        return obj

    def attr_int(self, attrs, name: str, where: str) -> int:
        if name not in attrs:
            raise self.fail(f"{where} '{name}' is missing")
        v = np.asarray(attrs[name])
        if v.dtype.kind not in "iu" or v.size != 1:
            raise self.fail(f"{where} '{name}' is not one integer (type {v.dtype}, {v.size} values)")
        return int(v.reshape(-1)[0])

    def attr_str(self, attrs, name: str, where: str, default=None) -> str:
        if name not in attrs:
            if default is not None:
                return default
            raise self.fail(f"{where} '{name}' is missing")
        v = attrs[name]
        if isinstance(v, np.ndarray) and v.shape == () and v.dtype.kind in "OSU":
            v = v[()]
        if isinstance(v, bytes):
            try:
                v = v.decode("utf-8")
            except UnicodeDecodeError:
                raise self.fail(f"{where} '{name}' is not UTF-8 text") from None
        if not isinstance(v, str):
            raise self.fail(f"{where} '{name}' is not a string (type {type(v).__name__})")
        return v

    def read(self, d):
        return d[()] if d.ndim == 0 else d[...]

    # --- structure ------------------------------------------------------------------------------

    def version(self) -> None:
        attrs = self.f.attrs
        if "hmco_schema_version" not in attrs:
            raise self.fail("not an hmco result file (root attribute 'hmco_schema_version' is missing)")
        version = self.attr_int(attrs, "hmco_schema_version", "root attribute")
        if not OLDEST_SCHEMA_VERSION <= version <= SCHEMA_VERSION:
            raise self.fail(f"hmco result schema version {version}, but this reader supports versions "
                            f"{OLDEST_SCHEMA_VERSION} to {SCHEMA_VERSION}")
        self.schema = version

    def output_names(self) -> list[str]:
        """The file's scenario outputs: root attribute scenario_outputs (schema 3), or the variables
        that held a built-in scenario's outputs in schema 2 (its SCHEMA2_OUTPUTS names present)."""
        if self.schema >= 3:
            names = self.attr_str(self.f.attrs, "scenario_outputs", "root attribute", default="").split()
        else:
            missing = [n for n in SCHEMA2_EVERY_FILE if self.dataset(n) is None]
            if missing:
                raise self.fail(f"hmco schema v2 file lacks required variable(s): {', '.join(missing)}")
            names = list(dict.fromkeys(s2 for outs in SCHEMA2_OUTPUTS.values() for (_, s2, _, _, _) in outs
                                       if self.dataset(s2) is not None))
        if len(names) > MAX_OUTPUTS:
            raise self.fail(f"root attribute 'scenario_outputs' names {len(names)} outputs, allowed at most "
                            f"{MAX_OUTPUTS}")
        return names

    def outputs(self, lengths: dict[str, int], axes: list[str]) -> dict[str, tuple]:
        """{name: dims} of the scenario outputs, each a float64 (run) or (run, update) variable."""
        reserved = {*DIMENSIONS, *RUN_VARIABLES, *STRING_VARIABLES, *H5_NAMES.values(), DESIGN_POINT, "status_label",
                    *PRECISION_CELL_VARIABLES}
        out = {}
        for name in self.output_names():
            if name in reserved or name in out or name in axes or name.endswith("_run"):
                raise self.fail(f"scenario output '{name}' repeats or uses a reserved name")
            d = self.dataset(name)
            if d is None:
                raise self.fail(f"variable '{name}' (a scenario output) is missing")
            shapes = {(lengths["run"],): ("run",), (lengths["run"], lengths["update"]): ("run", "update")}
            if d.shape not in shapes:
                raise self.fail(f"scenario output '{name}' has shape {d.shape}, expected (run) or (run, update)")
            if d.dtype.kind != "f" or d.dtype.itemsize != 8:
                raise self.fail(f"scenario output '{name}' has element type {d.dtype.name}, expected float64")
            self.plain_attributes(d, name, np.nan)
            out[name] = shapes[d.shape]
        return out

    def links(self) -> None:
        """Only the file's own plain datasets: hard links, to datasets, stored in the file (no external
        raw data, no virtual dataset), behind no filter but hmco's."""
        import h5py

        for name in self.f.keys():
            link = self.f.get(name, getlink=True)
            if not isinstance(link, h5py.HardLink):
                raise self.fail(f"'{name}' is a {type(link).__name__}; an hmco result file holds only its own "
                                "datasets (hard links)")
            obj = self.f[name]
            if not isinstance(obj, h5py.Dataset):
                raise self.fail(f"'{name}' is not a dataset; a result file is a flat group of datasets")
            if obj.is_virtual:
                raise self.fail(f"'{name}' is a virtual dataset (its data would come from other files); a result "
                                "file holds its own data")
            dcpl = obj.id.get_create_plist()
            if dcpl.get_external_count() > 0:
                raise self.fail(f"'{name}' stores its data in external files; a result file holds its own data")
            for i in range(dcpl.get_nfilters()):
                code = dcpl.get_filter(i)[0]
                if code not in WRITTEN_FILTERS:
                    raise self.fail(f"'{name}' uses HDF5 filter {code}; hmco writes only shuffle (2), deflate (1) "
                                    "and Fletcher-32 (3)")

    def dimensions(self) -> dict[str, int]:
        import h5py

        lengths, scales = {}, {}
        for dim in DIMENSIONS:
            d = self.dataset(dim)
            if d is None:
                if dim == "episode":
                    continue
                raise self.fail(f"dimension '{dim}' is missing")
            if d.ndim != 1:
                raise self.fail(f"dimension '{dim}' has rank {d.ndim}, expected 1")
            if not h5py.h5ds.is_scale(d.id):
                raise self.fail(f"'{dim}' is not a dimension scale")
            if d.dtype.kind not in "iu":
                raise self.fail(f"dimension '{dim}' has element type {d.dtype}, expected int64")
            n = int(d.shape[0])
            if n > limits.DIMENSION_MAX[dim]:  # before reading it: the study limits (engine/limits.hpp)
                raise self.fail(f"dimension '{dim}' has length {n}, allowed at most {limits.DIMENSION_MAX[dim]} "
                                "(the study limit)")
            lengths[dim], scales[dim] = n, d
        # before anything of that size is read
        memory.check_memory(self.path, lengths, len(self.output_names()), self.lazy)
        for dim, d in scales.items():
            n = lengths[dim]
            values = self.read(d)
            bad = np.flatnonzero(values != np.arange(n))
            if bad.size:
                raise self.fail(f"dimension '{dim}' holds {values[bad[0]]} at index {bad[0]}, expected 0..{n - 1}")
        if lengths["update"] < 1:
            raise self.fail("dimension 'update' is empty (row 0 is the initial policy)")
        return lengths

    def plain_attributes(self, d, name: str, fill) -> None:
        attrs = d.attrs
        for a in DECODING_ATTRIBUTES:
            if a in attrs:
                raise self.fail(f"variable '{name}' has attribute '{a}', which the schema does not have "
                                "(it would change the values read)")
        if fill is None:
            if "_FillValue" in attrs:
                raise self.fail(f"variable '{name}' has a _FillValue attribute, which the schema does not have")
            return
        if "_FillValue" not in attrs:
            raise self.fail(f"variable '{name}' lacks its _FillValue attribute ({fill})")
        v = np.asarray(attrs["_FillValue"])
        ok = v.size == 1 and (v.dtype.kind == "f" and np.isnan(v).all() if isinstance(fill, float) and np.isnan(fill)
                              else v.dtype.kind in "iu" and int(v.reshape(-1)[0]) == fill)
        if not ok:
            raise self.fail(f"variable '{name}' has _FillValue {v.reshape(-1)[:3].tolist()}, expected {fill}")

    def units(self, d, name: str) -> None:
        """A per-run variable's units: none where the schema has none, else the schema's text."""
        if "units" not in d.attrs:
            return
        units, expected = self.attr_str(d.attrs, "units", f"variable '{name}': attribute"), RUN_ATTRIBUTES[name][1]
        if not expected:
            raise self.fail(f"variable '{name}' has units '{units}', which the schema does not give it (a NetCDF "
                            "reader may decode it, e.g. as a time span)")
        if units != expected:
            raise self.fail(f"variable '{name}' has units '{units}', expected '{expected}'")

    def variables(self, lengths: dict[str, int]) -> dict[str, object]:
        import h5py

        wanted = [n for n in RUN_VARIABLES if n != "episode_return" or "episode" in lengths]
        if "episode" not in lengths and self.dataset("episode_return") is not None:
            raise self.fail("variable 'episode_return' exists but dimension 'episode' does not")
        found = {n: self.dataset(H5_NAMES.get(n, n)) for n in (*wanted, *STRING_VARIABLES)}
        missing = [n for n, d in found.items() if d is None]
        if missing:
            raise self.fail(f"hmco schema v{SCHEMA_VERSION} file lacks required variable(s): {', '.join(missing)}")
        for name in wanted:
            dims, kind, size, fill = RUN_VARIABLES[name]
            d = found[name]
            shape = tuple(lengths[x] for x in dims)
            if d.shape != shape:
                raise self.fail(f"variable '{name}' has shape {d.shape}, expected {shape} "
                                f"({', '.join(f'{x}={lengths[x]}' for x in dims)})")
            if d.dtype.kind != kind or d.dtype.itemsize != size:
                expected = np.dtype(f"{kind}{size}")
                raise self.fail(f"variable '{name}' has element type {d.dtype.name}, expected {expected.name}")
            self.plain_attributes(d, name, fill)
            self.units(d, name)
        for name, dims in STRING_VARIABLES.items():
            d = found[name]
            shape = tuple(lengths[x] for x in dims)
            if d.shape != shape:
                raise self.fail(f"variable '{name}' has shape {d.shape}, expected {shape}")
            if h5py.check_string_dtype(d.dtype) is None:
                raise self.fail(f"variable '{name}' has element type {d.dtype}, expected strings")
            self.plain_attributes(d, name, None)
        return found

    def sweep_axes(self, lengths: dict[str, int]) -> list[str]:
        import h5py

        text = self.attr_str(self.f.attrs, "sweep_axes", "root attribute", default="")
        axes = text.split()
        if len(axes) > limits.MAX_SWEEP_AXES:
            raise self.fail(f"root attribute 'sweep_axes' names {len(axes)} axes, allowed at most "
                            f"{limits.MAX_SWEEP_AXES}")
        reserved = {*DIMENSIONS, *RUN_VARIABLES, *STRING_VARIABLES, *H5_NAMES.values(), DESIGN_POINT, "status_label"}
        for i, a in enumerate(axes):
            if a in reserved or a in axes[:i]:
                raise self.fail(f"sweep axis '{a}' (root attribute sweep_axes) repeats or uses a reserved name")
            if a + "_run" in self.f or a + "_run" in axes:
                raise self.fail(f"sweep axis '{a}': the name of its per-run coordinate '{a}_run' is taken")
            d = self.dataset(a)
            if d is None:
                raise self.fail(f"sweep axis '{a}' (root attribute sweep_axes) has no variable")
            if d.shape != (lengths["cell"],):
                raise self.fail(f"sweep axis '{a}' has shape {d.shape}, expected ({lengths['cell']},) (cell)")
            if d.dtype.kind not in "iuf" and h5py.check_string_dtype(d.dtype) is None:
                raise self.fail(f"sweep axis '{a}' has element type {d.dtype}, expected numbers or strings")
            self.plain_attributes(d, a, None)
            if not self.attr_str(d.attrs, "config_key", f"sweep axis '{a}': attribute"):
                raise self.fail(f"sweep axis '{a}': attribute 'config_key' is empty")
        return axes

    def design(self, lengths: dict[str, int]) -> dict | None:
        """The design's root attributes and design_point (FORMAT.md §4.3), or None without them."""
        attrs = self.f.attrs
        if "design_method" not in attrs:
            if DESIGN_POINT in self.f:
                raise self.fail(f"variable '{DESIGN_POINT}' without root attribute 'design_method'")
            return None
        d = self.dataset(DESIGN_POINT)
        if d is None:
            raise self.fail(f"root attribute 'design_method' without variable '{DESIGN_POINT}'")
        if d.shape != (lengths["cell"],) or d.dtype != np.dtype("int32"):
            raise self.fail(f"variable '{DESIGN_POINT}' has shape {d.shape} and type {d.dtype}, expected "
                            f"({lengths['cell']},) int32")
        found = {"method": self.attr_str(attrs, "design_method", "root attribute"),
                 "factors": self.attr_str(attrs, "design_factors", "root attribute").split(),
                 "samples": self.attr_int(attrs, "design_samples", "root attribute"),
                 "seed": self.attr_int(attrs, "design_seed", "root attribute"),
                 "scramble": self.attr_int(attrs, "design_scramble", "root attribute"),
                 "point": np.asarray(self.read(d))}
        if "design_levels" in attrs:
            found["levels"] = self.attr_int(attrs, "design_levels", "root attribute")
        return found

    def status_flags(self, d) -> None:
        attrs = d.attrs
        if "flag_values" not in attrs or "flag_meanings" not in attrs:
            raise self.fail("variable 'status' lacks its flag_values / flag_meanings attributes")
        values = np.asarray(attrs["flag_values"])
        if values.dtype.kind not in "iu" or values.ndim != 1 or values.tolist() != list(STATUS_CODES):
            raise self.fail(f"variable 'status': flag_values {values.reshape(-1)[:8].tolist()} are not the "
                            f"schema's {list(STATUS_CODES)}")
        meanings = self.attr_str(attrs, "flag_meanings", "variable 'status': attribute").split()
        if meanings != list(STATUS_LABELS_DEFAULT.values()):
            raise self.fail(f"variable 'status': flag_meanings {' '.join(meanings[:8])!r} are not the schema's "
                            f"{' '.join(STATUS_LABELS_DEFAULT.values())!r}")

    # --- all ------------------------------------------------------------------------------------

    def check(self) -> tuple[dict, dict[str, int], list[str], int]:
        self.version()
        self.links()
        attrs = self.f.attrs
        config_text = self.attr_str(attrs, "config_toml", "root attribute")
        lengths = self.dimensions()
        found = self.variables(lengths)
        axes = self.sweep_axes(lengths)
        self.found_outputs = self.outputs(lengths, axes)
        replicates = self.attr_int(attrs, "replicates", "root attribute")
        if replicates < 1:
            raise self.fail(f"root attribute 'replicates' is {replicates}, expected at least 1")
        if replicates > limits.MAX_REPLICATES:
            raise self.fail(f"root attribute 'replicates' is {replicates}, allowed [1, {limits.MAX_REPLICATES}]")
        # config_toml: its size is the first of the TOML limits _parse_config checks.
        n = len(self.attr_str(attrs, "command_line", "root attribute", default="").encode("utf-8", "surrogatepass"))
        if n > limits.MAX_TEXT_BYTES:
            raise self.fail(f"root attribute 'command_line' has {n} bytes, allowed at most {limits.MAX_TEXT_BYTES}")
        name = self.attr_str(attrs, "study_name", "root attribute", default="")
        if len(name.encode("utf-8", "surrogatepass")) > limits.MAX_NAME_LENGTH:
            raise self.fail(f"root attribute 'study_name' has {len(name.encode('utf-8', 'surrogatepass'))} bytes, "
                            f"allowed at most {limits.MAX_NAME_LENGTH}")
        for agent in self.read(found["agent_name"]).tolist():
            n = len(agent) if isinstance(agent, bytes) else len(str(agent).encode("utf-8", "surrogatepass"))
            if n > limits.MAX_NAME_LENGTH:
                raise self.fail(f"variable 'agent_name' holds a name of {n} bytes, allowed at most "
                                f"{limits.MAX_NAME_LENGTH}")
        self.run_layout(lengths, replicates)
        if self.check_values:
            self.status_flags(found["status"])
        self.status(found)  # the other values are checked when they are read (hmco.run_blocks)
        return parse_config(self.path, config_text), lengths, axes, replicates

    def run_layout(self, lengths: dict, replicates: int) -> None:
        """The cell and replicate each run must hold: cell-major, `replicates` runs per cell, or in a
        precision study's file (root attribute precision_metric, FORMAT.md §4.4) cell_replicates(cell)
        runs per cell, each checked against the stop reason the rule can give."""
        R, C = lengths["run"], lengths["cell"]
        attrs = self.f.attrs
        self.precision = None
        if "precision_metric" not in attrs:
            if R != C * replicates:
                raise self.fail(f"{R} runs, but {C} cells × {replicates} replicates = {C * replicates}")
            runs = np.arange(R, dtype=np.int64)
            self.run_cell, self.run_replicate = runs // replicates, runs % replicates
            return
        p = {"metric": self.attr_str(attrs, "precision_metric", "root attribute"),
             "half_width": float(np.asarray(attrs["precision_half_width"]).reshape(-1)[0])
             if "precision_half_width" in attrs else None,
             "max_replicates": self.attr_int(attrs, "precision_max_replicates", "root attribute"),
             "batch": self.attr_int(attrs, "precision_batch", "root attribute")}
        if p["max_replicates"] != replicates:
            raise self.fail(f"root attribute 'precision_max_replicates' is {p['max_replicates']}, but 'replicates' "
                            f"is {replicates} (the stride of the run indices)")
        if not 1 <= p["batch"] <= replicates:
            raise self.fail(f"root attribute 'precision_batch' is {p['batch']}, allowed [1, {replicates}]")
        counts = {}
        for name, kind, size in (("cell_replicates", "i", 4), ("stop_reason", "i", 1)):
            d = self.dataset(name)
            if d.shape != (C,) or d.dtype.kind != kind or d.dtype.itemsize != size:
                raise self.fail(f"variable '{name}' has shape {d.shape} and type {d.dtype}, expected ({C},) "
                                f"{kind}{size}")
            counts[name] = np.asarray(self.read(d)).astype(np.int64)
        n, stop = counts["cell_replicates"], counts["stop_reason"]
        fits = np.where(stop == -1, n == 0,
                        np.where(stop == 1, n == replicates,
                                 np.where(stop == 0, (n >= 1) & ((n % p["batch"] == 0) | (n == replicates)), False)))
        bad = np.flatnonzero((n < 0) | (n > replicates) | ~fits)
        if bad.size:
            c = int(bad[0])
            raise self.fail(f"cell {c}: cell_replicates = {int(n[c])} with stop_reason = {int(stop[c])}, which the "
                            f"precision rule cannot give (max_replicates {replicates}, batch {p['batch']})")
        if int(n.sum()) != R:
            raise self.fail(f"{R} runs, but cell_replicates add up to {int(n.sum())}")
        self.run_cell = np.repeat(np.arange(C, dtype=np.int64), n)
        first = np.concatenate(([0], np.cumsum(n)))
        self.run_replicate = np.arange(R, dtype=np.int64) - first[self.run_cell]
        self.precision = p

    def strings(self, d, name: str) -> list[str]:
        try:
            return [str(v) for v in d.asstr()[...].tolist()]
        except (UnicodeDecodeError, ValueError, TypeError) as e:
            raise self.fail(f"variable '{name}' does not hold UTF-8 strings ({e})") from None

    def against_config(self, config: dict, lengths: dict, axes: list[str], replicates: int) -> None:
        """The file's structure against the study its own config_toml describes (hmco.study_match);
        after check()."""
        import h5py

        reserved = {*DIMENSIONS, *RUN_VARIABLES, *STRING_VARIABLES, *H5_NAMES.values(), DESIGN_POINT,
                    *PRECISION_CELL_VARIABLES}
        params = (self.strings(self.dataset("param_name"), "param_name"),
                  self.strings(self.dataset("param_units"), "param_units"))
        file_axes = {}  # config_key -> values of the numeric axes (a design factor's values are the file's)
        for a in axes:
            d = self.dataset(a)
            if h5py.check_string_dtype(d.dtype) is None:
                key = self.attr_str(d.attrs, "config_key", f"sweep axis '{a}': attribute")
                file_axes[key] = np.asarray(self.read(d))
        try:  # a scenario this reader does not know (a plugin's): its parameter layout is the file's
            expected = study_match.Expected(config, reserved, params, file_axes)
        except study_match.ConfigProblem as e:
            raise self.fail(f"root attribute 'config_toml' {e}") from None
        attrs = self.f.attrs
        structure = {
            "lengths": lengths,
            "study_name": self.attr_str(attrs, "study_name", "root attribute"),
            "seed": self.attr_int(attrs, "seed", "root attribute"),
            "replicates": replicates,
            "precision": self.precision,
            "streams": self.attr_str(attrs, "streams", "root attribute"),
            "cells_correlated": self.attr_int(attrs, "cells_correlated", "root attribute") != 0,
            "axes": [],
            # A built-in's adapting human: its outputs that schema 2 stored as human_kp / human_kp_final.
            "human": any(name in self.found_outputs for name in human_outputs(expected.kind, self.schema)),
        }
        for name in STRING_VARIABLES:
            structure[name] = self.strings(self.dataset(name), name)
        structure["design"] = self.design(lengths)
        for a in axes:
            d = self.dataset(a)
            values = (np.asarray(self.strings(d, a), dtype=object) if h5py.check_string_dtype(d.dtype) is not None
                      else np.asarray(self.read(d)))
            structure["axes"].append((a, self.attr_str(d.attrs, "config_key", f"sweep axis '{a}': attribute"), values))
        problem = study_match.mismatch(structure, expected)
        if problem:
            raise self.fail(f"the file does not match its own config_toml (study '{expected.name}', scenario "
                            f"{expected.kind}): {problem}")


def parse_config(path: str, text: str) -> dict:
    try:
        toml_limits.check(text)
    except toml_limits.TomlLimitError as e:
        raise FormatError(f"{path}: root attribute 'config_toml' exceeds a limit ({e.limit}): {e}") from None
    try:
        return tomllib.loads(text)
    except (tomllib.TOMLDecodeError, RecursionError, ValueError) as e:
        raise FormatError(f"{path}: root attribute 'config_toml' is not valid TOML ({e})") from None


def check_schema(path: str, f, lazy: bool = True, values: bool = True):
    """Steps 2 and 3 on the open h5py.File `f` but the values checked when read (hmco.run_blocks):
    (config, lengths, axes, replicates, outputs, schema, the status codes, the cell of every run,
    whether the file is ragged). values=False: only what the Dataset is built from (the structure,
    config_toml, status, the run layout), for a file the C++ reader has checked already (its
    structure and the study its config describes)."""
    try:
        checker = Checker(path, f, lazy, values)
        config, lengths, axes, replicates = checker.check()
        if values:
            checker.against_config(config, lengths, axes, replicates)
        return (config, lengths, axes, replicates, checker.found_outputs, checker.schema, checker.status_codes,
                checker.run_cell, checker.precision is not None)
    except FormatError:
        raise
    except (OSError, KeyError, RuntimeError, ValueError, TypeError, IndexError, OverflowError) as e:
        raise FormatError(f"{path}: HDF5 file is truncated or corrupt ({type(e).__name__}: {e})") from e
