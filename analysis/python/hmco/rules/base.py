"""What every verdict rule shares: the verdict names, the Result record, how verdicts combine, the
number formats of the reasons and tables, and the cell masks.

A rule is judged on the *kept* runs of a cell (`stats.kept_runs`: finished and not diverged), the
runs `hmco summarize` and `hmco.summary` compute their statistics over, so that the report
and the per-cell table never disagree about the same cell.
"""
from __future__ import annotations

import numpy as np

from .. import io, stats

REPRODUCED, PARTLY, NOT, PENDING = "reproduced", "partly", "not reproduced", "pending"
_ORDER = {NOT: 0, PARTLY: 1, REPRODUCED: 2}


class Result(dict):
    """verdict, reason, table (list of rows, first = header), figures (names) of one claim."""


def pending(reason):
    """A claim that cannot be judged on what is there."""
    return Result(verdict=PENDING, reason=reason, table=[])


def worst(verdicts):
    """The weakest verdict: a claim holds only as far as its weakest cell."""
    return min(verdicts, key=lambda v: _ORDER[v]) if verdicts else PENDING


def combine(flags):
    """All True → reproduced, none → not reproduced, else partly."""
    if all(flags):
        return REPRODUCED
    return NOT if not any(flags) else PARTLY


def unanimous(verdicts):
    """Every verdict reproduced → reproduced, every one not reproduced → not reproduced, else partly."""
    if all(v == REPRODUCED for v in verdicts):
        return REPRODUCED
    return NOT if all(v == NOT for v in verdicts) else PARTLY


def by_threshold(x, reproduced, partly):
    """reproduced if x ≥ reproduced, partly if x ≥ partly, else not reproduced (NaN → not)."""
    return REPRODUCED if x >= reproduced else PARTLY if x >= partly else NOT


def pct(p):
    return "n/a" if not np.isfinite(p) else f"{100 * p:.0f}%"


def ci_pct(lo, hi):
    return f"[{100 * lo:.0f}, {100 * hi:.0f}]"


def g(x, digits=3):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}g}"


def fmt(x):
    """A sweep value as the tables show it (floats in %g)."""
    if isinstance(x, (float, np.floating)):
        return f"{float(x):g}"
    return str(x)


def per_cell_or(ds, key, default):
    """Per-cell values of a sweep axis / config key, `default` in every cell where the study has none."""
    try:
        return io.per_cell(ds, key)
    except KeyError:
        return np.full(io.n_cells(ds), default)


def kept_cells(ds):
    """[(cell, mask of its kept runs)] for every cell of the study."""
    cells = ds["cell"].values.astype(int)
    kept = stats.kept_runs(ds)
    return [(c, (cells == c) & kept) for c in range(io.n_cells(ds))]


def select(ds, slice_):
    """Cells matching {axis or config key: value}; keys absent from the study are ignored."""
    ok = np.ones(io.n_cells(ds), bool)
    for key, want in slice_.items():
        try:
            vals = io.per_cell(ds, key)
        except KeyError:
            continue
        if isinstance(want, str):
            ok &= vals.astype(str) == want
        else:
            ok &= np.isclose(vals.astype(float), float(want))
    return ok
