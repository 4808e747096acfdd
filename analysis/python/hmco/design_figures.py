"""The figure of a design with sensitivity indices (a saltelli or morris [design], README "Designs and
sensitivity indices"): per metric, the factors' first-order and total Sobol' indices as bars with their
95% bootstrap CIs (saltelli), or Morris' μ* and σ (morris). hmco.figures draws it for such a file
instead of the per-cell figures, which assume a grid."""
from __future__ import annotations

import numpy as np

# The metrics drawn, each where the file has it (hmco.sensitivity's names: hmco summarize's columns).
METRICS = ("within_share", "error_median", "settle_episodes_median", "return_final_mean")
INDEX_DESIGNS = ("saltelli", "morris")


def has_indices(ds) -> bool:
    return str(ds.attrs.get("design_method", "")) in INDEX_DESIGNS


def _panels(ds):
    from .sensitivity import sensitivity

    out = []
    for metric in METRICS:
        try:
            s = sensitivity(ds, metric=metric)
        except ValueError:  # the file has no such column (no optimum, say)
            continue
        if "sweep_cell" in s.dims:
            out += [(f"{metric}, sweep cell {i}", s.isel(sweep_cell=i)) for i in range(s.sizes["sweep_cell"])]
        else:
            out.append((metric, s))
    return out


def sensitivity_figure(ds, outdir, study, save, grid):
    """Draw the indices of every metric the file has; returns the figures (one, or none without panels).
    save and grid are hmco.figures' helpers (file naming and panel layout)."""
    import matplotlib.pyplot as plt

    panels = [(m, s) for m, s in _panels(ds) if np.isfinite(float(s["V"])) and float(s["V"]) > 0] \
        if str(ds.attrs["design_method"]) == "saltelli" else _panels(ds)
    if not panels:
        return []
    fig, axes = grid(len(panels), w=5.2, h=3.6)
    saltelli = str(ds.attrs["design_method"]) == "saltelli"
    for ax, (metric, s) in zip(axes, panels):
        names = [str(f) for f in s["factor"].values]
        x = np.arange(len(names))
        if saltelli:
            for off, idx, colour in ((-0.2, "S1", "tab:blue"), (0.2, "ST", "tab:orange")):
                v = s[idx].values
                err = np.vstack([v - s[f"{idx}_low"].values, s[f"{idx}_high"].values - v])
                ax.bar(x + off, v, 0.4, yerr=np.clip(err, 0, None), capsize=2, color=colour, label=idx)
            ax.axhline(0, color="k", lw=0.5)
            ax.set_ylabel("Sobol' index (95% CI)")
        else:
            ax.bar(x - 0.2, s["mu_star"].values, 0.4, color="tab:blue", label="μ*")
            ax.bar(x + 0.2, s["sigma"].values, 0.4, color="tab:orange", label="σ")
            ax.set_ylabel("elementary effect")
        ax.set_xticks(x, names, rotation=35, ha="right", fontsize=7)
        ax.set_title(metric, fontsize=9)
        ax.legend(fontsize=7)
    title = (f"{study}: sensitivity indices of a {ds.attrs['design_method']} design "
             f"(N = {int(ds.attrs['design_samples'])}, {ds.sizes['run']} runs)")
    fig.suptitle(title, fontsize=10)
    plt_fig = save(fig, outdir, study, "sensitivity", title, "")
    plt.close("all")
    return [plt_fig]
