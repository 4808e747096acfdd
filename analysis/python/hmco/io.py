"""hmco.load: open an hmco result file (schema 3, or an older schema 2; analysis/results/schema.hpp)
as an xarray.Dataset, lazily (data read on access) once the file passed every check below. The
scenario's declared outputs (engine/scenarios/run_output.hpp) are read from the file itself (root
attribute `scenario_outputs`), so a plugin's file loads without the plugin; a schema-2 file's fixed
zeta / human_kp / human_kp_final are renamed to the outputs its built-in scenario declares
(analysis/results/FORMAT.md "Older files").

The jobs live in modules of their own, all re-exported here: hmco.schema (names and numbers of the
layout), hmco.file_access (step 1 and the file's identity), hmco.checks and hmco.check_values
(steps 2-3), hmco.memory, hmco.reading (step 4, opening), hmco.dataset (the decorations),
hmco.cells (per_run, per_cell, ...), hmco.reshape (unstack, stack), hmco.accessor (ds.hmco).

The file
    HDF5, NetCDF-4 compatible: a flat root group with the dimension scales run, update (row 0 =
    initial policy), param, cell, agent and, when some cell records episodes, episode (1-D int64,
    holding 0..n-1); the per-run variables of schema.hpp (`cell(run)` stored as
    `_nc4_non_coord_cell`, the `cell` dataset being a bare dimension); param_name / param_units
    (param), agent_name (agent) and one variable per sweep axis (cell); root attributes
    `hmco_schema_version`, `config_toml`, `replicates`, `sweep_axes`, ... The numeric datasets are
    chunked with HDF5's Fletcher-32 filter, after the 512-byte HMCO-RESULT block of
    hmco.file_access.

Checks: load(path) raises FormatError (a ValueError; the message starts with the path and names
the problem) at the first failure, and no other exception for a bad file:

1. Checksum, in this process, before libhdf5 parses a byte (so a changed, missing or appended
   byte anywhere is a FormatError, never a crash or silently different numbers): a regular file; a
   journal, a plain HDF5 file (not an hmco result file of schema 2) and anything else without the
   block are named as such; the block's text exactly as hmco writes it; `size` equal to the file's size; the CRC of
   [512, size), read in 1 MiB pieces. The NUL padding after the text is not covered.
   `load(path, verify_checksum=False)` skips this step (tests of the checks below use it); a
   journal is still named as one.
Steps 2-4 run in a reader process (hmco.reader_process, hmco.reading): a checksum can be recomputed by anyone,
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
   Values: status ∈ {-1, 0, 1, 2, 3} at open; the others when they are read (5. below).
   Limits: every dimension length (checked before the dimension is read), `replicates`, the number
   of sweep axes, the bytes of `study_name`, of each agent name, of `config_toml` and of
   `command_line` lie within the study limits (hmco.limits, generated from engine/limits.hpp: what a
   valid study can produce, and what every C++ reader accepts).
3. config_toml: hmco.toml_limits' bounds (16 MiB of text, 16 dotted parts in one key, 16 levels of
   nested arrays / inline tables; tomllib would otherwise hang or recurse), then tomllib; then the
   file must be the study its config describes (hmco.study_match: dimensions, study_name, seed,
   streams, replicates, parameter and agent names, sweep axes and their values, the adapting
   human's variables), so a replaced config is refused instead of read under the wrong study.
4. After xarray (engine h5netcdf) has opened the file: every schema variable has its dimensions and
   decoded dtype (n_loop_episodes becomes float64 with NaN padding); then every variable not
   checked when read (5.) is read and decoded once, so whatever libhdf5 does with the file's bytes
   when the lazy Dataset reads them here, it did in the reader process first.
5. When read (hmco.run_blocks): every per-run variable but status, a block of runs at a time, the
   first time a read of the Dataset touches the block: in a reader process, on the Dataset's own
   open file, the block is read whole and checked — for a finished run (status ≠ -1) cell = run //
   replicates, replicate = run % replicates, 0 ≤ n_updates ≤ updates-1, n_steps, n_episodes,
   n_skipped_loops ≥ 0, theta finite in rows 0..n_updates and NaN after them, theta_final finite
   and (bitwise) equal to theta[run, n_updates] (theta and theta_final are checked together, and
   every trace with n_updates), every other trace at its fill value after row n_updates; a pending
   run (status -1, only in shard files) holds either those values or the fill value -1 in cell /
   replicate / n_updates / the counts. The read raises the FormatError the open would have raised;
   a block that passed is not read there again. lazy=False checks every block before it returns;
   a variable the Dataset drops (a schema-2 file's undeclared zeta) is checked at open.
Who checks: with hmco._core built, steps 2-3 are the C++ reader's structure checks
(hmco._core.check_result_file(runs=False), the checks of `hmco summarize` but the runs' values:
analysis/results/result_reader.cpp), run in the reader process on the descriptor whose identity step
1 recorded; h5py then reads only what the Dataset is built from, and step 4 follows. Without the
module, or with HMCO_PYTHON_CHECKS=1, they are the Python checks described above (hmco.checks). The
values of step 5 are hmco.check_values' in both cases. They refuse the files the C++ reader's whole
check refuses, and at open alone the same as each other: tests/python/test_load_checks_agree.py, on
the golden files and every hostile variant; which faults open and are refused when read:
tests/python/test_hmco_load_lazy_checks.py.

Memory (hmco.memory): a valid file whose checks (lazy) or variables (lazy=False) do not fit in the
memory there is (MemAvailable) raises MemoryError naming the path and both sizes, after the
dimension lengths are read and before any of their size is allocated (a shard file holds the whole
study's run dimension).

Identity: the three opens (step 1, the reader process, the Dataset) must see one file (device,
inode, size, modification time; hmco.file_access): one replaced or rewritten between them is a
FormatError. The lazy Dataset keeps that file open until ds.close() (or its collection), so a file
replaced afterwards is not read either (step 5 reads that open file too); one rewritten in place
afterwards fails step 5 for the blocks not checked yet, and is read as by any reader where they were.

Index arguments: `cell_label(ds, c)` raises CellIndexError (an IndexError) for a cell outside
0..n_cells-1 (negative ones included), with a message naming the path and the allowed range, and
TypeError for a non-integer; `per_run` / `per_cell` raise CellIndexError for a dataset whose
cell(run) points outside its cells (possible only for a dataset not made by load).
"""
from __future__ import annotations

import importlib.util
import os

from . import file_access, reader_process, reading, run_blocks
# Every name hmco.io had before its jobs moved into modules of their own.
from .cells import (_cell_index, _run_cells, cell_label, config_value, n_cells, per_cell, per_run, scenario_kind,
                    study_name, sweep_axes)
from .checks import Checker as _Checker, check_schema as _check_schema, parse_config as _parse_config
from .config_attr import config
from .dataset import status_categorical, status_labels
from .errors import CellIndexError, FormatError
from .file_access import (HDF5_SIGNATURE, JOURNAL_MAGIC, USER_BLOCK_BYTES, USER_BLOCK_MAGIC, check_file_checksum)
from .memory import available_memory as _available_memory, check_memory as _check_memory, load_bytes
from .reading import check_dataset as _check_dataset
from .schema import (DECODING_ATTRIBUTES as _DECODING_ATTRIBUTES, DIMENSIONS, H5_NAMES as _H5_NAME, MAX_OUTPUTS,
                     OLDEST_SCHEMA_VERSION, OPTIONAL_VARIABLES, OUTPUT_ROLE, REQUIRED_VARIABLES, RUN_VARIABLES,
                     SCHEMA2_OUTPUTS, SCHEMA_VERSION, STATUS_CODES, STATUS_LABELS_DEFAULT, STRING_VARIABLES)
from .reshape import stack, unstack


def load(path, verify_checksum: bool = True, *, lazy: bool = True, chunks=None) -> "xarray.Dataset":
    """Open an hmco result file as an xarray.Dataset; see the module docstring for the checks and
    hmco.dataset for the decorations.

    lazy=True (the default): the variables are read from the file on access (xarray's lazy arrays);
    the Dataset keeps the file open (ds.close(), or `with hmco.load(p) as ds:`). lazy=False reads
    them all into memory and closes the file. chunks: passed to xarray (dask arrays); needs dask.

    Raises FormatError (a ValueError) for a missing, irregular, journal, non-hmco, other-version,
    damaged, truncated, extended, schema-violating, crafted (one that crashes libhdf5 included: it
    is parsed first in a child process, hmco.reader_process) or replaced file; the message starts
    with the path. A bad value of a variable checked when read (step 5) raises the FormatError from
    the read that would show it (ds["theta"].values, ds.load(), ...), however often it is tried.
    verify_checksum=False skips the whole-file checksum (for tests of the structural checks).
    """
    import h5netcdf  # noqa: F401 -- loaded here, so that the reader process (a fork) has them
    import h5py  # noqa: F401
    import xarray  # noqa: F401

    path = os.fspath(path)
    if chunks is not None and importlib.util.find_spec("dask") is None:
        raise ImportError(f"hmco.load({path!r}, chunks={chunks!r}): chunks makes dask arrays, and dask is not "
                          "installed (Debian: python3-dask); without chunks the Dataset is lazy already")
    identity = file_access.checked_identity(path, verify_checksum)
    checked = reader_process.run(path, reading.validate, identity, lazy,
                                 reading.native_checks() is not None)
    from .dataset import decorate, dropped_outputs

    try:
        f = reading.open_h5(path, identity)
    except OSError as e:
        raise FormatError(f"{path}: cannot be opened again after its checks ({e})") from e
    try:
        checks = []

        def checks_for(variables):  # {name: dims} of the file's variables
            checks.append(run_blocks.RunChecks(path, identity, os.dup(f.id.get_vfd_handle()), checked.lengths,
                                               checked.replicates, variables, checked.status, checked.cells,
                                               checked.ragged))
            return checks[0]

        ds = decorate(reading.as_dataset(f, chunks, checks_for), path, checked)
    except BaseException:
        f.close()
        raise
    try:  # what the Dataset does not show is checked now: the file is refused as every reader refuses it
        checks[0].ensure_all(dropped_outputs(checked))
    except BaseException:
        ds.close()
        f.close()
        raise
    if not lazy:
        checks[0].ensure_all()  # one reader process for all of them, not one per variable
        ds.load()
        ds.close()
    return ds
