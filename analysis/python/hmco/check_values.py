"""Step 2's value checks of hmco.io (status, the indices, the counts, theta): a mixin of
hmco.checks.Checker, which provides fail() and read()."""
from __future__ import annotations

import numpy as np

from .schema import RUN_VARIABLES, STATUS_CODES

_THETA_BLOCK_BYTES = 8 << 20  # theta is checked this many bytes of runs at a time


class ValueChecks:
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
        self.status_codes = status.astype(np.int8)  # for the Dataset's status_label (hmco.dataset)
        self.first(~np.isin(status, STATUS_CODES), "status", status,
                   "holds {value} at run {run}, outside the flag values -1..3")
        self.status_flags(found["status"])
        done = status != -1
        # The run layout (hmco.checks.run_layout): cell-major, replicates per cell or cell_replicates.
        layout = ("cell_replicates(cell) runs per cell" if self.precision is not None
                  else f"replicates = {replicates}; cell-major: run = cell*replicates + replicate")
        ragged = self.precision is not None
        for name, expected, rule in (("cell", self.run_cell, "its cell by cell_replicates" if ragged
                                      else "run // replicates"),
                                     ("replicate", self.run_replicate, "its replicate by cell_replicates" if ragged
                                      else "run % replicates")):
            x = v[name]
            self.first(done & (x != expected), name, x,
                       "is {value} at run {run}, but must be " + rule + f" ({layout})")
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
        self.padding(found, done, n, lengths)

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


    def padding(self, found: dict, done, n_updates, lengths) -> None:
        """Every other trace (dimension update) of a finished run, the per-update scenario outputs
        included: the fill value (NaN, -1) after row n_updates, as the C++ record check has it
        (analysis/results/record_check.cpp)."""
        R, U = lengths["run"], lengths["update"]
        traces = {n: found[n] for n, (dims, *_) in RUN_VARIABLES.items() if n != "theta" and dims[1:2] == ("update",)}
        traces.update({n: self.f[n] for n, dims in self.found_outputs.items() if dims == ("run", "update")})
        rows = np.arange(U)[None, :]
        for name, d in traces.items():
            row_bytes = max(1, d.dtype.itemsize * (d.size // max(1, R)))
            block = max(1, _THETA_BLOCK_BYTES // row_bytes)
            floats = d.dtype.kind == "f"
            for lo in range(0, R, block):
                hi = min(R, lo + block)
                fin = done[lo:hi]
                if not fin.any():
                    continue
                x = np.asarray(d[lo:hi]).reshape(hi - lo, U, -1)
                fill = np.isnan(x).all(axis=2) if floats else (x == -1).all(axis=2)
                idx = np.argwhere(fin[:, None] & (rows > n_updates[lo:hi, None]) & ~fill)
                if idx.size:
                    r, u = int(idx[0][0]), int(idx[0][1])
                    raise self.fail(f"variable '{name}' holds values at run {lo + r}, update {u}, after n_updates = "
                                    f"{int(n_updates[lo + r])} (must be {'NaN' if floats else '-1'})")
