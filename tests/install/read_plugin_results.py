"""install_plugin_example: the installed Python package loads a plugin scenario's result file and
the merge of its two shards (argv[1], argv[2]) without the plugin, checks that every per-run
variable of the merged file equals the unsharded file's bit for bit, that the generic statistics
cover every cell, and prints "<study> <runs> runs <cells> cells: merged = unsharded"."""
import sys

import numpy as np

import hmco

full, merged = hmco.load(sys.argv[1]), hmco.load(sys.argv[2])
assert hmco.scenario_kind(full) == "reach", hmco.scenario_kind(full)
for name, var in full.data_vars.items():
    if "run" not in var.dims:
        continue
    a, b = var.values, merged[name].values
    same = a.shape == b.shape and (a.tobytes() == b.tobytes() if a.dtype != object else (a == b).all())
    assert same, f"{name} differs between the unsharded and the merged file"
rows = hmco.cell_table(full, B=50)
for r in rows:
    assert r["optimum"] == "none" and r["return_final"]["n"] == 4 and np.isfinite(r["return_final"]["median"]), r
    assert "zeta_final" not in r and "kd_star" not in r, "a plugin's cell got the seesaw's statistics"
print(f"{hmco.study_name(full)} {full.sizes['run']} runs {hmco.n_cells(full)} cells: merged = unsharded")
