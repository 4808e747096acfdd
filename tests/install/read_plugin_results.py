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
s = hmco.summary(full)
assert (s["optimum"] == "none").all() and (s["return_final_n"] == 4).all(), s
assert np.isfinite(s["return_final_median"]).all(), s
assert not {"zeta_final_median", "kd_star"} & set(s.variables), "a plugin's cell got the seesaw's statistics"
print(f"{hmco.study_name(full)} {full.sizes['run']} runs {hmco.n_cells(full)} cells: merged = unsharded")
