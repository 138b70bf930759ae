"""Reading config sections in the stages' settings classes (light: no jsonschema until an error is raised).

:func:`require` reads one key of a section as a type within a range; :func:`config_error` is the
:class:`bearingrqa.config.ConfigError` of a message, imported only when there is one to raise.
"""

from __future__ import annotations

from typing import Any


def config_error(message: str):
    """A ``ConfigError`` (imported here, on use: jobs that only read settings need no jsonschema)."""
    from bearingrqa.config import ConfigError

    return ConfigError(message)


def require(section: dict[str, Any], key: str, kind: type, low: float | None = None, high: float | None = None,
             prefix: str = "robustness"):
    """``section[key]`` as ``kind``, with a ConfigError-style message naming the dotted key otherwise."""
    name = f"{prefix}.{key}"
    if key not in section:
        raise config_error(f"config section '{prefix}' lacks the key '{key}'")
    value = section[key]
    if kind is int and (isinstance(value, bool) or not float(value).is_integer()):
        raise config_error(f"config key '{name}' = {value!r} must be an integer")
    value = kind(value)
    if (low is not None and value < low) or (high is not None and value > high):
        raise config_error(f"config key '{name}' = {value!r} is out of range: allowed {low} ≤ value ≤ {high}")
    return value
