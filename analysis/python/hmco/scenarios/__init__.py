"""One module per scenario that has statistics and figures of its own: hmco.scenarios.<name>, the
<name> being the scenario.kind stored in the result file (engine/scenarios/<name>/ is the same
scenario's engine side, its `<name>_summary.cpp` the C++ twin of its statistics). hmco.stats and
hmco.figures ask `module(kind)` and fall back to the generic statistics and figures over the outputs
every file has when it returns None (a plugin's scenario, read without its code).

What a scenario module may define (each optional):
  ANGLES = True                 its "rad" parameters are angles, shown and judged in degrees
  class Table(hmco.stats.ScenarioTable)   its optimum, error and columns in hmco.summary
  extra_figures(ds, outdir, study)        figures drawn whatever the number of cells
  cell_figures(ds, outdir, study)         the figures of a study with few cells
  sweep_metrics(ds, s)                    the per-cell metrics of a sweep's figures, s = hmco.summary(ds)
  agent_params(agent, get)                an agent's learned parameters (hmco.study_match)
  EXPORTS = ("name", ...)                 functions hmco re-exports at the top level
"""
from __future__ import annotations

import importlib
import pkgutil


def module(kind):
    """The module of scenario `kind`, or None when it has none."""
    kind = str(kind or "")
    if not kind.isidentifier() or kind.startswith("_") or kind not in names():
        return None
    return importlib.import_module(f"{__name__}.{kind}")


def names():
    """The scenarios that have a module here."""
    return sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_"))


def exports():
    """{name: function} of every scenario module's EXPORTS (hmco's top-level names)."""
    out = {}
    for n in names():
        mod = module(n)
        for e in getattr(mod, "EXPORTS", ()):
            out[e] = getattr(mod, e)
    return out
