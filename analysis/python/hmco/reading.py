"""Opening a result file with libhdf5 once step 1 passed (hmco.file_access): the checks of steps 2-4
in the reader process (validate), and the lazy Dataset in this process (open_checked_dataset).

Every open goes through open_h5, which compares the descriptor libhdf5 opened with the identity
step 1 recorded, so a file replaced between the checks and the Dataset is refused. xarray gets
that one open file (never the path), so it cannot reopen another file under the same name later.
"""
from __future__ import annotations

import os
from typing import NamedTuple

import numpy as np

from .checks import check_schema
from .errors import FormatError
from .file_access import Identity, check_identity
from .schema import RUN_VARIABLES, STRING_VARIABLES

_OWN_FDS = "/proc/self/fd"  # a descriptor's file by name (Linux): the C++ checks open the file checked here
_BLOCK_BYTES = 8 << 20  # the reader process decodes every variable this many bytes of runs at a time


class Checked(NamedTuple):
    """What the reader process found, for building the Dataset (and checking its values when read)."""
    lengths: dict
    axes: list
    replicates: int
    outputs: dict  # {name: dims} of the scenario outputs in the file
    kind: str      # scenario.kind of config_toml
    schema: int
    status: object  # the status codes (int8, per run), checked: status_label and the checks when read
    cells: object   # the cell of every run (int64): cell-major, ragged in a precision study's file
    ragged: bool    # a precision study's file: cell_replicates(cell) runs per cell (FORMAT.md §4.4)


def open_h5(path: str, identity: Identity):
    """h5py.File of `path`, the very file of `identity`; FormatError otherwise."""
    import h5py

    if not h5py.is_hdf5(path):
        raise FormatError(f"{path}: not an HDF5 file (no HDF5 signature); hmco writes HDF5 result files")
    f = h5py.File(path, "r")
    try:
        check_identity(path, f.id.get_vfd_handle(), identity)
    except BaseException:
        f.close()
        raise
    return f


def as_dataset(f, chunks=None, checks_for=None):
    """The lazy xarray.Dataset of the open h5py.File `f` (decoded as NetCDF-4 by h5netcdf); with
    checks_for({name: dims}) -> hmco.run_blocks.RunChecks, its lazily checked variables check what
    they read first (hmco.checked_store)."""
    import h5netcdf
    import xarray as xr

    file = h5netcdf.File(f.id, "r", decode_vlen_strings=True)
    if checks_for is None:
        store = xr.backends.H5NetCDFStore(file)
    else:
        from .checked_store import CheckedStore

        store = CheckedStore(file, checks_for({name: v.dimensions for name, v in file.variables.items()}))
    return xr.open_dataset(store, chunks=chunks)


def native_checks():
    """hmco._core when it is built and HMCO_PYTHON_CHECKS is unset or 0, else None (the checks of
    hmco.checks and hmco.check_values). Called before the reader process starts, so a fork has it."""
    if os.environ.get("HMCO_PYTHON_CHECKS", "0") not in ("", "0") or not os.path.isdir(_OWN_FDS):
        return None
    from .study import _core

    try:
        return _core()
    except ImportError:
        return None


def check_natively(core, path: str, identity: Identity, runs: bool = False) -> None:
    """Steps 2-3 by the C++ reader (hmco._core.check_result_file, which parses in a reader process of
    its own), on the very file of `identity`: it opens the descriptor checked here, not the name, and
    its messages name `path`. runs=False: the structure, not the values hmco.run_blocks checks when read."""
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NONBLOCK", 0))
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror or e})") from e
    try:
        check_identity(path, fd, identity)
        own = f"{_OWN_FDS}/{fd}"
        try:
            core.check_result_file(own, False, runs)  # the checksum: step 1, on this same file
        except FormatError as e:
            text = str(e)
            raise FormatError(path + text[len(own):] if text.startswith(own) else text) from None
        except MemoryError as e:
            text = str(e)
            raise MemoryError(path + text[len(own):] if text.startswith(own) else text) from None
    finally:
        os.close(fd)


def validate(path: str, identity: Identity, lazy: bool = True, native: bool = False) -> Checked:
    """Steps 2-4 of hmco.io's checks but the values checked when read (hmco.run_blocks); the reader
    process's work (hmco.reader_process). native (when native_checks() has the module): the C++
    reader checks the structure and the config, and h5py reads only what the Dataset is built from."""
    import h5py

    core = native_checks() if native else None
    if core is not None:
        check_natively(core, path, identity)
    if hasattr(h5py.h5pl, "set_loading_state"):  # no filter plugin is loaded on behalf of a file (and the
        h5py.h5pl.set_loading_state(0)         # filter check of Checker.links refuses their datasets first)
    try:
        f = open_h5(path, identity)
    except FormatError:
        raise
    except (OSError, KeyError, RuntimeError, ValueError, TypeError) as e:
        raise FormatError(f"{path}: HDF5 file is truncated or corrupt ({type(e).__name__}: {e})") from e
    with f:
        config, lengths, axes, replicates, outputs, schema, status, cells, ragged = check_schema(path, f, lazy,
                                                                                         core is None)
        try:
            with as_dataset(f) as raw:
                check_dataset(path, raw, lengths, axes, outputs)
                decode_all(raw)
        except FormatError:
            raise
        except Exception as e:  # h5netcdf raises various types for damaged files
            raise FormatError(f"{path}: cannot be read as NetCDF-4 ({type(e).__name__}: {e})") from e
    kind = str(config.get("scenario", {}).get("kind", "joystick"))
    return Checked(lengths, axes, replicates, outputs, kind, schema, status, cells, ragged)


# Read whole by the value checks already (hmco.check_values): not decoded a second time.
_READ_BY_CHECKS = frozenset({"status"})


def decode_all(raw) -> None:
    """Every variable but the lazily checked ones (hmco.run_blocks, decoded in a reader process when
    they are read) read and decoded once, a block of runs at a time: whatever libhdf5 does with
    these bytes in this process later, it did here first (a crash here is the reader process's)."""
    from .run_blocks import lazily_checked

    for name, var in raw.variables.items():
        if name in _READ_BY_CHECKS or lazily_checked(name, var.dims):
            continue
        if not var.dims or var.dims[0] != "run":
            np.asarray(var.values)
            continue
        row = max(1, var.dtype.itemsize * (var.size // max(1, var.shape[0])))
        block = max(1, _BLOCK_BYTES // row)
        for lo in range(0, var.shape[0], block):
            np.asarray(var[lo:lo + block].values)


def check_dataset(path: str, ds, lengths: dict[str, int], axes: list[str], outputs: dict) -> None:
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


def check_blocks(path: str, identity: Identity, fd: int, todo: list, lengths: dict, replicates: int, status,
                 cells, ragged: bool) -> None:
    """The reader process's work for hmco.run_blocks: for each (variables, [(lo, hi), ...]) of `todo`,
    the value checks of those runs (hmco.check_values.check_block) on the open file `fd` (inherited
    from the caller: the Dataset's file, even if its name now points elsewhere); FormatError."""
    import h5py

    from .check_values import check_block

    check_identity(path, fd, identity)
    try:  # through the descriptor (h5py's file-object driver): a file deleted since has no name to open
        f = h5py.File(os.fdopen(os.dup(fd), "rb", buffering=0), "r")
    except (OSError, KeyError, RuntimeError, ValueError, TypeError) as e:
        raise FormatError(f"{path}: HDF5 file is truncated or corrupt ({type(e).__name__}: {e})") from e

    def fail(what):
        return FormatError(f"{path}: {what}")

    with f:
        try:
            for variables, ranges in todo:
                for lo, hi in ranges:
                    check_block(fail, f, variables, lo, hi, status, lengths, replicates, cells, ragged)
        except FormatError:
            raise
        except (OSError, KeyError, RuntimeError, ValueError, TypeError, IndexError) as e:
            raise FormatError(f"{path}: HDF5 file is truncated or corrupt ({type(e).__name__}: {e})") from e
