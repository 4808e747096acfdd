"""Where joystick runs end relative to β: the numbers the convergence, local-minimum and LM rules
are judged on.

The joystick's optima are β + 360°·k, so a run counts as reaching β when its wrapped error is within
the tolerance; the winding number k says whether it sits on β itself or on an alias. Every count is
over kept runs with a finite error, the runs `hmco summarize` judges.
"""
from __future__ import annotations

import math

import numpy as np

from .. import io, stats
from ..scenarios import joystick


def reach_numbers(ds, m, tol_deg, count_aliases):
    """Counts and the Wilson share within tol of β over the runs in mask m (kept runs of one cell)."""
    err, k = joystick.joystick_errors(ds)
    err, k = err[m], k[m]
    fin = np.isfinite(err)
    near = (np.abs(err) <= tol_deg) & fin
    within = near if count_aliases else near & (k == 0)
    n = int(fin.sum())
    stuck = fin & ~near
    return {"n": n, "share": stats.wilson(int(within.sum()), n), "within": int(within.sum()),
            "k0": int((near & (k == 0)).sum()), "alias": int((near & (k != 0)).sum()),
            "alias_turns": sorted({int(abs(v)) for v in k[near & (k != 0)]}),
            "stuck": int(stuck.sum()),
            "stuck_err": float(np.median(np.abs(err[stuck]))) if stuck.any() else math.nan,
            "beta": float(joystick.joystick_beta_deg(ds)[m][0]) if m.any() else math.nan}


def cell_counts(ds, tol_deg):
    """Per cell: (kept runs within tol of β mod 360°, of them on an alias k ≠ 0, kept runs with a
    finite error), int arrays."""
    err, k = joystick.joystick_errors(ds)
    cells = ds["cell"].values.astype(int)
    judged = stats.kept_runs(ds) & np.isfinite(err)
    near = judged & (np.abs(err) <= tol_deg)
    C = io.n_cells(ds)
    return (np.bincount(cells[near], minlength=C), np.bincount(cells[near & (k != 0)], minlength=C),
            np.bincount(cells[judged], minlength=C))


def cell_shares(ds, tol_deg):
    """Per cell: (share of kept runs within tol of β mod 360°, share within tol on an alias k ≠ 0);
    NaN for a cell without a kept run with a finite error."""
    hits, alias, n = cell_counts(ds, tol_deg)
    n = n.astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, hits / n, np.nan), np.where(n > 0, alias / n, np.nan)


def cell_wilson(ds, tol_deg):
    """Per cell: the Wilson (share, lo, hi) of the kept runs within tol of β mod 360° (NaN without one)."""
    hits, _, n = cell_counts(ds, tol_deg)
    return [stats.wilson(int(h), int(m)) for h, m in zip(hits, n)]


def median_error(ds, m):
    """Median wrapped error [deg] over the finite errors of the runs in mask m (NaN if none)."""
    err = joystick.joystick_errors(ds)[0][m]
    err = err[np.isfinite(err)]
    return float(np.median(err)) if err.size else math.nan
