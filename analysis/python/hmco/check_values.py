"""Step 2's value checks of hmco.io. At open only `status` (ValueChecks, a mixin of
hmco.checks.Checker, which provides fail() and read(); the Dataset's status_label is built from
it); every other per-run variable when it is read, a block of runs at a time (check_block, run by
hmco.reading.check_blocks for hmco.run_blocks). The rules are the C++ record check's
(analysis/results/record_check.cpp), for a finished run (status != -1); a pending run (status -1,
only in shard files) holds either those values or the fill value -1 in the indices and counts."""
from __future__ import annotations

import numpy as np

from .schema import H5_NAMES, STATUS_CODES

_COUNTS = ("n_episodes", "n_steps", "n_skipped_loops")


class ValueChecks:
    def status(self, found: dict) -> None:
        status = np.asarray(self.read(found["status"])).astype(np.int64)
        self.status_codes = status.astype(np.int8)  # for status_label (hmco.dataset) and the checks when read
        first(self.fail, ~np.isin(status, STATUS_CODES), "status", status, 0,
              "holds {value} at run {run}, outside the flag values -1..3")


def first(fail, bad, name: str, values, lo: int, what: str) -> None:
    """Fails for the first run where `bad` holds (runs counted from lo); `what` is formatted with
    run and value."""
    idx = np.flatnonzero(bad)
    if idx.size:
        r = int(idx[0])
        raise fail(f"variable '{name}' {what.format(run=lo + r, value=values[r])}")


def check_block(fail, f, variables, lo: int, hi: int, status, lengths: dict, replicates: int, cells,
                ragged: bool) -> None:
    """The value checks of the variables `variables` ([(name, dims)], one group of hmco.run_blocks)
    for runs [lo, hi) of the open h5py.File `f`, each read whole there; `status` is the file's and
    `cells` the cell of every run (hmco.checks.run_layout, both checked at open); `ragged`: a
    precision study's file (cell_replicates(cell) runs per cell, FORMAT.md §4.4)."""
    done = np.asarray(status[lo:hi]) != -1
    names = [n for n, _ in variables]

    def read(name):
        return np.asarray(f[H5_NAMES.get(name, name)][lo:hi])

    if names[0] in ("cell", "replicate"):
        # The run layout (hmco.checks.run_layout): cell-major, replicates per cell or cell_replicates.
        cells = np.asarray(cells)
        cell = cells[lo:hi].astype(np.int64)
        if names[0] == "cell":
            expected, rule = cell, "its cell by cell_replicates" if ragged else "run // replicates"
        else:  # a run's replicate counts from the first run of its cell
            expected = np.arange(lo, hi, dtype=np.int64) - np.searchsorted(cells, cell)
            rule = "its replicate by cell_replicates" if ragged else "run % replicates"
        layout = ("cell_replicates(cell) runs per cell" if ragged
                  else f"replicates = {replicates}; cell-major: run = cell*replicates + replicate")
        x = read(names[0]).astype(np.int64)
        first(fail, done & (x != expected), names[0], x, lo,
              "is {value} at run {run}, but must be " + rule + f" ({layout})")
        first(fail, ~done & (x != expected) & (x != -1), names[0], x, lo,
              "is {value} at pending run {run}: neither -1 (not written) nor " + rule)
        return
    if names[0] in _COUNTS:
        x = read(names[0]).astype(np.int64)
        first(fail, done & (x < 0), names[0], x, lo, "is {value} at run {run}, negative")
        first(fail, ~done & (x < -1), names[0], x, lo, "is {value} at pending run {run}, below the fill value -1")
        return
    if names[0] != "n_updates" and not any(dims[1:2] == ("update",) or n == "theta_final" for n, dims in variables):
        for n in names:
            read(n)  # no value check (a per-run output, episode_return): decoded here first all the same
        return
    U = lengths["update"]
    n = n_updates(fail, read("n_updates"), done, lo, U)
    if names[0] == "n_updates":
        return
    if "theta" in names:
        theta(fail, read("theta"), read("theta_final"), lo, done, n, U)
        return
    for name, dims in variables:
        padding(fail, name, read(name), lo, done, n, U)


def n_updates(fail, x, done, lo: int, U: int):
    """n_updates of runs lo.. checked: 0..U-1 (-1..U-1 for a pending run); as int64."""
    n = x.astype(np.int64)
    first(fail, done & ((n < 0) | (n > U - 1)), "n_updates", n, lo,
          "is {value} at run {run}, outside 0.." + f"{U - 1} (the trace has {U} rows)")
    first(fail, ~done & ((n < -1) | (n > U - 1)), "n_updates", n, lo, "is {value} at pending run {run}, outside -1.." +
          f"{U - 1}")
    return n


def theta(fail, theta, final, lo, done, n, U) -> None:
    """theta finite in rows 0..n_updates and NaN after them, theta_final finite and bitwise
    theta[run, n_updates]."""
    theta = np.ascontiguousarray(theta, dtype=np.float64)
    final = np.ascontiguousarray(final, dtype=np.float64)
    count, P = theta.shape[0], theta.shape[2]
    used = np.arange(U)[None, :] <= n[:, None]
    for bad, what in ((done[:, None] & used & ~np.isfinite(theta).all(axis=2),
                       "is not finite at run {run}, update {u} (rows 0..n_updates = {n} must be finite)"),
                      (done[:, None] & ~used & ~np.isnan(theta).all(axis=2),
                       "holds values at run {run}, update {u}, after n_updates = {n} (must be NaN)")):
        idx = np.argwhere(bad)
        if idx.size:
            r, u = int(idx[0][0]), int(idx[0][1])
            raise fail("variable 'theta' " + what.format(run=lo + r, u=u, n=int(n[r])))
    idx = np.flatnonzero(done & ~np.isfinite(final).all(axis=1))
    if idx.size:
        raise fail(f"variable 'theta_final' is not finite at run {lo + int(idx[0])}")
    last = theta[np.arange(count), np.clip(n, 0, U - 1)]
    differs = (last.view(np.uint64) != final.view(np.uint64)).any(axis=1) if P else np.zeros(count, bool)
    idx = np.flatnonzero(done & differs)
    if idx.size:
        r = int(idx[0])
        raise fail(f"variable 'theta_final' at run {lo + r} differs from theta at update n_updates = {int(n[r])}")


def padding(fail, name, x, lo, done, n, U) -> None:
    """A trace (dimension update) other than theta, the per-update scenario outputs included: the
    fill value (NaN, -1) after row n_updates."""
    x = x.reshape(x.shape[0], U, -1)
    floats = x.dtype.kind == "f"
    fill = np.isnan(x).all(axis=2) if floats else (x == -1).all(axis=2)
    idx = np.argwhere(done[:, None] & (np.arange(U)[None, :] > n[:, None]) & ~fill)
    if idx.size:
        r, u = int(idx[0][0]), int(idx[0][1])
        raise fail(f"variable '{name}' holds values at run {lo + r}, update {u}, after n_updates = "
                   f"{int(n[r])} (must be {'NaN' if floats else '-1'})")
