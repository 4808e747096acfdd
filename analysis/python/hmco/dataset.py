"""The Dataset hmco.load returns, built in this process on the open file once the reader process's
checks passed (hmco.reading): the file's variables (lazy: read on access) and their decorations.

* sweep axes (root attribute `sweep_axes`, variables on dim `cell`) become coordinates on `cell`,
  and each is also broadcast per run as the coordinate `<axis>_run` (dim `run`; a pending run gets
  the value of its cell: run // replicates, or in a precision study's ragged file its
  cell by cell_replicates);
* `status` keeps its int8 code; `status_label` (dim `run`, strings from `flag_meanings`) is added as
  a coordinate, and `status_categorical(ds)` returns a pandas Categorical;
* `param_name`, `param_units` and `agent_name` become coordinates on `param` / `agent`;
* a schema-2 file's fixed variables take the names its scenario declares (FORMAT.md "Older
  files"), and a built-in's declared output the file lacks (no adapting human) reads as NaN;
* root attribute `scenario_outputs` is the outputs' names, space-separated, `path` the path; the
  config stays the TOML text `config_toml` (ds.hmco.config parses it), so every attribute is one
  NetCDF can store: `ds.to_netcdf()` of the Dataset or of any selection of it works.
"""
from __future__ import annotations

import numpy as np

from .schema import OUTPUT_ROLE, SCHEMA2_OUTPUTS, STATUS_LABELS_DEFAULT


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


def dropped_outputs(checked) -> list[str]:
    """The variables of a schema-2 file that its Dataset does not have (fixed outputs its scenario
    does not declare, such as schema 2's zeta, NaN in a scenario that has none)."""
    if checked.schema >= 3:
        return []
    declared = {s2 for (_, s2, _, _, _) in SCHEMA2_OUTPUTS.get(checked.kind, ())}
    return [n for n in checked.outputs if n not in declared]


def decorate(ds, path: str, checked):
    """The decorations of the module docstring on the raw Dataset `ds` of a checked file."""
    lengths, outputs = checked.lengths, dict(checked.outputs)
    declared = SCHEMA2_OUTPUTS.get(checked.kind, ())
    if checked.schema < 3:
        # Schema 2: its scenario's outputs under the names the scenario declares (the joystick's
        # human_kp is its human_x); the fixed variables it does not declare (a joystick's NaN zeta) go.
        legacy = outputs
        ds = ds.rename({s2: name for (name, s2, _, _, _) in declared if s2 in legacy and s2 != name})
        outputs = {name: legacy[s2] for (name, s2, _, _, _) in declared if s2 in legacy}
        ds = ds.drop_vars([n for n in dropped_outputs(checked) if n in ds.variables])
        for (name, _, _, long_name, units) in declared:
            if name in ds.variables:
                ds[name].attrs.update({"long_name": long_name, "units": units, "hmco_role": OUTPUT_ROLE})
    # A built-in's declared outputs the file lacks (no adapting human) read as NaN, as they always have;
    # a read-only broadcast, so that a lazy Dataset allocates nothing for them.
    for (name, _, per_update, long_name, units) in declared:
        if name not in ds.variables:
            dims = ("run", "update") if per_update else ("run",)
            ds[name] = (dims, np.broadcast_to(np.float64(np.nan), tuple(lengths[d] for d in dims)),
                        {"long_name": long_name, "units": units, "hmco_role": OUTPUT_ROLE})
    ds.attrs["scenario_outputs"] = " ".join(outputs)
    ds.attrs["path"] = path
    axes = checked.axes
    cells = checked.cells  # = cell(run) for every finished run (hmco.checks.run_layout)
    coords = {}
    for a in axes:
        coords[a + "_run"] = ("run", ds[a].values[cells], dict(ds[a].attrs))
    labels = status_labels(ds)
    table = np.array([labels.get(c, "unknown") for c in range(-128, 128)], dtype=object)
    coords["status_label"] = ("run", table[np.asarray(checked.status).astype(np.int64) + 128])
    ds = ds.set_coords([n for n in ("param_name", "param_units", "agent_name", *axes) if n in ds.variables])
    return ds.assign_coords(coords)
