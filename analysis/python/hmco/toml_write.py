"""A study given as a dict, written as the TOML text the config layer reads (tomllib only reads).

Top-level tables become [table] sections, a list of tables [[table]] sections (the agents), deeper
tables inline tables; keys that are not bare ("scenario.twist_deg" in [sweep]) are quoted. Values:
bool, int, float (inf/nan included), str, and lists or tuples of them; anything else is a TypeError
naming the key, so nothing reaches the study silently changed.
"""
import math
import numbers
import re
from collections.abc import Mapping

_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")
_ESCAPES = {'"': '\\"', "\\": "\\\\", "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f", "\r": "\\r"}


def key(k) -> str:
    if not isinstance(k, str):
        raise TypeError(f"study keys must be strings, not {type(k).__name__} ({k!r})")
    return k if _BARE_KEY.fullmatch(k) else string(k)


def string(s: str) -> str:
    # TOML basic string: quote, backslash and control characters (DEL included) escaped.
    out = []
    for c in s:
        if c in _ESCAPES:
            out.append(_ESCAPES[c])
        elif ord(c) < 0x20 or c == "\x7f":
            out.append(f"\\u{ord(c):04x}")
        else:
            out.append(c)
    return '"' + "".join(out) + '"'


def value(v, where: str = "value") -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        x = float(v)
        if math.isnan(x):
            return "nan"
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        return repr(x)
    if isinstance(v, str):
        return string(v)
    if isinstance(v, Mapping):
        return "{" + ", ".join(f"{key(k)} = {value(x, f'{where}.{k}')}" for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(value(x, f"{where}[{i}]") for i, x in enumerate(v)) + "]"
    raise TypeError(f"{where}: a study value must be a bool, number, string, list or table, not {type(v).__name__}")


def _is_table_list(v) -> bool:
    return isinstance(v, (list, tuple)) and len(v) > 0 and all(isinstance(x, Mapping) for x in v)


def dumps(config: Mapping) -> str:
    if not isinstance(config, Mapping):
        raise TypeError(f"a study must be a dict of its tables, not {type(config).__name__}")
    lines = [f"{key(k)} = {value(v, k)}" for k, v in config.items()
             if not isinstance(v, Mapping) and not _is_table_list(v)]
    for k, v in config.items():
        if isinstance(v, Mapping):
            lines += ["", f"[{key(k)}]"] + [f"{key(kk)} = {value(vv, f'{k}.{kk}')}" for kk, vv in v.items()]
        elif _is_table_list(v):
            for i, table in enumerate(v):
                lines += ["", f"[[{key(k)}]]"] + [f"{key(kk)} = {value(vv, f'{k}[{i}].{kk}')}"
                                                  for kk, vv in table.items()]
    return "\n".join(lines).lstrip("\n") + "\n"


def override(k, v) -> str:
    """One `--set key=value`: the key as the CLI takes it (e.g. 'sweep."scenario.twist_deg"'), the value in TOML."""
    if not isinstance(k, str):
        raise TypeError(f"set= keys must be strings, not {type(k).__name__} ({k!r})")
    return f"{k}={value(v, k)}"
