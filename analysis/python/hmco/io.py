"""Open an hmco result file (schema v1, analysis/results/schema.hpp) as an xarray.Dataset.

The file is NetCDF-4 compatible, so xarray's h5netcdf engine reads it; this module checks it first
with h5py (HDF5 signature, `hmco_schema_version`, required variables) so a bad file fails with one
clear `FormatError` naming the path and the problem, then decorates the dataset:

* sweep axes (root attribute `sweep_axes`, variables on dim `cell`) become coordinates on `cell`,
  and each is also broadcast per run as the coordinate `<axis>_run` (dim `run`);
* `status` keeps its int8 code; `status_label` (dim `run`, strings from `flag_meanings`) is added as
  a coordinate, and `status_categorical(ds)` returns a pandas Categorical;
* `param_name`, `param_units` and `agent_name` become coordinates on `param` / `agent`;
* `ds.attrs["config"]` is the resolved study config parsed from `config_toml` (tomllib).
"""
from __future__ import annotations

import os
import tomllib

import numpy as np

SCHEMA_VERSION = 1

# Variables with a leading `run` dimension that every schema-v1 file has (episode_return is optional).
REQUIRED_VARIABLES = (
    "cell", "replicate", "status", "n_updates", "n_episodes", "n_steps", "n_skipped_loops",
    "theta_final", "theta", "grad", "return_mean", "n_loop_episodes", "sigma", "zeta",
    "param_name", "param_units", "agent_name",
)
# HDF5 dataset names that differ from the NetCDF names (NetCDF-4 non-coordinate convention).
_H5_NAME = {"cell": "_nc4_non_coord_cell"}
STATUS_LABELS_DEFAULT = {-1: "pending", 0: "converged", 1: "max_updates", 2: "budget", 3: "diverged"}


class FormatError(ValueError):
    """The file is not a readable hmco result file of the supported schema version."""


def _check_with_h5py(path: str) -> None:
    import h5py

    if not os.path.exists(path):
        raise FormatError(f"{path}: no such file")
    if not os.path.isfile(path):
        raise FormatError(f"{path}: not a regular file")
    try:
        is_hdf5 = h5py.is_hdf5(path)
    except OSError as e:  # unreadable
        raise FormatError(f"{path}: cannot read the file ({e})") from e
    if not is_hdf5:
        raise FormatError(f"{path}: not an HDF5 file (no HDF5 signature); hmco writes HDF5 result files")
    try:
        with h5py.File(path, "r") as f:
            if "hmco_schema_version" not in f.attrs:
                raise FormatError(f"{path}: not an hmco result file (root attribute "
                                  "'hmco_schema_version' is missing)")
            version = int(np.asarray(f.attrs["hmco_schema_version"]).reshape(-1)[0])
            if version != SCHEMA_VERSION:
                raise FormatError(f"{path}: hmco schema version {version}, but this reader supports "
                                  f"version {SCHEMA_VERSION}")
            missing = [v for v in REQUIRED_VARIABLES if _H5_NAME.get(v, v) not in f]
            if missing:
                raise FormatError(f"{path}: hmco schema v{SCHEMA_VERSION} file lacks required "
                                  f"variable(s): {', '.join(missing)}")
            if "config_toml" not in f.attrs:
                raise FormatError(f"{path}: root attribute 'config_toml' is missing")
            # Touch every required dataset's data so a truncated file fails here, not later.
            for v in REQUIRED_VARIABLES:
                d = f[_H5_NAME.get(v, v)]
                if d.size:
                    d[(0,) * d.ndim] if d.ndim else d[()]
                    d[tuple(s - 1 for s in d.shape)] if d.ndim else None
    except FormatError:
        raise
    except (OSError, KeyError, RuntimeError, ValueError) as e:
        raise FormatError(f"{path}: HDF5 file is truncated or corrupt ({e})") from e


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


def load(path) -> "xarray.Dataset":
    """Load an hmco result file fully into memory; see the module docstring for the decorations.

    Raises FormatError (a ValueError) for a missing, non-HDF5, non-hmco, other-version, truncated or
    incomplete file; the message starts with the path.
    """
    import xarray as xr

    path = os.fspath(path)
    _check_with_h5py(path)
    try:
        with xr.open_dataset(path, engine="h5netcdf") as raw:
            ds = raw.load()
    except Exception as e:  # h5netcdf raises various types for damaged files
        raise FormatError(f"{path}: cannot be read as NetCDF-4 ({type(e).__name__}: {e})") from e

    try:
        ds.attrs["config"] = tomllib.loads(str(ds.attrs["config_toml"]))
    except tomllib.TOMLDecodeError as e:
        raise FormatError(f"{path}: root attribute 'config_toml' is not valid TOML ({e})") from e
    ds.attrs["path"] = path

    axes = sweep_axes(ds)
    for a in axes:
        if a not in ds.variables:
            raise FormatError(f"{path}: sweep axis '{a}' (root attribute sweep_axes) has no variable")
    cells = ds["cell"].values.astype(int)
    coords = {}
    for a in axes:
        values = ds[a].values
        coords[a + "_run"] = ("run", values[cells], dict(ds[a].attrs))
    labels = status_labels(ds)
    coords["status_label"] = ("run", np.array([labels.get(int(c), "unknown") for c in ds["status"].values],
                                              dtype=object))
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
    cells = ds["cell"].values.astype(int)
    for a in sweep_axes(ds):
        if key == a or key == ds[a].attrs.get("config_key"):
            return np.asarray(ds[a].values)[cells]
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
    out = np.empty(n_cells(ds), dtype=values.dtype)
    cells = ds["cell"].values.astype(int)
    out[cells] = values
    return out


def cell_label(ds, c: int) -> str:
    """"start=fixed, twist_deg=10" for cell c (empty for a study without a sweep)."""
    parts = []
    for a in sweep_axes(ds):
        v = ds[a].values[c]
        if isinstance(v, (float, np.floating)):
            v = f"{float(v):g}"
        parts.append(f"{a}={v}")
    return ", ".join(parts)
