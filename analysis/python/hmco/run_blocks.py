"""The value checks hmco.load runs when a variable is read, not when the file is opened: those of
every per-run variable but status and the run scale (FORMAT.md §11 "Checked when read").

Why: a result file stores runs in chunks of 64, and libhdf5 spends about 10 µs on each chunk
however small, so checking every value of a 10⁶-run file costs seconds per variable (it was 9-11 s
per open, the C++ checks and then Python's decoding of every variable); many analyses read a few
variables. Opening now checks the structure, the config and status (status_label is built from it).

How: each lazily checked variable is split into blocks of runs (_BLOCK_BYTES of it, its runs' rows
whole). The first read that touches a block not yet checked checks it first, in a reader process
(hmco.reader_process), on the Dataset's own open file (the descriptor `fd`, its identity checked):
the child reads the block whole and runs hmco.check_values.check_block on it; only when it found
nothing is the block marked checked (in this object, for this open file), and the read goes on
here. Groups: theta with theta_final (theta_final is theta[run, n_updates]); a trace reads and
checks n_updates with it.

Safety: no value a user can observe escapes the checks. The Dataset's arrays for these variables
are hmco.checked_store.CheckedArray, and every read of them — xarray's indexing, .values, .load(),
to_netcdf, dask's chunks — first checks the blocks of the runs it selects. A read touches only the
chunks that hold runs of those blocks, and each of those chunks libhdf5 located, inflated and
Fletcher-32-checked in the child first, from the same open file, and its values passed there; so
neither a bad value nor a chunk that crashes libhdf5 reaches this process. A block that fails is
never marked, so every later read touching it raises the same FormatError.
"""
from __future__ import annotations

import os
import threading
import weakref

import numpy as np

from .file_access import Identity

_BLOCK_BYTES = 8 << 20  # of a variable's (decoded) values checked in one block of runs
# Checked as one group: theta_final's value is defined by theta's (theta[run, n_updates]).
_GROUPS = (("theta", "theta_final"),)


# Over `run` and checked at open: status (status_label is built from it) and the dimension scale.
_AT_OPEN = frozenset({"status", "run"})


def lazily_checked(name: str, dims: tuple) -> bool:
    """Whether a variable is checked when read: every one over `run` but those of _AT_OPEN."""
    return len(dims) >= 1 and dims[0] == "run" and name not in _AT_OPEN


class RunChecks:
    """Which blocks of runs of the lazily checked variables of one open file were checked, and the
    checking of the others when a read needs them."""

    def __init__(self, path: str, identity: Identity, fd: int, lengths: dict, replicates: int, variables: dict,
                 status, cells, ragged: bool):
        """variables: {name: dims} of the file's variables (NetCDF names); fd: a descriptor of the
        open file (this object closes it), which the reader process reads; status, cells, ragged:
        hmco.reading.Checked's (checked at open)."""
        self.path, self.identity, self.fd, self.lengths = path, identity, fd, dict(lengths)
        self.replicates, self.status, self.cells, self.ragged = replicates, status, cells, ragged
        self._finalize = weakref.finalize(self, os.close, fd)
        self._lock = threading.Lock()
        lazy = {n: tuple(d) for n, d in variables.items() if lazily_checked(n, tuple(d))}
        self.group_of, self.members = {}, {}
        for group in _GROUPS:
            if all(n in lazy for n in group):
                for n in group:
                    self.group_of[n] = group[0]
                self.members[group[0]] = list(group)
        for n in lazy:
            if n not in self.group_of:
                self.group_of[n] = n
                self.members[n] = [n]
        runs = self.lengths["run"]
        self.dims = lazy
        self.block, self.checked = {}, {}
        for g, names in self.members.items():
            row = sum(8 * int(np.prod([self.lengths[d] for d in lazy[n][1:]], dtype=np.int64)) for n in names)
            self.block[g] = max(1, _BLOCK_BYTES // max(1, row))
            self.checked[g] = np.zeros(-(-runs // self.block[g]), dtype=bool)

    def close(self) -> None:
        self._finalize()

    def is_lazy(self, name: str) -> bool:
        return name in self.group_of

    def blocks(self, name: str, runs) -> np.ndarray:
        """The block numbers of variable `name` that the run index `runs` (an int, slice or integer
        array, as xarray's indexers hold it) touches."""
        block, n = self.block[self.group_of[name]], self.lengths["run"]
        if isinstance(runs, slice):
            r = range(*runs.indices(n))
            if not len(r):
                return np.zeros(0, dtype=np.int64)
            lo, hi = min(r[0], r[-1]), max(r[0], r[-1])
            return np.arange(lo // block, hi // block + 1, dtype=np.int64)
        idx = np.asarray(runs, dtype=np.int64).reshape(-1)
        idx = np.where(idx < 0, idx + n, idx)
        return np.unique(idx[(idx >= 0) & (idx < n)] // block)

    def ensure(self, name: str, runs) -> None:
        """Checks the blocks of `name` that `runs` touches and that are not checked yet; FormatError."""
        self._check({self.group_of[name]: self.blocks(name, runs)})

    def ensure_all(self, names=None) -> None:
        """Every block of the lazily checked variables `names` (default: all), in one reader process."""
        groups = self.checked if names is None else {self.group_of[n] for n in names if n in self.group_of}
        self._check({g: np.arange(len(self.checked[g])) for g in groups})

    def _check(self, wanted: dict) -> None:
        from . import reader_process, reading

        with self._lock:
            todo = {}
            for g, blocks in wanted.items():
                blocks = blocks[~self.checked[g][blocks]]
                if blocks.size:
                    b, runs = self.block[g], self.lengths["run"]
                    todo[g] = ([(n, self.dims[n]) for n in self.members[g]],
                               [(int(k) * b, min(runs, (int(k) + 1) * b)) for k in blocks])
            if not todo:
                return
            reader_process.run(self.path, reading.check_blocks, self.identity, self.fd, list(todo.values()),
                               self.lengths, self.replicates, self.status, self.cells, self.ragged,
                               fds=(self.fd,))
            for g, blocks in wanted.items():
                self.checked[g][blocks] = True
