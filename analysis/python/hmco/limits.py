"""The size limits of a study, its journal and its result file: engine/limits.hpp, as numbers.

Generated from engine/limits.hpp (hmco._core.limits_module()); do not edit. After a change there, rebuild
hmco_python and write this file again:
    PYTHONPATH=analysis/python HMCO_CORE=$(ls build/release/python/hmco/_core*.so) /usr/bin/python3 -c \
        "from hmco.study import _core; open('analysis/python/hmco/limits.py', 'w').write(_core().limits_module())"
tests/python/test_limits.py fails while this file differs from what the build's table generates.
"""

MAX_CELLS = 1000000  # sweep cells of a study
MAX_REPLICATES = 10000000  # study.replicates and study.precision.max_replicates
MAX_RUNS = 1000000000000  # runs of a study, cells x study.replicates
MAX_UPDATES = 100000  # learning.max_updates
MAX_PARAMS = 4096  # learned parameters of a cell, all agents together
MAX_AGENTS = 4096  # [[agents]] of a study
MAX_TRACE_ROWS = 409600001  # trace rows, 1 + max_updates x agents
MAX_EPISODES = 1000000000000  # learning.max_episodes, and episodes recorded per run
MAX_SWEEP_AXES = 64  # [sweep] axes of a study
MAX_NAME_LENGTH = 100  # bytes of study.name and of an agent name
MAX_TEXT_BYTES = 16777216  # bytes of a TOML text (study file, --set, stored config) or a stored command line
MAX_KEY_PARTS = 16  # dotted parts of one TOML key
MAX_NESTING = 16  # TOML arrays / inline tables nested inside each other

# Every limit by name: (max, the result-file dimension it bounds or "", meaning).
LIMITS = {
    "cells": (MAX_CELLS, "cell", "sweep cells of a study"),
    "replicates": (MAX_REPLICATES, "", "study.replicates and study.precision.max_replicates"),
    "runs": (MAX_RUNS, "run", "runs of a study, cells x study.replicates"),
    "updates": (MAX_UPDATES, "", "learning.max_updates"),
    "params": (MAX_PARAMS, "param", "learned parameters of a cell, all agents together"),
    "agents": (MAX_AGENTS, "agent", "[[agents]] of a study"),
    "trace_rows": (MAX_TRACE_ROWS, "update", "trace rows, 1 + max_updates x agents"),
    "episodes": (MAX_EPISODES, "episode", "learning.max_episodes, and episodes recorded per run"),
    "sweep_axes": (MAX_SWEEP_AXES, "", "[sweep] axes of a study"),
    "name_length": (MAX_NAME_LENGTH, "", "bytes of study.name and of an agent name"),
    "text_bytes": (MAX_TEXT_BYTES, "", "bytes of a TOML text (study file, --set, stored config) or a stored command line"),
    "key_parts": (MAX_KEY_PARTS, "", "dotted parts of one TOML key"),
    "nesting": (MAX_NESTING, "", "TOML arrays / inline tables nested inside each other"),
}

# The longest each result-file dimension may be.
DIMENSION_MAX = {
    "cell": MAX_CELLS,
    "run": MAX_RUNS,
    "param": MAX_PARAMS,
    "agent": MAX_AGENTS,
    "update": MAX_TRACE_ROWS,
    "episode": MAX_EPISODES,
}
