"""The memory a result file needs, checked before anything of that size is allocated: a valid shard
file holds the whole study's run dimension, and a crafted file's dimensions may claim any length."""
from __future__ import annotations

from .schema import RUN_VARIABLES


def load_bytes(lengths: dict[str, int], outputs: int = 0) -> int:
    """Bytes the per-run variables of a file with these dimension lengths take in memory once
    loaded (the dimension scales, every variable of RUN_VARIABLES and `outputs` scenario outputs,
    counted per update; n_loop_episodes decoded to float64, as xarray does)."""
    total = sum(8 * n for n in lengths.values()) + 8 * outputs * lengths.get("run", 0) * lengths.get("update", 0)
    for name, (dims, kind, size, fill) in RUN_VARIABLES.items():
        if any(d not in lengths for d in dims):
            continue
        count = 1
        for d in dims:
            count *= lengths[d]
        total += count * (8 if fill is not None else size)
    return total


def available_memory() -> int | None:
    """MemAvailable of /proc/meminfo in bytes; None where it cannot be read."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


def check_bytes(lengths: dict[str, int]) -> int:
    """Bytes the checks of a lazy load hold at once (hmco.checks, hmco.check_values, hmco.reading):
    a dimension scale twice (its values and 0..n-1), the seven integer per-run variables as int64,
    and a block of runs of a variable, at least one run's row, about six times (the block, the
    values compared with it and their masks)."""
    row = 0
    for dims, _, _, _ in RUN_VARIABLES.values():
        if dims[0] == "run" and all(d in lengths for d in dims):
            count = 8
            for d in dims[1:]:
                count *= lengths[d]
            row = max(row, count)
    scales = 2 * 8 * max(lengths.values(), default=0) + sum(8 * n for n in lengths.values())
    return scales + 8 * 8 * lengths.get("run", 0) + 6 * max(row, 8 << 20)


def check_memory(path: str, lengths: dict[str, int], outputs: int = 0, lazy: bool = True) -> None:
    """MemoryError, before anything is allocated, if checking (lazy) or loading (not lazy) the file
    needs more memory than there is (a valid shard file of a huge study, or a file whose dimensions
    claim one)."""
    need, available = (check_bytes(lengths) if lazy else load_bytes(lengths, outputs)), available_memory()
    if available is not None and need > available:
        raise MemoryError(f"{path}: holding its {lengths.get('run', 0)} runs in memory needs {need} bytes"
                          f"{' to check them' if lazy else ''}, {available} available")
