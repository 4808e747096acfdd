"""Shared by test_python_*.py: the small study both `hmco run` and hmco.run compute, the hmco
program (HMCO_EXE) and the skip when the native module hmco._core is not built."""
import os
import subprocess

import pytest

import hmco

EXE = os.environ.get("HMCO_EXE", "")
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BETA10 = os.path.join(REPO, "studies", "thesis", "joystick_beta10.toml")

# ctest sets HMCO_CORE to this build's module: then a module that fails to load is a failure, not a skip.
needs_core = pytest.mark.skipif(not os.environ.get("HMCO_CORE") and not hmco.native_available(),
                                reason="hmco._core is not built (needs python3-dev and pybind11-dev)")
needs_exe = pytest.mark.skipif(not (EXE and os.access(EXE, os.X_OK)),
                               reason="HMCO_EXE (the hmco program) is not set; ctest sets it")

# tests/cli/test_cli.cpp's small study: 2 cells × 6 replicates, short loops.
SMALL = {
    "study": {"name": "small", "replicates": 6, "seed": 3},
    "scenario": {"kind": "joystick", "twist_deg": 40},
    "learning": {"n_min": 5, "n_max": 15, "max_updates": 12},
    "sweep": {"scenario.start": ["fixed", "random"]},
}


def small_study_file(directory, replicates=6):
    path = os.path.join(directory, "small.toml")
    config = dict(SMALL, study=dict(SMALL["study"], replicates=replicates))
    with open(path, "w") as f:
        f.write(hmco.toml_write.dumps(config))
    return path


def hmco_cli(*args, timeout=600):
    return subprocess.run([EXE, *map(str, args)], capture_output=True, text=True, timeout=timeout)


def same_datasets(a, b):
    """h5diff of every object with its attributes, root attributes (created_utc, wall_seconds,
    command_line, threads, ...) excluded — what the CLI's own tests compare."""
    done = subprocess.run(["h5diff", "--exclude-attribute", "/", str(a), str(b)], capture_output=True, text=True)
    return done.returncode == 0, done.stdout[:2000] + done.stderr[:2000]
