"""The result file's layout as numbers and names (analysis/results/schema.hpp, FORMAT.md): what the
checks (hmco.checks), the Dataset (hmco.dataset) and the C++ readers agree on."""
from . import _run_schema

SCHEMA_VERSION = 3
OLDEST_SCHEMA_VERSION = 2       # still read (analysis/results/schema.hpp kOldestSchemaVersion)
OUTPUT_ROLE = "scenario output"  # attribute hmco_role of a scenario output
MAX_OUTPUTS = 64                 # analysis/results/schema.hpp kMaxOutputs
SCHEMA2_OUTPUTS = _run_schema.SCHEMA2_OUTPUTS
# Schema 2's fixed variables: the adapting human's existed only with one, the others in every file.
SCHEMA2_HUMAN = ("human_kp", "human_kp_final")
SCHEMA2_EVERY_FILE = tuple(dict.fromkeys(s2 for outs in SCHEMA2_OUTPUTS.values() for (_, s2, _, _, _) in outs
                                         if s2 not in SCHEMA2_HUMAN))

DIMENSIONS = ("run", "update", "param", "cell", "agent", "episode")  # episode is optional
# Per-run variables (dimensions, element kind and size, _FillValue attribute or None), the optional ones
# (episode_return with its dimension) and the HDF5 names: generated from analysis/results/schema.hpp.
RUN_VARIABLES = _run_schema.RUN_VARIABLES
OPTIONAL_VARIABLES = _run_schema.OPTIONAL_VARIABLES
STRING_VARIABLES = {"param_name": ("param",), "param_units": ("param",), "agent_name": ("agent",)}
DESIGN_POINT = "design_point"  # int32 (cell) with a [design] (FORMAT.md §4.3); a reserved name
# Over `cell` in a precision study's file (FORMAT.md §4.4; schema.hpp kPrecisionCellVariables); reserved.
PRECISION_CELL_VARIABLES = _run_schema.PRECISION_CELL_VARIABLES
# Variables with a leading `run` dimension that every file has (episode_return is optional).
REQUIRED_VARIABLES = tuple(n for n in RUN_VARIABLES if n not in OPTIONAL_VARIABLES) + tuple(STRING_VARIABLES)
H5_NAMES = _run_schema.H5_NAMES
RUN_ATTRIBUTES = _run_schema.ATTRIBUTES  # name: (long_name, units; '' = no units attribute)
# Names a sweep axis or a scenario output may not take (the Dataset's own).
RESERVED_NAMES = frozenset({*DIMENSIONS, *RUN_VARIABLES, *STRING_VARIABLES, *H5_NAMES.values(), "status_label",
                            *PRECISION_CELL_VARIABLES})
# Attributes by which xarray would change the values it reads; the schema has none of them.
DECODING_ATTRIBUTES = ("scale_factor", "add_offset", "missing_value", "_Unsigned")
STATUS_LABELS_DEFAULT = {-1: "pending", 0: "converged", 1: "max_updates", 2: "budget", 3: "diverged"}
STATUS_CODES = tuple(STATUS_LABELS_DEFAULT)
# HDF5 filters hmco writes (deflate, shuffle, Fletcher-32); a dataset behind any other is refused.
WRITTEN_FILTERS = {1: "deflate", 2: "shuffle", 3: "Fletcher-32"}


def human_outputs(kind: str, schema: int) -> list[str]:
    """The variables of built-in `kind` that hold its adapting human: the outputs it declares in their
    place (schema 3), or schema 2's human_kp, human_kp_final."""
    return [name if schema >= 3 else s2 for (name, s2, _, _, _) in SCHEMA2_OUTPUTS.get(kind, ())
            if s2 in SCHEMA2_HUMAN]
