"""A loaded result's cells and config: sweep axes, per-run and per-cell values of an axis or config
key, cell labels (hmco.per_run, hmco.per_cell, ...)."""
from __future__ import annotations

import operator

import numpy as np

from .config_attr import config as _config
from .errors import CellIndexError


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
    return _config(ds)["scenario"]["kind"]


def study_name(ds) -> str:
    return str(ds.attrs.get("study_name", _config(ds)["study"]["name"]))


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
    config = _config(ds)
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
