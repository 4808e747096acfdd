#!/usr/bin/env python3
"""No product file outside a scenario's own home names a built-in scenario.

A built-in scenario is a folder engine/scenarios/<name>/ (DESIGN.md "Adding a scenario"); its
Python statistics and figures are analysis/python/hmco/scenarios/<name>.py. Everything else in the
product — engine/, analysis/ (the C++ and the Python package), studies/cli, studies/config,
studies/python, studies/mpi — must not name one (case-insensitive substring, comments and strings
too): the core reaches a scenario only through its registration, its summary and its Python module.
Documentation (*.md) may name them.

Each hit is reported as file:line. ALLOWED lists, per file, the lines that still name a scenario
and why; an entry that matches nothing any more fails too, so the list only shrinks.

Usage: scenario_names.py REPOSITORY_ROOT   (exit 0: clean; 1: hits or stale entries, listed)
"""
import os
import re
import sys

# Where the product lives (relative to the repository root).
PRODUCT = ["engine", "analysis", "studies/cli", "studies/config", "studies/python", "studies/mpi"]

# file → [(substring of the line, reason)]: lines that may still name a built-in scenario; a
# substring of "" allows every line of the file. An entry that matches no line fails (stale).
_SCHEMA2 = ("a schema-2 file held the built-ins' outputs under fixed names: reading one needs the built-ins' "
            "map, generated from their registrations' schema2_name (hmco._core.schema2_outputs)")
_POLICY = ("the joystick's policy family (angle policy, rbf features) is still in engine/policy, though nothing outside "
           "the joystick's folder reads it any more (the default lane count is the registration's preferred_lanes, "
           "ScoreRows is generic): it can move into engine/scenarios/joystick/")
_RULES = ("a report rule checks one claim of data/thesis_reference.toml about one scenario's studies; its "
          "name and the rule ids are that file's keys")
ALLOWED = {
    "engine/options.hpp": [
        ("enum class ScenarioKind : int { kJoystick = 0, kSeesaw = 1 };",
         "the built-ins' kind values, which tests, benches and tests/install's consumer spell "
         "ScenarioKind::kJoystick; the values are the registration order of registry.cpp"),
    ],
    "engine/scenarios/registry.cpp": [
        ("ScenarioRegistration joystick_registration();", "the list of built-ins: a static library drops "
         "an object nothing references, so the registry calls each built-in's registration by name"),
        ("ScenarioRegistration seesaw_registration();", "the list of built-ins (as above)"),
        ("&joystick_registration", "the list of built-ins (as above)"),
        ("&seesaw_registration", "the list of built-ins (as above)"),
    ],
    "analysis/python/hmco/reading.py": [
        ('get("kind", "joystick")', "a config without scenario.kind is a joystick study (the key's default)"),
    ],
    "analysis/python/hmco/dataset.py": [("(the joystick's", _SCHEMA2), ("(a joystick's NaN zeta)", _SCHEMA2)],
    "analysis/python/hmco/_run_schema.py": [("", _SCHEMA2)],
    "engine/policy/angle_policy.hpp": [("", _POLICY)],
    "engine/policy/rbf_field.hpp": [("", _POLICY)],
}
# folder → reason: every file below it may name the built-ins (stale when none does).
ALLOWED_FOLDERS = {
    "analysis/python/hmco/rules/": _RULES,
}


def builtin_names(root):
    base = os.path.join(root, "engine", "scenarios")
    return sorted(d for d in os.listdir(base) if os.path.isdir(os.path.join(base, d)))


def is_home(rel, names):
    """A scenario's own files: its engine folder and its Python module."""
    parts = rel.split("/")
    if parts[:2] == ["engine", "scenarios"] and len(parts) > 3 and parts[2] in names:
        return True
    return rel.startswith("analysis/python/hmco/scenarios/") and os.path.splitext(parts[-1])[0] in names


def product_files(root):
    for top in PRODUCT:
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            dirnames[:] = sorted(d for d in dirnames if d != "__pycache__")
            for f in sorted(filenames):
                if f.endswith(".md"):
                    continue
                yield os.path.relpath(os.path.join(dirpath, f), root).replace(os.sep, "/")


def main(root):
    names = builtin_names(root)
    if len(names) < 2:  # the check would pass vacuously
        print(f"scenario_names: found built-in scenarios {names} under engine/scenarios/, expected at least 2")
        return 1
    pattern = re.compile("|".join(re.escape(n) for n in names), re.IGNORECASE)
    hits, used, homes_naming = [], set(), 0
    for rel in product_files(root):
        try:
            with open(os.path.join(root, rel), encoding="utf-8") as f:
                lines = f.read().splitlines()
        except (UnicodeDecodeError, OSError):
            continue  # binary or unreadable: no source text
        home = is_home(rel, names)
        for number, line in enumerate(lines, 1):
            if not pattern.search(line):
                continue
            if home:
                homes_naming += 1
                continue
            allowed = [a for a in ALLOWED.get(rel, []) if a[0] in line]
            if allowed:
                used.update((rel, a[0]) for a in allowed)
                continue
            folder = next((d for d in ALLOWED_FOLDERS if rel.startswith(d)), None)
            if folder:
                used.add((folder, None))
                continue
            hits.append(f"{rel}:{number}: {line.strip()}")
    if homes_naming == 0:  # the scenarios' own files name themselves: otherwise the pattern is broken
        print("scenario_names: no line of any scenario's own files names it: the search is broken")
        return 1
    stale = [f"{rel}: {text!r} ({why})" for rel, entries in ALLOWED.items() for text, why in entries
             if (rel, text) not in used]
    stale += [f"{d} ({why})" for d, why in ALLOWED_FOLDERS.items() if (d, None) not in used]
    for h in hits:
        print(h)
    if hits:
        print(f"scenario_names: {len(hits)} line(s) outside a scenario's folder (engine/scenarios/<name>/) and "
              f"its Python module (analysis/python/hmco/scenarios/<name>.py) name a built-in scenario "
              f"({', '.join(names)}); move the knowledge into the scenario or reach it through its registration")
    for s in stale:
        print(f"scenario_names: stale allow-list entry, matches no line: {s}")
    return 1 if hits or stale else 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[-1])
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
