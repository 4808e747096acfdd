"""Statistics of engine/MODEL.md §5a, computed from the per-update traces of a loaded result file —
the names of its modules in one place (`hmco.stats.X` keeps working for every X below):

* hmco.angles — wrapping and winding numbers of angles (wrap_deg, wind_deg, wrap_rad, winding).
* hmco.intervals — quantiles, locate (mean, quartiles, t interval), Wilson, the order-statistic
  interval of a median, the bootstraps the report's rules compare cells with.
* hmco.runs — per run: the kept runs, the bands, final_return, settle times.
* hmco.cell_summary — per cell: `summary(ds)`, the table `hmco summarize` prints as an
  xarray.Dataset with the intervals of its estimates (`cell_table` is its former name).

Each module's docstring states its definitions; analysis/summary/summarize.hpp states the same for
the C++ side, and tests/python/test_stats_agree.py requires equal numbers on every golden file.
"""
from __future__ import annotations

from .angles import DEG_PER_RAD, wind_deg, winding, wrap_deg, wrap_rad
from .cell_summary import LOCATED, CellGroups, ScenarioTable, cell_table, scenario_table, summary
from .intervals import (LEVEL, bootstrap_mean_diff_ci, bootstrap_median_ci, bootstrap_ratio_of_medians_ci,
                        iqr, locate, median_ci, newcombe_diff, normal_quantile, quantile_sorted, t_mean_ci,
                        t_quantile, wilson, wilson_mean_share)
from .runs import (ANGLE_TOL_DEG, ANGLE_TOL_RAD, GAIN_TOL_REL, KEPT_LABELS, SETTLE_GAIN_ABS, SETTLE_GAIN_REL,
                   default_settle_tol, diverged_runs, final_return, finished_runs, is_angle, kept_runs, per_run_or,
                   settle)

__all__ = ["ANGLE_TOL_DEG", "ANGLE_TOL_RAD", "CellGroups", "DEG_PER_RAD", "GAIN_TOL_REL", "KEPT_LABELS", "LEVEL",
           "LOCATED", "SETTLE_GAIN_ABS", "SETTLE_GAIN_REL", "ScenarioTable", "bootstrap_mean_diff_ci",
           "bootstrap_median_ci", "bootstrap_ratio_of_medians_ci", "cell_table", "default_settle_tol",
           "diverged_runs", "final_return", "finished_runs", "iqr", "is_angle", "kept_runs", "locate", "median_ci",
           "normal_quantile", "newcombe_diff", "per_run_or", "quantile_sorted", "scenario_table", "settle", "summary", "t_mean_ci",
           "t_quantile", "wilson", "wilson_mean_share", "wind_deg", "winding", "wrap_deg", "wrap_rad"]
