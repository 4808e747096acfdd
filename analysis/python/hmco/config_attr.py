"""The study config of a loaded result: the root attribute `config_toml` (a TOML string, so the
Dataset and any selection of it save as NetCDF), parsed on demand (ds.hmco.config, hmco.config)."""
from __future__ import annotations

import copy
import functools

from .errors import FormatError


@functools.lru_cache(maxsize=16)
def _parsed(path: str, text: str) -> dict:
    from .checks import parse_config  # toml_limits' bounds first: a saved Dataset is untrusted text too

    return parse_config(path, text)


def config(ds) -> dict:
    """The resolved study config of `ds` (a dict; a fresh copy, free to change); FormatError if `ds`
    has no attribute config_toml or it is not valid TOML."""
    text = ds.attrs.get("config_toml")
    if not isinstance(text, str):
        raise FormatError(f"{ds.attrs.get('path', '?')}: the dataset has no root attribute 'config_toml' "
                          "(the study config); it was not made by hmco.load")
    return copy.deepcopy(_parsed(str(ds.attrs.get("path", "?")), text))
