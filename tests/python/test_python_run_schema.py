"""hmco/_run_schema.py is generated from the C++ schema (analysis/results/schema.hpp, exported by
hmco._core.run_variables()), not retyped: this test renders it again and compares. After changing a
per-run variable, regenerate with `python3 tests/python/test_python_run_schema.py` (HMCO_CORE set)."""
import importlib.util
import math
import os
import pathlib
import sys

SCHEMA_PY = pathlib.Path(__file__).resolve().parents[2] / "analysis" / "python" / "hmco" / "_run_schema.py"

_HEADER = '''"""The result file's per-run variables, generated from analysis/results/schema.hpp through
hmco._core.run_variables() by tests/python/test_python_run_schema.py (which checks it is current):
do not edit by hand. hmco.io reads files with it and needs no native module."""

NAN = float("nan")
'''


def _fill(value):
    if value is None:
        return "None"
    return "NAN" if isinstance(value, float) and math.isnan(value) else repr(value)


def render(rows, outputs=(), precision=()):
    lines = [_HEADER, "# name: (dims, element kind, element bytes, _FillValue attribute or None)", "RUN_VARIABLES = {"]
    lines += [f"    {r['name']!r}: ({tuple(r['dims'])!r}, {r['kind']!r}, {r['size']}, {_fill(r['fill'])}),"
              for r in rows]
    lines += ["}", "# Present only with their dimension (episode) or feature (an adapting human); NaN when absent.",
              "OPTIONAL_VARIABLES = (" + "".join(f"{r['name']!r}," for r in rows if r["optional"]).replace(",'", ", '") + ")",
              "# HDF5 dataset names that differ from the NetCDF names (NetCDF-4 non-coordinate convention).",
              "H5_NAMES = {" + ", ".join(f"{r['name']!r}: {r['h5_name']!r}" for r in rows
                                         if r["h5_name"] != r["name"]) + "}",
              "# name: (long_name, units; '' = no units attribute)", "ATTRIBUTES = {"]
    lines += [f"    {r['name']!r}: ({r['long_name']!r}, {r['units']!r})," for r in rows]
    lines += ["}", "# The built-in scenarios' declared outputs (engine/scenarios/run_output.hpp) that a schema-2 file",
              "# held under another variable: kind: ((name, schema-2 name, per update, long_name, units), ...).",
              "SCHEMA2_OUTPUTS = {"]
    kinds = list(dict.fromkeys(o["kind"] for o in outputs))
    for k in kinds:
        lines.append(f"    {k!r}: (")
        lines += [f"        ({o['name']!r}, {o['schema2_name']!r}, {o['per_update']!r}, {o['long_name']!r}, {o['units']!r}),"
                  for o in outputs if o["kind"] == k]
        lines.append("    ),")
    lines += ["}", "# The variables over `cell` that a precision study's file adds.",
              "PRECISION_CELL_VARIABLES = (" + ", ".join(repr(n) for n in precision) + ("," if len(precision) == 1 else "") + ")", ""]
    return "\n".join(lines)


def _core_from(path):
    """hmco._core loaded from `path` without importing hmco (whose loader needs the generated file)."""
    spec = importlib.util.spec_from_file_location("hmco._core", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


if __name__ == "__main__":
    core = _core_from(os.environ["HMCO_CORE"])
    SCHEMA_PY.write_text(render(core.run_variables(), core.schema2_outputs(), core.precision_cell_variables()))
    print(f"wrote {SCHEMA_PY}", file=sys.stderr)
    sys.exit(0)

from python_study_files import needs_core  # noqa: E402 (after the generator, which must not import hmco)

import hmco  # noqa: E402
from hmco import io  # noqa: E402


def _rows():
    return hmco.study._core().run_variables()


@needs_core
def test_generated_schema_is_current():
    assert SCHEMA_PY.read_text() == render(_rows(), hmco.study._core().schema2_outputs(),
                                        hmco.study._core().precision_cell_variables()), "regenerate: python3 tests/python/test_python_run_schema.py"


@needs_core
def test_loader_reads_every_exported_variable():
    rows = _rows()
    assert [r["name"] for r in rows] == list(io.RUN_VARIABLES)
    for r in rows:
        dims, kind, size, fill = io.RUN_VARIABLES[r["name"]]
        assert (dims, kind, size) == (tuple(r["dims"]), r["kind"], r["size"]), r["name"]
    assert set(io.OPTIONAL_VARIABLES) == {r["name"] for r in rows if r["optional"]}

