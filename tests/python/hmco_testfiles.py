"""Result files of schema 2 for the Python tests, and hostile variants of them.

* `golden(name)`: the path of data/golden/<name>.h5 (written by hmco in schema 2).
* `stamp(path)`: writes the HMCO-RESULT user block (crc32 of bytes [512, size), size) into a file
  created with a 512-byte user block, exactly as analysis/results/file_checksum.cpp does.
* `variant(good, dst, mutate)`: copies `good` to `dst`, lets `mutate(h5py.File opened r+)` change
  it, and re-stamps the checksum, so the change reaches the schema checks behind the checksum.
* `set_final(f, run, values)`, `make_pending(f, run)`: edits of one run inside `mutate`.
"""
import os
import shutil
import zlib

import numpy as np

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
GOLDEN = os.path.join(REPO, "data", "golden")
USER_BLOCK = 512
MAGIC = b"HMCO-RESULT\n"


def block_text(crc, size):
    return b"HMCO-RESULT\ncrc32 %08x\nsize %d\n" % (crc, size)


def file_crc(path):
    crc = 0
    with open(path, "rb") as f:
        f.seek(USER_BLOCK)
        while True:
            piece = f.read(1 << 20)
            if not piece:
                return crc
            crc = zlib.crc32(piece, crc)


def stamp(path):
    size = os.path.getsize(path)
    assert size >= USER_BLOCK, path
    block = block_text(file_crc(path), size)
    with open(path, "r+b") as f:
        f.write(block.ljust(USER_BLOCK, b"\0"))


def golden(name):
    path = os.path.join(GOLDEN, name + ".h5")
    with open(path, "rb") as f:
        assert f.read(len(MAGIC)) == MAGIC, f"{path} is not a schema-2 result file (regenerate data/golden)"
    return path


def variant(good, dst, mutate):
    """`good` copied to `dst`, changed by mutate(h5py.File r+), checksum re-stamped."""
    import h5py

    shutil.copy(good, dst)
    with h5py.File(dst, "r+") as f:
        mutate(f)
    stamp(dst)
    return dst


def replace_dataset(f, name, data, dims=None, **kwargs):
    """Replace dataset `name` by `data` (attributes except DIMENSION_LIST kept; dimension scales
    attached as `dims` names when given)."""
    old = f[name]
    attrs = [(k, old.attrs[k], old.attrs.get_id(k).dtype) for k in old.attrs.keys() if k != "DIMENSION_LIST"]
    del f[name]
    data = np.asarray(data)
    ds = f.create_dataset(name, data=data, chunks=kwargs.pop("chunks", data.shape if data.size else None),
                          **kwargs)
    for k, v, t in attrs:
        ds.attrs.create(k, v, dtype=t)
    for i, dim in enumerate(dims or ()):
        ds.dims[i].attach_scale(f[dim])
    return ds


def set_final(f, run, values):
    """θ_final of `run` and its trace row n_updates (the reader requires them bitwise equal)."""
    n = int(f["n_updates"][run])
    theta = f["theta"][run]
    theta[n, :] = values
    f["theta"][run] = theta
    f["theta_final"][run] = values


def make_pending(f, run):
    """`run` as not yet written: status −1 and the fill values."""
    f["status"][run] = -1
    for name in ("_nc4_non_coord_cell", "replicate", "n_updates", "n_episodes", "n_steps", "n_skipped_loops"):
        f[name][run] = -1
    for name in ("theta", "grad", "return_mean", "sigma", "zeta"):
        d = f[name]
        d[run] = np.full(d.shape[1:], np.nan)
    f["n_loop_episodes"][run] = np.full(f["n_loop_episodes"].shape[1:], -1)
    f["theta_final"][run] = np.full(f["theta_final"].shape[1:], np.nan)
