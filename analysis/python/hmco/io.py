"""Open an hmco result file (schema 3, or an older schema 2; analysis/results/schema.hpp) as an
xarray.Dataset. The scenario's declared outputs (engine/scenarios/run_output.hpp) are read from the
file itself (root attribute `scenario_outputs`), so a plugin's file loads without the plugin; a
schema-2 file's fixed zeta / human_kp / human_kp_final are renamed to the outputs its built-in
scenario declares (analysis/results/FORMAT.md "Older files").

The file
    HDF5, NetCDF-4 compatible: a flat root group with the dimension scales run, update (row 0 =
    initial policy), param, cell, agent and, when some cell records episodes, episode (1-D int64,
    holding 0..n-1); the per-run variables of schema.hpp (`cell(run)` stored as
    `_nc4_non_coord_cell`, the `cell` dataset being a bare dimension); param_name / param_units
    (param), agent_name (agent) and one variable per sweep axis (cell); root attributes
    `hmco_schema_version` = 2, `config_toml`, `replicates`, `sweep_axes`, ... The numeric datasets
    are chunked with HDF5's Fletcher-32 filter. HDF5's data start after a 512-byte user block which,
    once the file is complete, holds the ASCII text

        HMCO-RESULT\\n
        crc32 <8 lower-case hex digits>\\n
        size <file size in bytes, decimal>\\n

    and NUL bytes up to 512; the CRC is zlib.crc32 of bytes [512, size) (file_checksum.hpp). An
    unfinished run leaves `OUT.h5.partial`, an append-only journal starting with b"HMCOJRNL" and
    no HDF5 at all: `hmco summarize` reads it, `hmco run ... --resume` finishes it.

Checks: load(path) raises FormatError (a ValueError; the message starts with the path and names
the problem) at the first failure, and no other exception for a bad file:

1. Checksum, in this process, before libhdf5 parses a byte (so a changed, missing or appended
   byte anywhere is a FormatError, never a crash or silently different numbers): a regular file; a
   journal, a plain HDF5 file (not an hmco result file of schema 2) and anything else without the
   block are named as such; the block's text exactly as hmco writes it; `size` equal to the file's size; the CRC of
   [512, size), read in 1 MiB pieces. The NUL padding after the text is not covered.
   `load(path, verify_checksum=False)` skips this step (tests of the checks below use it); a
   journal is still named as one.
Steps 2-4 run in a reader process (hmco.reader_process): a checksum can be recomputed by anyone,
and libhdf5 crashes on some malformed structures; a crash there is a FormatError ("libhdf5 failed
while parsing the file (signal 11, ...)").
2. Schema, with h5py, before the Dataset is built: schema version 2; only hard links in the root
   group, to datasets stored in the file (no external raw data, no virtual dataset) behind no filter
   but shuffle, deflate and Fletcher-32; every dimension a 1-D dimension scale holding 0..n-1;
   every required variable present with its rank, shape (from the dimension lengths) and element
   kind/size (status int8; cell,
   replicate, n_updates, n_skipped_loops, n_loop_episodes int32; n_episodes, n_steps int64; the
   rest float64; strings for the names), `_FillValue` as the schema has it (NaN for floats, -1 for
   n_loop_episodes, none otherwise) and no scale_factor / add_offset / missing_value / _Unsigned;
   episode_return exactly when the episode dimension exists; every sweep axis a (cell) variable,
   numeric or string, with a `config_key`; replicates ≥ 1 and runs = cells × replicates; status'
   flag_values / flag_meanings exactly -1..3 "pending converged max_updates budget diverged".
   Values: status ∈ {-1, 0, 1, 2, 3}; for a finished run (status ≠ -1) cell = run // replicates,
   replicate = run % replicates, 0 ≤ n_updates ≤ updates-1, n_steps, n_episodes, n_skipped_loops
   ≥ 0, theta finite in rows 0..n_updates and NaN after them, theta_final finite and (bitwise)
   equal to theta[run, n_updates]; a pending run (status -1, only in shard files) holds either
   those values or the fill value -1 in cell / replicate / n_updates / the counts.
   Limits: every dimension length (checked before the dimension is read), `replicates`, the number
   of sweep axes, the bytes of `study_name`, of each agent name, of `config_toml` and of
   `command_line` lie within the study limits (hmco.limits, generated from engine/limits.hpp: what a
   valid study can produce, and what every C++ reader accepts).
3. config_toml: hmco.toml_limits' bounds (16 MiB of text, 16 dotted parts in one key, 16 levels of
   nested arrays / inline tables; tomllib would otherwise hang or recurse), then tomllib; then the
   file must be the study its config describes (hmco.study_match: dimensions, study_name, seed,
   streams, replicates, parameter and agent names, sweep axes and their values, the adapting
   human's variables), so a replaced config is refused instead of read under the wrong study.
4. After xarray (engine h5netcdf) has read the file: every schema variable has its dimensions and
   decoded dtype (n_loop_episodes becomes float64 with NaN padding).

Memory: a valid file whose variables do not fit in the memory there is (MemAvailable) raises
MemoryError naming the path and both sizes, after the dimension lengths are read and before any
of their size is allocated (a shard file holds the whole study's run dimension).

Decorations of the returned Dataset:

* sweep axes (root attribute `sweep_axes`, variables on dim `cell`) become coordinates on `cell`,
  and each is also broadcast per run as the coordinate `<axis>_run` (dim `run`; a pending run gets
  the value of its cell run // replicates);
* `status` keeps its int8 code; `status_label` (dim `run`, strings from `flag_meanings`) is added as
  a coordinate, and `status_categorical(ds)` returns a pandas Categorical;
* `param_name`, `param_units` and `agent_name` become coordinates on `param` / `agent`;
* `ds.attrs["config"]` is the resolved study config parsed from `config_toml`, `ds.attrs["path"]`
  the path.

Index arguments: `cell_label(ds, c)` raises CellIndexError (an IndexError) for a cell outside
0..n_cells-1 (negative ones included), with a message naming the path and the allowed range, and
TypeError for a non-integer; `per_run` / `per_cell` raise CellIndexError for a dataset whose
cell(run) points outside its cells (possible only for a dataset not made by load).
"""
from __future__ import annotations

import operator
import os
import re
import stat
import tomllib
import zlib

import numpy as np

from . import _run_schema, limits, reader_process, study_match, toml_limits

SCHEMA_VERSION = 3
OLDEST_SCHEMA_VERSION = 2       # still read (analysis/results/schema.hpp kOldestSchemaVersion)
OUTPUT_ROLE = "scenario output"  # attribute hmco_role of a scenario output
MAX_OUTPUTS = 64                 # analysis/results/schema.hpp kMaxOutputs
SCHEMA2_OUTPUTS = _run_schema.SCHEMA2_OUTPUTS
# Schema 2's fixed variables: the adapting human's existed only with one, the others in every file.
_SCHEMA2_HUMAN = ("human_kp", "human_kp_final")
_SCHEMA2_EVERY_FILE = tuple(dict.fromkeys(s2 for outs in SCHEMA2_OUTPUTS.values() for (_, s2, _, _, _) in outs
                                          if s2 not in _SCHEMA2_HUMAN))

# The user block (analysis/results/file_checksum.hpp).
USER_BLOCK_BYTES = 512
USER_BLOCK_MAGIC = b"HMCO-RESULT\n"
JOURNAL_MAGIC = b"HMCOJRNL"
HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
_CRC_PIECE_BYTES = 1 << 20
_BLOCK_TEXT = re.compile(rb"HMCO-RESULT\ncrc32 ([0-9a-f]{8})\nsize (0|[1-9][0-9]{0,18})\n")

DIMENSIONS = ("run", "update", "param", "cell", "agent", "episode")  # episode is optional
# Per-run variables (dimensions, element kind and size, _FillValue attribute or None), the optional ones
# (episode_return with its dimension; the adapting human's, added to schema 2 later: NaN when an older
# file lacks them) and the HDF5 names: generated from analysis/results/schema.hpp (_run_schema.py).
RUN_VARIABLES = _run_schema.RUN_VARIABLES
OPTIONAL_VARIABLES = _run_schema.OPTIONAL_VARIABLES
STRING_VARIABLES = {"param_name": ("param",), "param_units": ("param",), "agent_name": ("agent",)}
DESIGN_POINT = "design_point"  # int32 (cell) with a [design] (FORMAT.md §4.3); a reserved name
# Variables with a leading `run` dimension that every schema-v2 file has (episode_return is optional).
REQUIRED_VARIABLES = tuple(n for n in RUN_VARIABLES if n not in OPTIONAL_VARIABLES) + tuple(STRING_VARIABLES)
_H5_NAME = _run_schema.H5_NAMES
# Attributes by which xarray would change the values it reads; the schema has none of them.
_DECODING_ATTRIBUTES = ("scale_factor", "add_offset", "missing_value", "_Unsigned")
STATUS_LABELS_DEFAULT = {-1: "pending", 0: "converged", 1: "max_updates", 2: "budget", 3: "diverged"}
STATUS_CODES = tuple(STATUS_LABELS_DEFAULT)
_THETA_BLOCK_BYTES = 8 << 20  # theta is checked this many bytes of runs at a time
# HDF5 filters hmco writes (deflate, shuffle, Fletcher-32); a dataset behind any other is refused.
_WRITTEN_FILTERS = {1: "deflate", 2: "shuffle", 3: "Fletcher-32"}


class FormatError(ValueError):
    """The file is not a readable hmco result file of the supported schema version."""


class CellIndexError(IndexError):
    """A cell index outside 0..n_cells-1 (the message names the allowed range)."""


# ------------------------------------------------------------------------------------------------
# 1. The user block

def _open_regular(path: str):
    """The file opened for reading; FormatError if it is missing or not a regular file."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise FormatError(f"{path}: no such file") from None
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror or e})") from e
    if not stat.S_ISREG(st.st_mode):
        raise FormatError(f"{path}: not a regular file")
    try:  # O_NONBLOCK: never wait on a FIFO swapped in after the stat
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror or e})") from e
    f = os.fdopen(fd, "rb")
    if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):
        f.close()
        raise FormatError(f"{path}: not a regular file")
    return f


def _journal_error(path: str) -> FormatError:
    return FormatError(f"{path}: the journal of an unfinished `hmco run` (HMCOJRNL), not a result file: "
                       "`hmco summarize` reads it as it is; finish the run with `hmco run ... --resume`")


def _no_block_error(path: str, head: bytes, size: int) -> FormatError:
    if head.startswith(JOURNAL_MAGIC):
        return _journal_error(path)
    if head.startswith(HDF5_SIGNATURE) or head[USER_BLOCK_BYTES:].startswith(HDF5_SIGNATURE):
        return FormatError(f"{path}: an HDF5 file without hmco's HMCO-RESULT checksum block: not an hmco result "
                           f"file of schema {OLDEST_SCHEMA_VERSION} or later (written by another program, or by an "
                           f"hmco older than result schema {OLDEST_SCHEMA_VERSION})")
    if 0 < size < USER_BLOCK_BYTES and (head.startswith(USER_BLOCK_MAGIC) or USER_BLOCK_MAGIC.startswith(head)):
        return FormatError(f"{path}: the file has {size} bytes, fewer than its {USER_BLOCK_BYTES}-byte "
                           "HMCO-RESULT block (truncated)")
    if size == 0:
        return FormatError(f"{path}: empty file, not an hmco result file")
    return FormatError(f"{path}: not an hmco result file (it starts with neither the HMCO-RESULT block nor an "
                       "HDF5 signature; not an HDF5 file)")


def check_file_checksum(path) -> None:
    """Checks the HMCO-RESULT user block of `path` (see the module docstring); raises FormatError."""
    path = os.fspath(path)
    with _open_regular(path) as f:
        size = os.fstat(f.fileno()).st_size
        try:
            head = f.read(USER_BLOCK_BYTES + len(HDF5_SIGNATURE))
        except OSError as e:
            raise FormatError(f"{path}: cannot read the file ({e.strerror or e})") from e
        block = head[:USER_BLOCK_BYTES]
        if len(block) < USER_BLOCK_BYTES or not block.startswith(USER_BLOCK_MAGIC):
            raise _no_block_error(path, head, size)
        m = _BLOCK_TEXT.fullmatch(block.split(b"\0", 1)[0])
        if m is None:
            raise FormatError(f"{path}: the HMCO-RESULT block at the file's start is damaged")
        crc_stored, size_stored = int(m[1], 16), int(m[2])
        if size_stored != size:
            raise FormatError(f"{path}: the file has {size} bytes but was written with {size_stored} "
                              "(truncated or appended to)")
        crc, at = 0, USER_BLOCK_BYTES
        try:
            f.seek(at)
            while at < size:
                piece = f.read(min(_CRC_PIECE_BYTES, size - at))
                if not piece:
                    raise FormatError(f"{path}: the file ended while its checksum was computed (truncated?)")
                crc = zlib.crc32(piece, crc)
                at += len(piece)
        except OSError as e:
            raise FormatError(f"{path}: cannot read the file ({e.strerror or e})") from e
    if crc != crc_stored:
        raise FormatError(f"{path}: checksum mismatch (crc32 {crc:08x}, written as {crc_stored:08x}): the file was "
                          "damaged or modified after hmco wrote it")


def _refuse_journal(path: str) -> None:
    """Without the checksum: still name a journal (and a missing / irregular file) clearly."""
    with _open_regular(path) as f:
        try:
            head = f.read(len(JOURNAL_MAGIC))
        except OSError as e:
            raise FormatError(f"{path}: cannot read the file ({e.strerror or e})") from e
    if head == JOURNAL_MAGIC:
        raise _journal_error(path)


# ------------------------------------------------------------------------------------------------
# 2. The schema

class _Checker:
    """Checks an open h5py.File against the schema; `fail` makes the FormatError."""

    def __init__(self, path: str, f):
        self.path, self.f = path, f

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
            missing = [n for n in _SCHEMA2_EVERY_FILE if self.dataset(n) is None]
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
        reserved = {*DIMENSIONS, *RUN_VARIABLES, *STRING_VARIABLES, *_H5_NAME.values(), DESIGN_POINT, "status_label"}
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
                if code not in _WRITTEN_FILTERS:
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
        _check_memory(self.path, lengths, len(self.output_names()))  # before anything of that size is read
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
        for a in _DECODING_ATTRIBUTES:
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

    def variables(self, lengths: dict[str, int]) -> dict[str, object]:
        import h5py

        wanted = [n for n in RUN_VARIABLES if n != "episode_return" or "episode" in lengths]
        if "episode" not in lengths and self.dataset("episode_return") is not None:
            raise self.fail("variable 'episode_return' exists but dimension 'episode' does not")
        found = {n: self.dataset(_H5_NAME.get(n, n)) for n in (*wanted, *STRING_VARIABLES)}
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
        reserved = {*DIMENSIONS, *RUN_VARIABLES, *STRING_VARIABLES, *_H5_NAME.values(), DESIGN_POINT, "status_label"}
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

    # --- values ---------------------------------------------------------------------------------

    def first(self, bad, name: str, values, what: str) -> None:
        """Fails for the first run where `bad` holds; `what` is formatted with run and value."""
        idx = np.flatnonzero(bad)
        if idx.size:
            r = int(idx[0])
            raise self.fail(f"variable '{name}' {what.format(run=r, value=values[r])}")

    def values(self, lengths: dict[str, int], found: dict, replicates: int) -> None:
        R, U = lengths["run"], lengths["update"]
        v = {n: np.asarray(self.read(found[n])).astype(np.int64)
             for n in ("status", "cell", "replicate", "n_updates", "n_episodes", "n_steps", "n_skipped_loops")}
        status = v["status"]
        self.first(~np.isin(status, STATUS_CODES), "status", status,
                   "holds {value} at run {run}, outside the flag values -1..3")
        self.status_flags(found["status"])
        done = status != -1
        runs = np.arange(R, dtype=np.int64)
        for name, expected, rule in (("cell", runs // replicates, "run // replicates"),
                                     ("replicate", runs % replicates, "run % replicates")):
            x = v[name]
            self.first(done & (x != expected), name, x,
                       "is {value} at run {run}, but must be " + rule + f" (replicates = {replicates}; "
                       f"cell-major: run = cell*replicates + replicate)")
            self.first(~done & (x != expected) & (x != -1), name, x,
                       "is {value} at pending run {run}: neither -1 (not written) nor " + rule)
        n = v["n_updates"]
        self.first(done & ((n < 0) | (n > U - 1)), "n_updates", n,
                   "is {value} at run {run}, outside 0.." + f"{U - 1} (the trace has {U} rows)")
        self.first(~done & ((n < -1) | (n > U - 1)), "n_updates", n,
                   "is {value} at pending run {run}, outside -1.." + f"{U - 1}")
        for name in ("n_episodes", "n_steps", "n_skipped_loops"):
            x = v[name]
            self.first(done & (x < 0), name, x, "is {value} at run {run}, negative")
            self.first(~done & (x < -1), name, x, "is {value} at pending run {run}, below the fill value -1")
        self.theta(found["theta"], found["theta_final"], done, n, lengths)

    def theta(self, d_theta, d_final, done, n_updates, lengths) -> None:
        R, U, P = lengths["run"], lengths["update"], lengths["param"]
        block = max(1, _THETA_BLOCK_BYTES // max(1, U * P * 8))
        rows = np.arange(U)[None, :]
        for lo in range(0, R, block):
            hi = min(R, lo + block)
            fin = done[lo:hi]
            if not fin.any():
                continue
            theta = np.ascontiguousarray(d_theta[lo:hi], dtype=np.float64)
            final = np.ascontiguousarray(d_final[lo:hi], dtype=np.float64)
            n = n_updates[lo:hi]
            used = rows <= n[:, None]
            for bad, what in ((fin[:, None] & used & ~np.isfinite(theta).all(axis=2),
                               "is not finite at run {run}, update {u} (rows 0..n_updates = {n} must be finite)"),
                              (fin[:, None] & ~used & ~np.isnan(theta).all(axis=2),
                               "holds values at run {run}, update {u}, after n_updates = {n} (must be NaN)")):
                idx = np.argwhere(bad)
                if idx.size:
                    r, u = int(idx[0][0]), int(idx[0][1])
                    raise self.fail("variable 'theta' " + what.format(run=lo + r, u=u, n=int(n[r])))
            idx = np.flatnonzero(fin & ~np.isfinite(final).all(axis=1))
            if idx.size:
                raise self.fail(f"variable 'theta_final' is not finite at run {lo + int(idx[0])}")
            last = theta[np.arange(hi - lo), np.clip(n, 0, U - 1)]
            differs = (last.view(np.uint64) != final.view(np.uint64)).any(axis=1) if P else np.zeros(hi - lo, bool)
            idx = np.flatnonzero(fin & differs)
            if idx.size:
                r = int(idx[0])
                raise self.fail(f"variable 'theta_final' at run {lo + r} differs from theta at update n_updates = "
                                f"{int(n[r])}")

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
        if lengths["run"] != lengths["cell"] * replicates:
            raise self.fail(f"{lengths['run']} runs, but {lengths['cell']} cells × {replicates} replicates = "
                            f"{lengths['cell'] * replicates}")
        self.values(lengths, found, replicates)
        return _parse_config(self.path, config_text), lengths, axes, replicates

    def strings(self, d, name: str) -> list[str]:
        try:
            return [str(v) for v in d.asstr()[...].tolist()]
        except (UnicodeDecodeError, ValueError, TypeError) as e:
            raise self.fail(f"variable '{name}' does not hold UTF-8 strings ({e})") from None

    def against_config(self, config: dict, lengths: dict, axes: list[str], replicates: int) -> None:
        """The file's structure against the study its own config_toml describes (hmco.study_match);
        after check()."""
        import h5py

        reserved = {*DIMENSIONS, *RUN_VARIABLES, *STRING_VARIABLES, *_H5_NAME.values(), DESIGN_POINT}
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
            "streams": self.attr_str(attrs, "streams", "root attribute"),
            "cells_correlated": self.attr_int(attrs, "cells_correlated", "root attribute") != 0,
            "axes": [],
            # A built-in's adapting human: its outputs that schema 2 stored as human_kp / human_kp_final.
            "human": any(name in self.found_outputs for name in _human_outputs(expected.kind, self.schema)),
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


def _human_outputs(kind: str, schema: int) -> list[str]:
    """The variables of built-in `kind` that hold its adapting human: the outputs it declares in their
    place (schema 3), or schema 2's human_kp, human_kp_final."""
    return [name if schema >= 3 else s2 for (name, s2, _, _, _) in SCHEMA2_OUTPUTS.get(kind, ())
            if s2 in _SCHEMA2_HUMAN]


def load_bytes(lengths: dict[str, int], outputs: int = 0) -> int:
    """Bytes the per-run variables of a file with these dimension lengths take in memory once
    loaded (the dimension scales, every variable of RUN_VARIABLES and `outputs` scenario outputs,
    counted per update; n_loop_episodes decoded to float64, as xarray does)."""
    total = sum(8 * n for n in lengths.values()) + 8 * outputs * lengths.get("run", 0) * lengths.get("update", 0)
    for name, (dims, kind, size, fill) in RUN_VARIABLES.items():
        if any(d not in lengths for d in dims):
            continue
        count = 1
        for d in dims:
            count *= lengths[d]
        total += count * (8 if fill is not None else size)
    return total


def _available_memory() -> int | None:
    """MemAvailable of /proc/meminfo in bytes; None where it cannot be read."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


def _check_memory(path: str, lengths: dict[str, int], outputs: int = 0) -> None:
    """MemoryError, before anything is allocated, if loading the file needs more memory than there
    is (a valid shard file of a huge study, or a file whose dimensions claim one)."""
    need, available = load_bytes(lengths, outputs), _available_memory()
    if available is not None and need > available:
        raise MemoryError(f"{path}: holding its {lengths.get('run', 0)} runs in memory needs {need} bytes, "
                          f"{available} available")


def _parse_config(path: str, text: str) -> dict:
    try:
        toml_limits.check(text)
    except toml_limits.TomlLimitError as e:
        raise FormatError(f"{path}: root attribute 'config_toml' exceeds a limit ({e.limit}): {e}") from None
    try:
        return tomllib.loads(text)
    except (tomllib.TOMLDecodeError, RecursionError, ValueError) as e:
        raise FormatError(f"{path}: root attribute 'config_toml' is not valid TOML ({e})") from None


def _check_schema(path: str):
    import h5py

    try:
        if not h5py.is_hdf5(path):
            raise FormatError(f"{path}: not an HDF5 file (no HDF5 signature); hmco writes HDF5 result files")
        with h5py.File(path, "r") as f:
            checker = _Checker(path, f)
            config, lengths, axes, replicates = checker.check()
            checker.against_config(config, lengths, axes, replicates)
            return config, lengths, axes, replicates, checker.found_outputs
    except FormatError:
        raise
    except (OSError, KeyError, RuntimeError, ValueError, TypeError, IndexError, OverflowError) as e:
        raise FormatError(f"{path}: HDF5 file is truncated or corrupt ({type(e).__name__}: {e})") from e


def _check_dataset(path: str, ds, lengths: dict[str, int], axes: list[str], outputs: dict) -> None:
    """4. The Dataset as xarray decoded it."""
    def fail(what):
        return FormatError(f"{path}: {what}")

    for dim, n in lengths.items():  # a dimension no variable uses (cell without a sweep) is absent
        if dim in ds.sizes and ds.sizes[dim] != n:
            raise fail(f"dimension '{dim}' reads with length {ds.sizes.get(dim)}, expected {n}")
    expected = {}
    for name, (dims, kind, size, fill) in RUN_VARIABLES.items():
        if name == "episode_return" and "episode" not in lengths:
            continue
        decoded = np.dtype(np.float64) if fill is not None else np.dtype(f"{kind}{size}")
        expected[name] = (dims, lambda dt, want=decoded: dt == want, decoded.name)
    for name, dims in outputs.items():
        expected[name] = (dims, lambda dt: dt == np.float64, "float64")
    for name, dims in STRING_VARIABLES.items():
        expected[name] = (dims, lambda dt: dt.kind in "OSU", "strings")
    for a in axes:
        expected[a] = (("cell",), lambda dt: dt.kind in "iufOSU", "numbers or strings")
    for dim in lengths:
        if dim != "cell" and dim in ds.variables:  # `cell` the variable is cell(run)
            expected[dim] = ((dim,), lambda dt: dt.kind in "iu", "integers")
    for name, (dims, ok, what) in expected.items():
        if name not in ds.variables:
            raise fail(f"variable '{name}' is missing after reading the file as NetCDF-4")
        var = ds.variables[name]
        if var.dims != dims:
            raise fail(f"variable '{name}' has dimensions {var.dims}, expected {dims}")
        if not ok(var.dtype):
            raise fail(f"variable '{name}' reads as {var.dtype}, expected {what}")


# ------------------------------------------------------------------------------------------------
# Loading

def status_labels(ds) -> dict[int, str]:
    """{code: label} from the CF flag_values / flag_meanings of `status`."""
    attrs = ds["status"].attrs
    if "flag_values" in attrs and "flag_meanings" in attrs:
        values = np.atleast_1d(attrs["flag_values"]).astype(int)
        meanings = str(attrs["flag_meanings"]).split()
        if len(values) == len(meanings):
            return dict(zip(values.tolist(), meanings))
    return dict(STATUS_LABELS_DEFAULT)


def status_categorical(ds):
    """`status` as a pandas Categorical with every flag meaning as a category (ordered by code)."""
    import pandas as pd

    labels = status_labels(ds)
    cats = [labels[k] for k in sorted(labels)]
    return pd.Categorical([labels.get(int(c), "unknown") for c in ds["status"].values], categories=cats)


def load(path, verify_checksum: bool = True) -> "xarray.Dataset":
    """Load an hmco result file fully into memory; see the module docstring for the checks and
    decorations.

    Raises FormatError (a ValueError) for a missing, irregular, journal, non-hmco, other-version,
    damaged, truncated, extended, schema-violating or crafted file (one that crashes libhdf5
    included: it is parsed in a child process, hmco.reader_process); the message starts with the
    path. verify_checksum=False skips the whole-file checksum (for tests of the structural checks).
    """
    import h5netcdf  # noqa: F401 -- loaded here, so that the reader process (a fork) has them
    import h5py  # noqa: F401
    import xarray  # noqa: F401

    path = os.fspath(path)
    if verify_checksum:
        check_file_checksum(path)
    else:
        _refuse_journal(path)
    return reader_process.run(path, _read_checked)


def _read_checked(path: str):
    """Steps 2-4 of the module docstring and the decorations; runs in the reader process."""
    import h5py
    import xarray as xr

    if hasattr(h5py.h5pl, "set_loading_state"):  # no filter plugin is loaded on behalf of a file (and the
        h5py.h5pl.set_loading_state(0)         # filter check of _Checker.links refuses their datasets first)
    config, lengths, axes, replicates, outputs = _check_schema(path)
    try:
        with xr.open_dataset(path, engine="h5netcdf") as raw:
            ds = raw.load()
    except Exception as e:  # h5netcdf raises various types for damaged files
        raise FormatError(f"{path}: cannot be read as NetCDF-4 ({type(e).__name__}: {e})") from e
    _check_dataset(path, ds, lengths, axes, outputs)
    kind = str(config.get("scenario", {}).get("kind", "joystick"))
    declared = SCHEMA2_OUTPUTS.get(kind, ())
    if int(ds.attrs.get("hmco_schema_version", SCHEMA_VERSION)) < 3:
        # Schema 2: its scenario's outputs under the names the scenario declares (the joystick's
        # human_kp is its human_x); the fixed variables it does not declare (a joystick's NaN zeta) go.
        legacy = dict(outputs)
        ds = ds.rename({s2: name for (name, s2, _, _, _) in declared if s2 in legacy and s2 != name})
        outputs = {name: legacy[s2] for (name, s2, _, _, _) in declared if s2 in legacy}
        ds = ds.drop_vars([n for n in legacy if n not in outputs and n in ds.variables])
        for (name, _, _, long_name, units) in declared:
            if name in ds.variables:
                ds[name].attrs.update({"long_name": long_name, "units": units, "hmco_role": OUTPUT_ROLE})
    # A built-in's declared outputs the file lacks (no adapting human) read as NaN, as they always have.
    for (name, _, per_update, long_name, units) in declared:
        if name not in ds.variables:
            dims = ("run", "update") if per_update else ("run",)
            ds[name] = (dims, np.full(tuple(lengths[d] for d in dims), np.nan),
                        {"long_name": long_name, "units": units, "hmco_role": OUTPUT_ROLE})
    ds.attrs["scenario_outputs"] = list(outputs)

    ds.attrs["config"] = config
    ds.attrs["path"] = path
    cells = np.arange(lengths["run"]) // replicates  # = cell(run) for every finished run
    coords = {}
    for a in axes:
        coords[a + "_run"] = ("run", ds[a].values[cells], dict(ds[a].attrs))
    labels = status_labels(ds)
    coords["status_label"] = ("run", np.array([labels[int(c)] for c in ds["status"].values], dtype=object))
    ds = ds.set_coords([n for n in ("param_name", "param_units", "agent_name", *axes) if n in ds.variables])
    ds = ds.assign_coords(coords)
    return ds


def sweep_axes(ds) -> list[str]:
    """Sweep-axis variable names in axis order (empty for a study without a sweep)."""
    return str(ds.attrs.get("sweep_axes", "")).split()


def n_cells(ds) -> int:
    if "cell" in ds.sizes:
        return int(ds.sizes["cell"])
    return int(ds["cell"].values.max()) + 1 if ds.sizes["run"] else 0


def _cell_index(ds, c) -> int:
    """`c` as a cell index of `ds`; CellIndexError outside 0..n_cells-1, TypeError for a non-integer."""
    if isinstance(c, (bool, np.bool_)):
        raise TypeError(f"cell index must be an integer, not {type(c).__name__}")
    try:
        i = operator.index(c)
    except TypeError:
        raise TypeError(f"cell index must be an integer, not {type(c).__name__}") from None
    C = n_cells(ds)
    if not 0 <= i < C:
        allowed = f"cells 0..{C - 1}" if C else "no cells"
        raise CellIndexError(f"{ds.attrs.get('path', '?')}: cell {i} is out of range: the file has {allowed}")
    return i


def _run_cells(ds) -> np.ndarray:
    """Cell index of every run: cell(run), or run // replicates for a pending run (cell -1)."""
    cells = np.asarray(ds["cell"].values).astype(np.int64)
    pending = cells < 0
    replicates = int(np.asarray(ds.attrs.get("replicates", 0)).reshape(-1)[0]) if "replicates" in ds.attrs else 0
    if pending.any() and replicates > 0 and "run" in ds.coords:
        cells = np.where(pending, np.asarray(ds["run"].values).astype(np.int64) // replicates, cells)
    C = n_cells(ds)
    bad = np.flatnonzero((cells < 0) | (cells >= C))
    if bad.size:
        allowed = f"cells 0..{C - 1}" if C else "no cells"
        raise CellIndexError(f"{ds.attrs.get('path', '?')}: run {int(bad[0])} has cell {int(cells[bad[0]])}, "
                             f"out of range: the file has {allowed}")
    return cells


def scenario_kind(ds) -> str:
    return ds.attrs["config"]["scenario"]["kind"]


def study_name(ds) -> str:
    return str(ds.attrs.get("study_name", ds.attrs["config"]["study"]["name"]))


def config_value(config: dict, key: str):
    """Value of the dotted config `key` ("scenario.twist_deg", "agents.machine.init.kd")."""
    parts = key.split(".")
    node = config
    i = 0
    while i < len(parts):
        p = parts[i]
        if isinstance(node, list):  # [[agents]]: address by name
            match = [a for a in node if isinstance(a, dict) and a.get("name") == p]
            if not match:
                raise KeyError(key)
            node = match[0]
        elif isinstance(node, dict) and p in node:
            node = node[p]
        else:
            raise KeyError(key)
        i += 1
    return node


def per_run(ds, key: str) -> np.ndarray:
    """Per-run values (length = runs) of a sweep axis or config key.

    `key` may be a sweep-axis variable name ("twist_deg", "machine_sigma"), the config key of a sweep
    axis ("scenario.twist_deg"), or any other dotted config key, whose single value is broadcast.
    A short name that is not an axis is looked up in [scenario], [learning] and [study].
    """
    for a in sweep_axes(ds):
        if key == a or key == ds[a].attrs.get("config_key"):
            return np.asarray(ds[a].values)[_run_cells(ds)]
    config = ds.attrs["config"]
    candidates = [key] if "." in key else [f"{s}.{key}" for s in ("scenario", "learning", "study")]
    for k in candidates:
        try:
            value = config_value(config, k)
        except KeyError:
            continue
        return np.full(ds.sizes["run"], value, dtype=object if isinstance(value, str) else float)
    raise KeyError(f"{ds.attrs.get('path', '?')}: '{key}' is neither a sweep axis nor a config key")


def per_cell(ds, key: str) -> np.ndarray:
    """Per-cell values of a sweep axis or config key (length = cells)."""
    values = per_run(ds, key)
    C = n_cells(ds)
    out = np.full(C, np.nan, dtype=values.dtype) if values.dtype.kind == "f" else np.empty(C, dtype=values.dtype)
    out[_run_cells(ds)] = values
    return out


def cell_label(ds, c: int) -> str:
    """"start=fixed, twist_deg=10" for cell c (empty for a study without a sweep).

    Raises CellIndexError (an IndexError) for c outside 0..n_cells-1, TypeError for a non-integer c.
    """
    c = _cell_index(ds, c)
    parts = []
    for a in sweep_axes(ds):
        v = ds[a].values[c]
        if isinstance(v, (float, np.floating)):
            v = f"{float(v):g}"
        parts.append(f"{a}={v}")
    return ", ".join(parts)
