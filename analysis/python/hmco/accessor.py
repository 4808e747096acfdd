"""`ds.hmco`: hmco's view of a loaded result (an xarray accessor, registered when hmco is imported),
on the Dataset of hmco.load, on any selection of it, and on one saved with to_netcdf and opened
again with xarray.open_dataset.

    ds.hmco.config       the resolved study config, parsed from the root attribute config_toml
    ds.hmco.unstack()    hmco.unstack(ds): dims = the sweep axes + replicate (hmco.reshape)
    u.hmco.stack()       hmco.stack(u): back to the file's dims run, cell
    ds.hmco.sweep_axes   the sweep-axis variable names, in axis order
"""
from __future__ import annotations

import xarray as xr

from . import cells, config_attr, reshape


@xr.register_dataset_accessor("hmco")
class HmcoAccessor:
    def __init__(self, ds):
        self._ds = ds

    @property
    def config(self) -> dict:
        return config_attr.config(self._ds)

    @property
    def sweep_axes(self) -> list[str]:
        return cells.sweep_axes(self._ds)

    def unstack(self):
        return reshape.unstack(self._ds)

    def stack(self):
        return reshape.stack(self._ds)
