"""hmco.unstack / hmco.stack: a loaded result between its file layout (dims run, cell) and the array
of its study (dims = the sweep axes + replicate, + update, param, agent, episode).

unstack(ds)
    run = cell × replicates + replicate (analysis/results/FORMAT.md) becomes the dims (cell,
    replicate), and, for a grid sweep, cell becomes one dim per sweep axis (first axis slowest, its
    values in sweep order as the dim's coordinate, with the axis' attributes): ready for
    `.sel(twist_deg=120)` and `.mean("replicate")`. The coordinate `run` (over the new dims) is each
    entry's run number, `cell` (over the axes) each grid point's cell; the stored cell(run) and
    replicate(run) stay as `run_cell` / `run_replicate` (-1 in a pending run of a shard file). The
    `<axis>_run` coordinates go (the axes are dims now). Entries the Dataset lacks (a selection of
    runs) hold run = -1, NaN, -1 in integer variables and "" in status_label.
    Cells that are not a grid — a design's points (root attribute `design_method` other than
    "grid", DESIGN contract: sobol, lhs, ...), or sweep values that repeat — keep the dim `cell`
    (coordinate 0..C-1) with every per-cell variable on it (the factors, which are coordinates, and
    design_point).
    The arrays are read into memory (reshaping a lazy file array reads it): select first on a large file.
stack(u)
    The inverse: stack(unstack(ds)) is identical to ds (values, dtypes, dims, coordinates, attributes).
"""
from __future__ import annotations

import numpy as np

from .cells import n_cells, sweep_axes

_ABSENT = -1  # run number, and integer fill, of an entry the Dataset does not hold


def _replicates(ds) -> int:
    if "replicates" not in ds.attrs:
        raise ValueError(f"{ds.attrs.get('path', '?')}: no root attribute 'replicates': not a Dataset of hmco.load")
    return int(np.asarray(ds.attrs["replicates"]).reshape(-1)[0])


def _fills(ds) -> dict:
    out = {}
    for name, var in ds.variables.items():
        kind = var.dtype.kind
        out[name] = _ABSENT if kind in "iu" else "" if kind in "OSU" else False if kind == "b" else np.nan
    return out


def _grid(per_cell, axes, C):
    """The pandas.MultiIndex of the cells as a grid of `axes`, or None if they are not one."""
    import pandas as pd

    if not axes:
        return None
    levels, codes = [], []
    for a in axes:
        c, uniques = pd.factorize(per_cell[a].values, sort=False)
        codes.append(c)
        levels.append(uniques)
    if int(np.prod([len(x) for x in levels])) != C:
        return None
    mixed = np.zeros(C, dtype=np.int64)
    for c, lv in zip(codes, levels):
        mixed = mixed * len(lv) + c
    if not np.array_equal(mixed, np.arange(C)):  # first axis slowest, each combination once
        return None
    return pd.MultiIndex(levels=levels, codes=codes, names=axes)


def unstack(ds):
    """See the module docstring."""
    import pandas as pd

    R, C = _replicates(ds), n_cells(ds)
    axes = sweep_axes(ds)
    runs = np.asarray(ds["run"].values).astype(np.int64)
    cell_vars = [n for n, v in ds.variables.items() if v.dims == ("cell",)]
    per_cell = ds[cell_vars].reset_coords().assign_coords(cell=np.arange(C)) if cell_vars else None
    per_run = ds.drop_vars(cell_vars + [a + "_run" for a in axes if a + "_run" in ds.variables])
    per_run = per_run.rename_vars(cell="run_cell", replicate="run_replicate")
    per_run = per_run.assign_coords(_run_number=("run", runs))
    fills = _fills(per_run)
    index = pd.MultiIndex.from_arrays([runs // R, runs % R], names=["cell", "replicate"])
    out = per_run.assign_coords(run=index).unstack("run", fill_value=fills)
    out = out.reindex(cell=np.arange(C), replicate=np.arange(R), fill_value=fills)
    out = out.rename_vars(_run_number="run")
    if out["run"].dtype.kind == "f":  # no fill reached it: every entry held (or reindex promoted it)
        out["run"] = out["run"].fillna(_ABSENT).astype(np.int64)
    out = out.set_coords(["run", "run_cell", "run_replicate"])
    grid = None
    if per_cell is not None:
        grid = None if str(ds.attrs.get("design_method", "grid")) != "grid" else _grid(per_cell, axes, C)
        coords = [n for n in cell_vars if n in ds.coords]  # a per-cell variable stays what it was
        out = out.assign_coords({n: per_cell[n] for n in coords}).assign({n: per_cell[n] for n in cell_vars
                                                                          if n not in coords})
    if grid is None:
        return out.transpose("cell", "replicate", ...)
    attrs = {a: dict(per_cell[a].attrs) for a in axes}
    out = out.drop_vars(axes).assign_coords(_cell_number=("cell", np.arange(C)))
    out = out.assign_coords(cell=grid)
    out = out.unstack("cell", fill_value=_fills(out)).rename_vars(_cell_number="cell")  # a grid: no entry filled
    for a in axes:
        out[a].attrs.update(attrs[a])
    return out.transpose(*axes, "replicate", ...)


def stack(u):
    """The inverse of unstack (see the module docstring)."""
    axes = sweep_axes(u)
    R = _replicates(u)
    grid = [a for a in axes if a in u.dims]
    if grid:
        attrs = {a: dict(u[a].attrs) for a in grid}
        s = u.stack(_cell=grid)
        order = np.argsort(np.asarray(s["cell"].values), kind="stable")
        s = s.isel(_cell=order)
        values = {a: s.indexes["_cell"].get_level_values(a).values for a in grid}
        s = s.drop_vars(["_cell", *grid, "cell"]).rename_dims(_cell="cell")
        s = s.assign_coords({a: ("cell", values[a], attrs[a]) for a in grid})
    else:
        s = u.drop_vars("cell")
    s = s.rename_vars(run="_run_number")
    cell_vars = [n for n, v in s.variables.items() if v.dims == ("cell",)]
    per_cell = s[cell_vars].reset_coords()
    coords_on_cell = [n for n in cell_vars if n in s.coords]
    s = s.drop_vars(cell_vars).stack(_run=("cell", "replicate"))
    numbers = np.asarray(s["_run_number"].values).astype(np.int64)
    keep = np.flatnonzero(numbers != _ABSENT)
    keep = keep[np.argsort(numbers[keep], kind="stable")]
    s = s.isel(_run=keep).drop_vars(["_run", "cell", "replicate", "_run_number"]).rename_dims(_run="run")
    runs = numbers[keep]
    s = s.assign_coords(run=("run", runs, dict(u["run"].attrs)))
    s = s.rename_vars(run_cell="cell", run_replicate="replicate").reset_coords("replicate")
    s = s.assign({n: per_cell[n] for n in cell_vars}).set_coords(coords_on_cell)
    cells = runs // R
    s = s.assign_coords({a + "_run": ("run", per_cell[a].values[cells], dict(per_cell[a].attrs)) for a in axes
                         if a in per_cell})
    if "cell" not in s.dims:  # as xarray reads the file: cell(run) is a coordinate only beside a dim cell
        s = s.reset_coords("cell")
    return s.transpose("run", ...)
