"""`hmco.summary(ds)`: the per-cell table of `hmco summarize` as an xarray.Dataset over `cell`, with
the intervals of its estimates (analysis/summary/summarize.hpp states the definitions; both sides
compute them with the same floating-point operations in the same order, and
tests/python/test_stats_agree.py requires the same numbers, column by column, on every golden file).

Layout (the CSV column of `hmco summarize` in brackets):
* coordinates on `cell`: `cell` [cell], every sweep axis [its name], and every other variable of
  the file over `cell` alone (design factors and `design_point` of a [design] study);
  on `param`: `param_name` and `param_units` [<p>_units] — the display unit, "deg" for an angle.
* counts (int64, over every run of the cell, pending included): `runs` and one variable per status
  label [runs, converged, max_updates, budget, diverged, pending].
* located quantities, over the cell's *kept* runs (hmco.runs; finite values only): for X in
  `theta_final` (cell, param) [<p>_…], `error` [error_…], `settle_updates`, `settle_episodes`
  [settle_…] and what the scenario adds, the variables X_n, X_mean, X_median, X_q1, X_q3,
  X_iqr (= q3 − q1), X_ci_low / X_ci_high (Student-t interval of the mean) and X_median_ci_low /
  X_median_ci_high (order-statistic interval of the median, hmco.intervals.median_ci; Python only).
  A cell without data has X_n = 0 and NaN elsewhere.
* the optimum: `optimum` (the scenario's name, "none"), `optimum_value` (NaN when none or per run),
  `tolerance` (the "within" band); `within_hits`, `within_n` (int64) and `within_share` with its
  Wilson interval `within_low`, `within_high`; the winding counts `winding_0`, `winding_plus_1`,
  `winding_minus_1`, `winding_other` (float64: NaN where `hmco summarize` prints n/a — a cell not
  judged against a twist, or without a judged run).
* attributes: `confidence` (of every interval), `settle_angle_tol_deg`, `settle_gain_rel`,
  `settle_gain_abs` (the settle bands; absent for a custom `tol`), `intervals` (which interval
  each kind of estimate carries), `source` (the file's path).

Why these intervals: a share of runs is a binomial proportion, and the Wilson score interval keeps
its coverage for the small cells and extreme shares of a study where the Wald interval collapses; a
mean gets the Student-t interval `hmco summarize` prints; a median gets the distribution-free
order-statistic interval (coverage ≥ the level for any continuous distribution, no resampling, no
seed, the same numbers on every call) — a percentile bootstrap is erratic for the median of a few
runs and of integer-valued settle times.

A scenario adds its optimum and columns through its module's `Table` (a `ScenarioTable`; the
module's docstring states them); a scenario without a module gets `return_final` (return_mean at
the run's last update) and `steps` (n_steps), located like the above. Every statistic is an xarray
reduction of `CellGroups`, the kept runs grouped by cell.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from . import io, scenarios
from .angles import DEG_PER_RAD
from .intervals import LEVEL, locate, median_ci, wilson
from .runs import ANGLE_TOL_DEG, SETTLE_GAIN_ABS, SETTLE_GAIN_REL, final_return, is_angle, kept_runs, settle

LOCATED = ("n", "mean", "median", "q1", "q3", "iqr", "ci_low", "ci_high", "median_ci_low", "median_ci_high")
INTERVALS = ("mean: Student-t; median: order statistics (distribution-free, coverage >= confidence); "
             "share: Wilson score")


def _located(values, level):
    """The LOCATED fields of the finite values, one array (locate and median_ci)."""
    loc = locate(values, level)
    lo, hi = median_ci(values, level)
    return np.array([loc["n"], loc["mean"], loc["median"], loc["q1"], loc["q3"], loc["q3"] - loc["q1"],
                     loc["ci_low"], loc["ci_high"], lo, hi])


def _positional(x):
    """x as a DataArray over (run, …) without coordinates: the file's `cell` coordinate on `run`
    would clash with the grouped `cell` dimension."""
    if isinstance(x, xr.DataArray):
        return x.drop_vars(list(x.coords))
    x = np.asarray(x)
    return xr.DataArray(x, dims=("run", "param")[:x.ndim])


class CellGroups:
    """The runs of a file grouped by cell: `count_all` over every run, `count` and `locate` over the
    kept runs (hmco.runs.kept_runs). Results are indexed by every cell 0..C−1, cells without runs
    included."""

    def __init__(self, ds, level=LEVEL):
        self.level = level
        self.C = io.n_cells(ds)
        self.cells = np.arange(self.C)
        # A pending run's stored cell is −1; io._run_cells places it by run // replicates.
        self.run_cells = io._run_cells(ds) if ds.sizes["run"] else np.zeros(0, dtype=np.int64)
        self.kept = np.flatnonzero(kept_runs(ds))
        self._all = xr.DataArray(self.run_cells, dims="run", name="cell")
        self._kept = self._all.isel(run=self.kept)

    def _sum(self, x, by):
        if by.sizes["run"] == 0:  # groupby needs a group
            return x.sum("run").expand_dims(cell=self.cells).copy()
        return x.groupby(by).sum().reindex(cell=self.cells, fill_value=0)

    def first(self, x, fill) -> xr.DataArray:
        """Per cell: x of its first run (a per-cell constant stored per run); `fill` for a cell
        without runs."""
        x = _positional(x)
        if self._all.sizes["run"] == 0:
            return xr.DataArray(np.full(self.C, fill), dims="cell", coords={"cell": self.cells})
        return x.groupby(self._all).first().reindex(cell=self.cells, fill_value=fill)

    def count_all(self, mask) -> xr.DataArray:
        """Per cell: how many of its runs (every status) have mask True."""
        return self._sum(_positional(mask).astype(np.int64), self._all)

    def count(self, mask) -> xr.DataArray:
        """Per cell (and any other dimension of mask): how many of its kept runs have mask True."""
        return self._sum(_positional(mask).astype(np.int64).isel(run=self.kept), self._kept)

    def locate(self, x, name) -> xr.Dataset:
        """{name}_{field} for every LOCATED field, per cell (and any other dimension of x), over the
        finite values of the kept runs."""
        x = _positional(x).astype(float).isel(run=self.kept)

        def fields(g):
            return xr.apply_ufunc(_located, g, kwargs={"level": self.level}, input_core_dims=[["run"]],
                                  output_core_dims=[["field"]], vectorize=True)

        if self.kept.size:
            out = x.groupby(self._kept).map(fields).reindex(cell=self.cells)
        else:
            out = fields(x).expand_dims(cell=self.cells).copy()
        out = out.assign_coords(field=[f"{name}_{f}" for f in LOCATED]).to_dataset("field")
        out[f"{name}_n"] = out[f"{name}_n"].fillna(0).astype(np.int64)
        return out

    def wilson(self, hits, n, name) -> xr.Dataset:
        """{name}_share, {name}_low, {name}_high: hits/n per cell with its Wilson interval."""
        share, lo, hi = xr.apply_ufunc(np.vectorize(lambda k, m: wilson(k, m, level=self.level)), hits, n,
                                       output_core_dims=[[], [], []])
        return xr.Dataset({f"{name}_share": share, f"{name}_low": lo, f"{name}_high": hi})


class ScenarioTable:
    """What hmco.summary adds for a scenario: here the generic statistics of a scenario without a
    module (no optimum; return_final and steps). A scenario module's `Table` subclasses it."""

    def __init__(self, ds, level):
        self.ds = ds
        self.level = level
        self.angle = is_angle(ds)

    def optimum(self, groups: CellGroups):
        """(optimum name, optimum value, band) per cell (numpy) and (error, within) per run (None: none)."""
        C = groups.C
        return np.full(C, "none", dtype=object), np.full(C, np.nan), np.full(C, np.nan), None, None

    def run_winding(self):
        """Per run the winding number k of the error (the winding counts), or None."""
        return None

    def columns(self, groups: CellGroups, optimum, optimum_value) -> xr.Dataset:
        """The scenario's own variables over cell (optimum, optimum_value: per cell, numpy)."""
        return xr.merge([groups.locate(final_return(self.ds), "return_final"),
                         groups.locate(self.ds["n_steps"], "steps")])


def scenario_table(ds, level=LEVEL) -> ScenarioTable:
    """The ScenarioTable of the file's scenario: its module's Table, else the generic one."""
    return getattr(scenarios.module(io.scenario_kind(ds)), "Table", ScenarioTable)(ds, level)


def _cell_coords(ds):
    """The file's variables over `cell` alone (sweep axes first, in axis order)."""
    axes = io.sweep_axes(ds)
    others = sorted(n for n, v in ds.variables.items() if v.dims == ("cell",) and n not in axes)
    return {n: ("cell", ds[n].values) for n in [*axes, *others]}


def summary(ds, tol=None, level=LEVEL) -> xr.Dataset:
    """The summary of a loaded result file as a Dataset over `cell` (module docstring). `tol` is
    passed to hmco.runs.settle (None: the default bands); `level` is the confidence of every interval."""
    groups = CellGroups(ds, level)
    table = scenario_table(ds, level)
    optimum, optimum_value, tolerance, run_err, run_hit = table.optimum(groups)
    out = xr.Dataset(coords={"cell": groups.cells, **_cell_coords(ds)})

    out["runs"] = groups.count_all(np.ones(ds.sizes["run"], dtype=bool))
    status = ds["status"]
    for code, label in sorted(io.status_labels(ds).items()):
        out[label] = groups.count_all(status == code)

    angle = table.angle
    theta = ds["theta_final"] * xr.DataArray(np.where(angle, DEG_PER_RAD, 1.0), dims="param")
    out = out.merge(groups.locate(theta, "theta_final"))
    units = [str(u) for u in ds["param_units"].values]
    out = out.assign_coords(param=("param", ds["param"].values),
                            param_name=("param", [str(n) for n in ds["param_name"].values]),
                            param_units=("param", ["deg" if a else u for a, u in zip(angle, units)]))

    out["optimum"] = ("cell", np.asarray(optimum, dtype=object).astype(str).astype(object))
    out["optimum_value"] = ("cell", np.asarray(optimum_value, dtype=float))
    out["tolerance"] = ("cell", np.asarray(tolerance, dtype=float))
    R = ds.sizes["run"]
    if run_err is None:
        run_err, run_hit = np.full(R, np.nan), np.zeros(R, dtype=bool)
    judged = np.asarray(optimum, dtype=object)[groups.run_cells] != "none" if R else np.zeros(0, dtype=bool)
    run_err = np.where(judged, run_err, np.nan)  # a cell without an optimum judges no run
    finite = np.isfinite(run_err)
    out = out.merge(groups.locate(run_err, "error"))
    out["within_hits"] = groups.count(run_hit & finite)
    out["within_n"] = groups.count(finite)
    out = out.merge(groups.wilson(out["within_hits"], out["within_n"], "within"))

    k = table.run_winding()  # None: no winding numbers, the counts are NaN ("n/a")
    judged_k = out["within_n"] > 0 if k is not None else xr.zeros_like(out["within_n"], dtype=bool)
    k = np.full(R, np.nan) if k is None else np.asarray(k, dtype=float)
    other = np.isfinite(k) & (k != 0) & (k != 1) & (k != -1)
    for name, mask in (("winding_0", k == 0), ("winding_plus_1", k == 1), ("winding_minus_1", k == -1),
                       ("winding_other", other)):
        out[name] = groups.count(mask).where(judged_k)

    settle_updates, settle_episodes = settle(ds, tol)
    out = out.merge(groups.locate(settle_updates, "settle_updates"))
    out = out.merge(groups.locate(settle_episodes, "settle_episodes"))
    out = out.merge(table.columns(groups, np.asarray(optimum, dtype=object), np.asarray(optimum_value, float)))

    out.attrs.update(confidence=float(level), intervals=INTERVALS, source=str(ds.attrs.get("path", "")))
    if tol is None:
        out.attrs.update(settle_angle_tol_deg=ANGLE_TOL_DEG, settle_gain_rel=SETTLE_GAIN_REL,
                         settle_gain_abs=SETTLE_GAIN_ABS)
    return out


cell_table = summary  # the name before hmco.summary
