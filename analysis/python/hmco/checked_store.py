"""xarray's h5netcdf store whose lazily checked variables (hmco.run_blocks) check the blocks of runs
a read selects before it reads them: every path from the Dataset to those values (indexing,
.values, .load(), dask chunks, to_netcdf) goes through CheckedArray.__getitem__."""
from __future__ import annotations

import xarray as xr
from xarray.backends.h5netcdf_ import H5NetCDFArrayWrapper
from xarray.core import indexing


class CheckedArray(xr.backends.BackendArray):
    def __init__(self, inner, checks, name: str):
        self.inner, self.checks, self.name = inner, checks, name
        self.shape, self.dtype = inner.shape, inner.dtype

    def __getitem__(self, key):
        self.checks.ensure(self.name, key.tuple[0])  # the run dimension's index: an int, slice or array
        return self.inner[key]


class CheckedStore(xr.backends.H5NetCDFStore):
    def __init__(self, manager, checks, **kwargs):
        super().__init__(manager, **kwargs)
        self._checks = checks

    def open_store_variable(self, name, var):
        v = super().open_store_variable(name, var)
        if not self._checks.is_lazy(name):
            return v
        data = indexing.LazilyIndexedArray(CheckedArray(H5NetCDFArrayWrapper(name, self), self._checks, name))
        return xr.Variable(v.dims, data, v.attrs, v.encoding)
