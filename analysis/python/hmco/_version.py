"""The hmco version: the one number in the repository's VERSION file, which CMake's project(), the
program's --version, every result file's hmco_version and this module all read. Installed, the file
sits next to this module (cmake --install copies it); in the source tree it is at the top."""
from pathlib import Path


def _read_version() -> str:
    here = Path(__file__).resolve().parent
    for candidate in (here / "VERSION", here.parents[2] / "VERSION"):
        if candidate.is_file():
            return candidate.read_text(encoding="ascii").strip()
    return "unknown"


__version__ = _read_version()
