"""hmco — load hmco result files, compute engine/MODEL.md §5a statistics, draw the thesis figures, write the
reproduction report.

Needs Debian's numpy, scipy, h5py, xarray, h5netcdf, matplotlib (use /usr/bin/python3) and
`PYTHONPATH=analysis/python`.

Running (hmco.study; needs the native module hmco._core, built with the project when python3-dev
and pybind11-dev are installed — without it `import hmco` works and these raise ImportError)
    study = hmco.Study.from_file("studies/thesis/<study>.toml", set={"study.replicates": 20})
    print(study.plan())                      # `hmco plan`'s text; study.plan().runs, .env_steps_bound, ...
    ds = hmco.run(study, threads=0, out="b10.h5")   # `hmco run`: the same file; returns hmco.load of it
    ds = hmco.run({"scenario": {"kind": KIND}}, set={"study.replicates": 5})   # out=None: a temp file
    hmco.run(study, out="b10.h5", resume=True)      # after Ctrl-C (KeyboardInterrupt; the journal is kept)
    hmco.keys()                              # `hmco keys` as dicts (key, type, unit, default, allowed, meaning)
    hmco.ConfigError (.key), hmco.UsageError, hmco.RunError   # `hmco run`'s refusals and failures

Loading
    ds = hmco.load("out.h5")          # xarray.Dataset, lazy (read on access); hmco.FormatError on bad files
    hmco.load("out.h5", lazy=False)    # everything in memory, the file closed; chunks=... for dask
    ds.hmco.config, hmco.config(ds)    # resolved study config (dict, parsed from the root attr config_toml)
    ds.isel(run=slice(0, 10)).to_netcdf("sub.nc")   # every attribute is NetCDF's; ds.hmco works on it again
    u = hmco.unstack(ds)               # dims = sweep axes + replicate (+ update, param, ...): u.sel(twist_deg=120)
    hmco.stack(u)                      # the inverse, identical to ds
    ds["twist_deg"], ds["twist_deg_run"]   # a sweep axis on `cell`, and broadcast per run
    hmco.per_run(ds, "scenario.twist_deg") # any sweep axis or config key, one value per run
    ds["status"], ds["status_label"]       # int8 code and its flag_meanings label per run
    hmco.status_categorical(ds)            # pandas.Categorical of the status
    ds["param_name"]                       # coordinate on `param` ("machine.theta", "machine.kd")

Statistics (formulas in hmco.stats' docstring; `hmco summarize` in C++ uses the same)
    hmco.wrap_deg(x), hmco.winding(theta_rad, beta_rad)
    hmco.wilson(k, n) -> (p, lo, hi)     # 95% Wilson interval, z = Φ⁻¹(0.975)
    hmco.bootstrap_median_ci(x, B=2000, seed=0) -> (median, lo, hi)
    hmco.t_mean_ci(x, level=0.95) -> (mean, lo, hi)
    hmco.median_ci(x) -> (lo, hi)         # order-statistic 95% interval of the median
    hmco.settle(ds, tol=None) -> (settle_update, settle_episodes) per run
    s = hmco.summary(ds)                 # `hmco summarize`'s table as an xarray.Dataset over cell, with CIs:
    s["within_share"], s["theta_final_median"].sel(param=0), s.where(s.start == "fixed", drop=True)
    # (hmco.cell_summary's docstring: variables, intervals; hmco.cell_table is its former name)
    hmco.scenarios.<kind>: a scenario's own statistics and figures (hmco/scenarios/__init__.py), e.g.
    its optimum; the functions it exports (EXPORTS) are hmco's too (hmco.critical_kd, hmco.rollout)

Command line
    python -m hmco.figures FILE.h5... -o DIR     # PNG + SVG figures fitting each file's scenario
    python -m hmco.report RESULTS_DIR -o report/ # report/index.html + report/report.md, one section
                                                 # per claim of data/thesis_reference.toml

Verdicts are `reproduced`, `partly`, `not reproduced`, or `pending` (study file absent); the rules
are code in hmco.rules (one module per topic) with their thresholds in data/thesis_reference.toml;
hmco.report drives them, hmco.render writes the pages, hmco.complexity_fit is the cost fit the
report and benches/summarize_results.py share.
"""
from ._version import __version__
from .errors import ConfigError, UsageError, RunError
from .study import Study, Plan, run, keys, engine_version, native_available
from .io import (FormatError, CellIndexError, load, config, per_run, per_cell, sweep_axes, n_cells, status_labels,
                 status_categorical, config_value, scenario_kind, study_name, unstack, stack)
from .stats import wrap_deg, winding, wilson, bootstrap_median_ci, median_ci, t_mean_ci, settle, summary, cell_table
from .sensitivity import sensitivity
from . import scenarios

try:  # ds.hmco (hmco.accessor); `import hmco` to run studies needs no xarray
    from . import accessor  # noqa: F401
except ImportError:
    pass

globals().update(scenarios.exports())  # each scenario module's EXPORTS (hmco/scenarios/__init__.py)

__all__ = ["__version__", "ConfigError", "UsageError", "RunError", "Study", "Plan", "run", "keys", "engine_version",
           "native_available", "FormatError", "CellIndexError", "load", "config", "unstack", "stack", "per_run",
           "per_cell", "sweep_axes", "n_cells", "status_labels",
           "status_categorical", "config_value", "scenario_kind", "study_name", "wrap_deg", "winding",
           "wilson", "bootstrap_median_ci", "median_ci", "t_mean_ci", "settle", "summary", "cell_table", "sensitivity", "scenarios",
           *scenarios.exports()]
