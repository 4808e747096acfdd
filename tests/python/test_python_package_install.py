"""analysis/python/pyproject.toml: `pip install --no-build-isolation` gives an importable hmco whose
version is the repository's VERSION file (the one source; hmco/_version.py reads it installed).
Needs pip (Debian: python3-pip) with setuptools and wheel (python3-setuptools, python3-wheel)."""
import importlib.util
import os
import shutil
import subprocess
import sys

import pytest

import hmco_testfiles

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PACKAGE = os.path.join(REPO, "analysis", "python")


def _missing():
    for module, debian in (("pip", "python3-pip"), ("setuptools", "python3-setuptools"), ("wheel", "python3-wheel")):
        if importlib.util.find_spec(module) is None:
            return f"{module} is not installed (Debian: {debian})"
    return None


@pytest.mark.skipif(_missing() is not None, reason=str(_missing()))
def test_pip_install_gives_the_package_with_the_repositorys_version(tmp_path):
    # A copy of the repository's layout (VERSION at the top, the package two folders down), so the
    # build writes nothing into the source tree.
    src = tmp_path / "repo"
    shutil.copyfile(os.path.join(REPO, "VERSION"), tmp_path / "VERSION")
    shutil.copytree(PACKAGE, src / "analysis" / "python",
                    ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__", "_core*.so"))
    shutil.move(str(tmp_path / "VERSION"), src / "VERSION")
    target = tmp_path / "site"
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--no-build-isolation", "--no-deps", "--no-index",
                           "--no-cache-dir", "--disable-pip-version-check", "--target", str(target),
                           str(src / "analysis" / "python")], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert (target / "hmco" / "VERSION").read_text().strip() == (src / "VERSION").read_text().strip()
    probe = ("import hmco, sys; ds = hmco.load(sys.argv[1]); print(hmco.__version__, hmco.__file__, "
             "ds.hmco.config['study']['name'], hmco.unstack(ds).sizes['replicate'])")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "HMCO_CORE")}
    run = subprocess.run([sys.executable, "-c", probe, hmco_testfiles.golden("joystick_tiny")], capture_output=True,
                         text=True, cwd=tmp_path, env=dict(env, PYTHONPATH=str(target)), timeout=300)
    assert run.returncode == 0, run.stderr[-2000:]
    version, where, name, replicates = run.stdout.split()
    with open(os.path.join(REPO, "VERSION")) as f:
        assert version == f.read().strip()
    assert where.startswith(str(target)) and name == "joystick_tiny" and replicates == "8"
