"""The one thing pyproject.toml cannot say: the version is the repository's VERSION file (two
folders up), copied into the built package so that hmco/_version.py reads it once installed."""
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent
SOURCES = (HERE / "hmco" / "VERSION", HERE.parents[1] / "VERSION")  # an unpacked sdist, the repository
VERSION_FILE = next((p for p in SOURCES if p.is_file()), None)
if VERSION_FILE is None:
    raise SystemExit(f"hmco: no VERSION file at {' or '.join(map(str, SOURCES))}")


class BuildWithVersion(build_py):
    def run(self):
        super().run()
        target = Path(self.build_lib) / "hmco" / "VERSION"
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(VERSION_FILE.read_text(encoding="ascii"), encoding="ascii")


setup(version=VERSION_FILE.read_text(encoding="ascii").strip(), cmdclass={"build_py": BuildWithVersion})
