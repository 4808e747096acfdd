"""Global sensitivity indices of a design stored in a result file (analysis/sensitivity/README.md).

    ds = hmco.load("design.h5")
    s = hmco.sensitivity(ds, metric="within_share")      # xarray.Dataset over `factor`
    s["S1"], s["S1_low"], s["S1_high"], s["ST"], s["ST_low"], s["ST_high"]   # design saltelli
    s["mu_star"], s["mu"], s["sigma"]                                        # design morris

The numbers are `hmco sensitivity`'s: the estimators run in the native module
(hmco._core.design_indices, analysis/sensitivity/design_indices.hpp). Without the module, this
file's NumPy copy of them computes the same numbers (tests/python/test_sensitivity.py holds the two
equal); `native=False` forces it.

metric: a numeric column of `hmco summarize --csv`, read from hmco.summary (whose variables are
those columns: "within_share", "settle_episodes_median", "error_median", "return_final_mean", ...;
"<param>_mean" is its theta_final_mean of that parameter), or "var:NAME", the mean over each cell's kept
runs (hmco.stats.kept_runs) of a per-run variable (n_updates, n_episodes, n_steps,
n_skipped_loops, a scenario output; one per update at the run's last row n_updates). None: the
command's default, within_share when a cell has an optimum, else return_final_mean.

With a [sweep] crossed with the design (cell = sweep_cell * P + design_point) the result has a
second dimension `sweep_cell`, with the crossed sweep axes as its coordinates. Resamples, seed and
confidence: the bootstrap of analysis/sensitivity/sobol_indices.hpp (percentile CIs over base rows).
"""
import math

import numpy as np

from . import stats
from .stats import summary

RESAMPLES = 1000  # analysis/sensitivity/sobol_indices.hpp kDefaultResamples (hmco._core checks, test)
SEED = 1          # kDefaultBootstrapSeed
VARIABLE_PREFIX = "var:"
_COUNT_VARIABLES = ("n_updates", "n_episodes", "n_steps", "n_skipped_loops")  # the per-run counts of schema.hpp


def sensitivity(ds, metric=None, resamples=RESAMPLES, seed=SEED, confidence=0.95, native=None):
    """Indices of the design of `ds` (hmco.load) for `metric` (module docstring): an xarray.Dataset over
    `factor` (and `sweep_cell` with a crossed [sweep]); ValueError for a file without a saltelli or
    morris design or an unknown metric. native: None = hmco._core when built, False = the NumPy copy."""
    import xarray as xr

    design = _design(ds)
    name, values = cell_metric(ds, metric)
    groups = _indices(values, design, resamples, confidence, seed, native)
    factors = design["factors"]
    morris = design["method"] == "morris"
    fields = ("mu_star", "mu", "sigma") if morris else ("S1", "S1_low", "S1_high", "ST", "ST_low", "ST_high")
    crossed = [a for a in _sweep_axes(ds) if a not in factors]
    P = len(values) // max(len(groups), 1)
    data = {f: (("sweep_cell", "factor"), np.array([g[f] for g in groups], dtype=float)) for f in fields}
    if morris:
        data["effects"] = (("sweep_cell", "factor"), np.array([g["effects"] for g in groups], dtype=np.int64))
    else:
        for f in ("V", "rows_used", "rows_dropped"):
            data[f] = ("sweep_cell", np.array([g[f] for g in groups]))
        data["note"] = ("sweep_cell", np.array([g["note"] for g in groups], dtype=object))
    coords = {"factor": list(factors), "sweep_cell": np.arange(len(groups))}
    for a in crossed:
        coords[a] = ("sweep_cell", np.asarray(ds[a].values)[[g["sweep_cell"] * P for g in groups]])
    out = xr.Dataset(data, coords=coords, attrs={
        "design_method": design["method"], "metric": name, "samples": design["samples"],
        **({} if morris else {"confidence": confidence, "resamples": resamples, "seed": seed,
                               "ci": "percentile bootstrap over base rows"})})
    return out if crossed else out.isel(sweep_cell=0, drop=True).drop_vars(crossed)


def _sweep_axes(ds):
    return str(ds.attrs.get("sweep_axes", "")).split()


def _design(ds):
    path = ds.attrs.get("path", "the dataset")
    if "design_method" not in ds.attrs:
        raise ValueError(f"{path}: the file holds no design (root attribute design_method missing: the study "
                         "has no [design] table); sensitivity indices need a design of method \"saltelli\" or \"morris\"")
    method = str(ds.attrs["design_method"])
    factors = str(ds.attrs.get("design_factors", "")).split()
    values = [np.asarray(ds[f].values, dtype=float) for f in factors if f in ds.variables]
    if len(values) != len(factors):
        raise ValueError(f"{path}: a design factor of {factors} is not a variable of the file")
    return {"method": method, "factors": factors, "samples": int(ds.attrs.get("design_samples", 0)),
            "levels": int(ds.attrs.get("design_levels", 0)),
            "point": np.asarray(ds["design_point"].values, dtype=np.int32) if "design_point" in ds.variables else None,
            "values": values}


def cell_metric(ds, metric=None):
    """(name, one value per cell) of the metric (module docstring)."""
    table = None
    if metric is None:
        table = summary(ds)
        metric = "within_share" if bool(np.any(table["optimum"].values != "none")) else "return_final_mean"
    if metric.startswith(VARIABLE_PREFIX):
        return metric, _variable_means(ds, metric[len(VARIABLE_PREFIX):])
    table = table if table is not None else summary(ds)
    values = _summary_column(table, metric)
    if values is None:
        columns = [n for n, v in table.data_vars.items() if v.dims == ("cell",) and v.dtype.kind in "fiu"]
        raise ValueError(f"metric {metric!r}: not a numeric column of hmco.summary (`hmco summarize --csv`): "
                         f"{', '.join(columns)}, <param>_<stat> of theta_final, or var:NAME")
    return metric, values


def _summary_column(table, name):
    """The CSV column `name` of hmco.summary's Dataset: a numeric variable over cell, or <param>_<X>
    = theta_final_<X> of that parameter; None if neither."""
    if name in table.data_vars and table[name].dims == ("cell",) and table[name].dtype.kind in "fiu":
        return np.asarray(table[name].values, dtype=float)
    for p, param in enumerate(str(n) for n in table["param_name"].values):
        stat = "theta_final_" + name[len(param) + 1:]
        if name.startswith(param + "_") and stat in table.data_vars:
            return np.asarray(table[stat].isel(param=p).values, dtype=float)
    return None


def _variable_means(ds, name):
    path = ds.attrs.get("path", "the dataset")
    allowed = [*_COUNT_VARIABLES, *ds.attrs.get("scenario_outputs", [])]
    if name not in allowed or name not in ds.variables:
        raise ValueError(f"{path}: metric var:{name}: no such per-run variable; allowed: {', '.join(allowed)}")
    v = ds[name]
    x = np.asarray(v.values, dtype=float)
    if v.dims == ("run", "update"):
        last = np.asarray(ds["n_updates"].values, dtype=np.int64)
        ok = (last >= 0) & (last < x.shape[1])
        x = np.where(ok, x[np.arange(x.shape[0]), np.clip(last, 0, x.shape[1] - 1)], np.nan)
    cell = np.asarray(ds["cell"].values, dtype=np.int64)
    use = stats.kept_runs(ds) & np.isfinite(x)
    C = int(ds.sizes["cell"])
    out = np.full(C, np.nan)
    for c in range(C):
        m = use & (cell == c)
        if m.any():
            out[c] = float(np.sum(x[m])) / int(m.sum())
    return out


def _indices(values, design, resamples, confidence, seed, native):
    core = None
    if native is not False:
        from .study import native_available, _core
        if native_available():
            core = _core()
        elif native:
            raise ImportError("hmco._core is not built")
    point = design["point"]
    if point is None:
        raise ValueError("the design has no design_point variable")
    args = (list(map(float, values)), design["method"], design["factors"], design["samples"], design["levels"],
            [int(p) for p in point], [list(map(float, v)) for v in design["values"]], int(resamples),
            float(confidence), int(seed))
    return core.design_indices(*args) if core is not None else design_indices(*args)


# ---- the NumPy copy of analysis/sensitivity (used without hmco._core; the same definitions) ----

_MASK = 0xFFFFFFFF


def philox4x32_10(c0, c1, c2, c3, k0, k1):
    """engine/rng.hpp's philox4x32_10 on uint64 arrays holding 32-bit words."""
    c0, c1, c2, c3 = (np.asarray(c, dtype=np.uint64) for c in (c0, c1, c2, c3))
    k0, k1 = np.uint64(k0 & _MASK), np.uint64(k1 & _MASK)
    m0, m1, w0, w1, mask = (np.uint64(v) for v in (0xD2511F53, 0xCD9E8D57, 0x9E3779B9, 0xBB67AE85, _MASK))
    s32 = np.uint64(32)
    for _ in range(10):
        p0, p1 = c0 * m0, c2 * m1
        c0, c1, c2, c3 = (p1 >> s32) ^ c1 ^ k0, p1 & mask, (p0 >> s32) ^ c3 ^ k1, p0 & mask
        k0, k1 = (k0 + w0) & mask, (k1 + w1) & mask
    return c0, c1, c2, c3


def bootstrap_rows(seed, b, n):
    """Rows 0..n-1 of bootstrap resample b (sobol_indices.hpp bootstrap_row)."""
    k = np.arange(n, dtype=np.uint64)
    block = k // np.uint64(4)
    words = philox4x32_10(block & np.uint64(_MASK), block >> np.uint64(32), np.full(n, b & _MASK, np.uint64),
                          np.full(n, b >> 32, np.uint64), seed & _MASK, seed >> 32)
    w = np.choose((k % np.uint64(4)).astype(np.int64), words)
    return ((w * np.uint64(n)) >> np.uint64(32)).astype(np.int64)


def _estimate(Y, rows):
    """V, S1, ST over base rows `rows` of Y (d + 2 blocks × N)."""
    A, B, AB = Y[0, rows], Y[1, rows], Y[2:, rows]
    n = len(rows)
    mean = (np.sum(A) + np.sum(B)) / (2 * n)
    V = (np.sum((A - mean) ** 2) + np.sum((B - mean) ** 2)) / (2 * n)
    if not V > 0:
        return V, np.full(AB.shape[0], np.nan), np.full(AB.shape[0], np.nan)
    return V, np.sum((B - mean) * (AB - A), axis=1) / n / V, np.sum((A - AB) ** 2, axis=1) / (2 * n) / V


def _percentile(x, confidence):
    x = x[np.isfinite(x)]
    if not len(x):
        return math.nan, math.nan
    return float(np.quantile(x, (1 - confidence) / 2)), float(np.quantile(x, (1 + confidence) / 2))


def saltelli_indices(y, d, resamples=RESAMPLES, confidence=0.95, seed=SEED):
    y = np.asarray(y, dtype=float)
    N = len(y) // (d + 2)
    if d < 1 or len(y) != N * (d + 2) or N < 2:
        raise ValueError(f"saltelli_indices: {len(y)} values, d = {d}: need N (d + 2) values with N >= 2, d >= 1")
    Y = y.reshape(d + 2, N)
    kept = np.flatnonzero(np.all(np.isfinite(Y), axis=0))
    nan = [math.nan] * d
    out = {"V": math.nan, "rows_used": len(kept), "rows_dropped": N - len(kept), "note": "",
           **{f: list(nan) for f in ("S1", "S1_low", "S1_high", "ST", "ST_low", "ST_high")}}
    if len(kept) < 2:
        out["note"] = (f"{len(kept)} of {N} base rows have a finite value in every block; the indices need at least 2")
        return out
    V, s1, st = _estimate(Y, kept)
    out["V"] = float(V)
    if not V > 0:
        out["note"] = "the outcome does not vary over A and B (V = 0)"
        return out
    bs1, bst = np.empty((resamples, d)), np.empty((resamples, d))
    for b in range(resamples):
        _, bs1[b], bst[b] = _estimate(Y, kept[bootstrap_rows(seed, b, len(kept))])
    out["S1"], out["ST"] = list(map(float, s1)), list(map(float, st))
    for i in range(d):
        out["S1_low"][i], out["S1_high"][i] = _percentile(bs1[:, i], confidence)
        out["ST_low"][i], out["ST_high"][i] = _percentile(bst[:, i], confidence)
    return out


def morris_indices(y, d, steps):
    """steps: r·d pairs (factor, signed unit-cube delta); morris.hpp."""
    y = np.asarray(y, dtype=float)
    r = len(y) // (d + 1)
    effects = [[] for _ in range(d)]
    dropped = [0] * d
    for t in range(r):
        for k in range(d):
            i, delta = steps[t * d + k]
            y0, y1 = y[t * (d + 1) + k], y[t * (d + 1) + k + 1]
            if math.isfinite(y0) and math.isfinite(y1):
                effects[i].append((y1 - y0) / delta)
            else:
                dropped[i] += 1
    out = {"mu_star": [], "mu": [], "sigma": [], "effects": [], "dropped": dropped, "trajectories": r}
    for e in effects:
        e = np.array(e)
        out["effects"].append(len(e))
        out["mu"].append(float(np.sum(e) / len(e)) if len(e) else math.nan)
        out["mu_star"].append(float(np.sum(np.abs(e)) / len(e)) if len(e) else math.nan)
        out["sigma"].append(float(np.sqrt(np.sum((e - out["mu"][-1]) ** 2) / (len(e) - 1))) if len(e) > 1 else math.nan)
    return out


def design_indices(metric, method, factors, samples, levels, point, values, resamples, confidence, seed):
    """analysis/sensitivity/design_indices.hpp's design_indices (hmco._core.design_indices)."""
    if method not in ("saltelli", "morris"):
        raise ValueError(f"design method {method!r}: sensitivity indices need design method \"saltelli\" "
                         "(Sobol' indices S1, ST) or \"morris\" (elementary effects mu*, sigma)")
    d = len(factors)
    if d == 0 or samples < 2 or (method == "morris" and levels < 2):
        raise ValueError(f"design of {d} factors, N = {samples}, levels = {levels}: need d >= 1, N >= 2, morris p >= 2")
    P = samples * (d + 1 if method == "morris" else d + 2)
    C = len(metric)
    if C == 0 or C % P or len(point) != C or any(int(p) != c % P for c, p in enumerate(point)):
        raise ValueError(f"{C} cells with design_point {list(point)[:8]}...: not cell = sweep_cell * P + point, P = {P}")
    metric = np.asarray(metric, dtype=float)
    out = []
    for g in range(C // P):
        y = metric[g * P:(g + 1) * P]
        if method == "saltelli":
            row = saltelli_indices(y, d, resamples, confidence, seed)
        else:
            delta = levels / (2.0 * (levels - 1))
            steps = []
            for t in range(samples):
                first = g * P + t * (d + 1)
                for k in range(d):
                    moved = [i for i in range(d) if values[i][first + k] != values[i][first + k + 1]]
                    if len(moved) != 1:
                        raise ValueError(f"morris trajectory {t}, step {k}: moves {len(moved)} factors; a step moves exactly one")
                    i = moved[0]
                    steps.append((i, delta if values[i][first + k + 1] > values[i][first + k] else -delta))
            row = morris_indices(y, d, steps)
        out.append({"sweep_cell": g, **row})
    return out
