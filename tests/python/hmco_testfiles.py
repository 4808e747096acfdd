"""Result files of schema 2 for the Python tests, and hostile variants of them.

* `golden(name)`: the path of data/golden/<name>.h5 (written by hmco in schema 2).
* `stamp(path)`: writes the HMCO-RESULT user block (crc32 of bytes [512, size), size) into a file
  created with a 512-byte user block, exactly as analysis/results/file_checksum.cpp does.
* `variant(good, dst, mutate)`: copies `good` to `dst`, lets `mutate(h5py.File opened r+)` change
  it, and re-stamps the checksum, so the change reaches the schema checks behind the checksum.
* `set_final(f, run, values)`, `make_pending(f, run)`: edits of one run inside `mutate`.
* `metadata_regions(data)`, `fix_checksums(data, regions)`, `crafted(good, dst, change)`: HDF5's own
  metadata structures located in a file's bytes, changed, their lookup3 checksums recomputed and
  the file re-stamped (the Python twin of tests/analysis/hdf5_metadata.hpp).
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


# --- HDF5's own metadata, changed the way an attacker can (tests/analysis/hdf5_metadata.hpp) ------

def lookup3(data: bytes) -> int:
    """Bob Jenkins' lookup3 hashlittle, initval 0: HDF5's metadata checksum."""
    mask = 0xFFFFFFFF

    def rot(x, k):
        return ((x << k) | (x >> (32 - k))) & mask

    length = len(data)
    a = b = c = (0xDEADBEEF + length) & mask
    i = 0
    while length - i > 12:
        a = (a + int.from_bytes(data[i:i + 4], "little")) & mask
        b = (b + int.from_bytes(data[i + 4:i + 8], "little")) & mask
        c = (c + int.from_bytes(data[i + 8:i + 12], "little")) & mask
        a = (a - c) & mask; a ^= rot(c, 4); c = (c + b) & mask
        b = (b - a) & mask; b ^= rot(a, 6); a = (a + c) & mask
        c = (c - b) & mask; c ^= rot(b, 8); b = (b + a) & mask
        a = (a - c) & mask; a ^= rot(c, 16); c = (c + b) & mask
        b = (b - a) & mask; b ^= rot(a, 19); a = (a + c) & mask
        c = (c - b) & mask; c ^= rot(b, 4); b = (b + a) & mask
        i += 12
    if length == i:
        return c
    tail = data[i:].ljust(12, b"\0")
    a = (a + int.from_bytes(tail[0:4], "little")) & mask
    b = (b + int.from_bytes(tail[4:8], "little")) & mask
    c = (c + int.from_bytes(tail[8:12], "little")) & mask
    c ^= b; c = (c - rot(b, 14)) & mask
    a ^= c; a = (a - rot(c, 11)) & mask
    b ^= a; b = (b - rot(a, 25)) & mask
    c ^= b; c = (c - rot(b, 16)) & mask
    a ^= c; a = (a - rot(c, 4)) & mask
    b ^= a; b = (b - rot(a, 14)) & mask
    c ^= b; c = (c - rot(b, 24)) & mask
    return c


def _find_all(data: bytes, signature: bytes):
    at = data.find(signature)
    while at >= 0:
        yield at
        at = data.find(signature, at + 1)


_TREE_HEADER = 24  # v1 B-tree node: signature, type, level, entries, two sibling addresses
_TREE_KEY = 48     # the largest key: chunk size, filter mask, 8-byte offsets of a rank-4 chunk + 1


def metadata_regions(data: bytes):
    """[(kind, begin, end, checksummed)] of the file's HDF5 metadata (tests/analysis/hdf5_metadata.hpp
    describes the structures): bytes [begin, end) may change; when checksummed, the lookup3 of them
    is stored at `end` and a checksummed region is used only if that checksum verifies."""
    regions = []

    def holds(begin, end):
        return end + 4 <= len(data) and lookup3(data[begin:end]) == int.from_bytes(data[end:end + 4], "little")

    def add(kind, begin, end, checksummed):
        if begin < end <= len(data) and (not checksummed or holds(begin, end)):
            regions.append((kind, begin, end, checksummed))

    for at in _find_all(data, b"\x89HDF\r\n\x1a\n"):
        if at + 48 <= len(data) and data[at + 8] == 2:
            add("SUPER", at, at + 44, True)
    for at in _find_all(data, b"OHDR"):
        if at + 6 > len(data) or data[at + 4] != 2:
            continue
        flags = data[at + 5]
        prefix = 6 + (16 if flags & 0x20 else 0) + (4 if flags & 0x10 else 0)
        size_bytes = 1 << (flags & 3)
        chunk = int.from_bytes(data[at + prefix:at + prefix + size_bytes], "little")
        add("OHDR", at, at + prefix + size_bytes + chunk, True)
    for at in _find_all(data, b"BTHD"):
        add("BTHD", at, at + 34, True)
    for at in _find_all(data, b"FRHP"):
        if data[at + 7:at + 9] == b"\0\0":  # no I/O filter: a fixed length
            add("FRHP", at, at + 142, True)
    starts = sorted([r[1] for r in regions] + [at for sig in (b"GCOL", b"TREE", b"HEAP", b"SNOD")
                                                for at in _find_all(data, sig)])
    for at in _find_all(data, b"GCOL"):
        add("GCOL", at, min(at + int.from_bytes(data[at + 8:at + 16], "little"), len(data)), False)
    for sig in (b"TREE", b"HEAP", b"SNOD"):
        for at in _find_all(data, sig):
            later = [s for s in starts if s > at]
            end = min(later[0] if later else len(data), at + 4096, len(data))
            if sig == b"TREE" and at + 8 <= len(data):  # the entries in use, keys of rank <= 4 at most
                end = min(end, at + _TREE_HEADER + int.from_bytes(data[at + 6:at + 8], "little") * (8 + _TREE_KEY)
                          + _TREE_KEY)
            add(sig.decode(), at, end, False)
    return sorted(regions, key=lambda r: r[1])


def fix_checksums(data: bytearray, regions) -> None:
    """Recomputes the stored lookup3 of every checksummed region."""
    for _, begin, end, checksummed in regions:
        if checksummed and end + 4 <= len(data):
            data[end:end + 4] = lookup3(bytes(data[begin:end])).to_bytes(4, "little")


def crafted(good, dst, change) -> str:
    """`good` with change(bytearray, regions) applied to its bytes, HDF5's checksums of the changed
    structures recomputed and the whole-file checksum re-stamped: a file only libhdf5's parser
    stands against."""
    data = bytearray(open(good, "rb").read())
    regions = metadata_regions(bytes(data))
    change(data, regions)
    fix_checksums(data, regions)
    with open(dst, "wb") as f:
        f.write(bytes(data))
    stamp(dst)
    return dst
