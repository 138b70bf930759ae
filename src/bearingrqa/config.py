"""Configuration loading and validation against workflow/schemas/config.schema.json.

Errors name the dotted key, the offending value and the allowed range, e.g.
``config key 'recurrence.rate' = 1.5 is out of range: allowed 0 < value ≤ 1``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import jsonschema
import yaml


class ConfigError(ValueError):
    """Raised when a configuration value is missing, of the wrong type or out of range."""


def _dotted(path) -> str:
    return ".".join(str(p) for p in path) or "<root>"


def allowed_range(schema: dict[str, Any]) -> str:
    """Human-readable allowed range of a numeric JSON-schema node ('' if it has none)."""
    lo = schema.get("minimum", schema.get("exclusiveMinimum"))
    hi = schema.get("maximum", schema.get("exclusiveMaximum"))
    lo_op = "<" if "exclusiveMinimum" in schema else "≤"
    hi_op = "<" if "exclusiveMaximum" in schema else "≤"
    if lo is not None and hi is not None:
        return f"{lo} {lo_op} value {hi_op} {hi}"
    if lo is not None:
        return f"value {'>' if lo_op == '<' else '≥'} {lo}"
    if hi is not None:
        return f"value {hi_op} {hi}"
    return ""


def _describe(error: jsonschema.ValidationError) -> str:
    key = _dotted(error.absolute_path)
    schema = error.schema if isinstance(error.schema, dict) else {}
    if error.validator in ("minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"):
        return f"config key '{key}' = {error.instance!r} is out of range: allowed {allowed_range(schema)}"
    if error.validator == "type":
        expected = error.validator_value
        rng = allowed_range(schema)
        return (
            f"config key '{key}' = {error.instance!r} has the wrong type: expected {expected}"
            + (f" with {rng}" if rng else "")
        )
    if error.validator == "enum":
        return f"config key '{key}' = {error.instance!r} is not allowed: choose one of {error.validator_value}"
    if error.validator == "required":
        return f"config section '{key}' lacks a required key: {error.message}"
    if error.validator == "additionalProperties":
        return f"config section '{key}' has an unknown key: {error.message}"
    return f"config key '{key}': {error.message}"


def schema_path() -> Path:
    """The config schema shipped with the workflow (repository checkout)."""
    return Path(__file__).resolve().parents[2] / "workflow" / "schemas" / "config.schema.json"


def _cross_checks(config: dict[str, Any]) -> list[str]:
    """Constraints that span several keys (JSON schema cannot express them)."""
    problems = []
    sweep = config["model"]["sweep"]
    if sweep["ric_stop_um"] < sweep["ric_start_um"]:
        problems.append(
            f"config key 'model.sweep.ric_stop_um' = {sweep['ric_stop_um']} must be ≥ "
            f"'model.sweep.ric_start_um' = {sweep['ric_start_um']}"
        )
    ecc = config["model"]["eccentricity"]
    if len(ecc["speeds_hz"]) != len(ecc["values_um"]):
        problems.append(
            "config keys 'model.eccentricity.speeds_hz' and 'model.eccentricity.values_um' must have "
            f"the same length, got {len(ecc['speeds_hz'])} and {len(ecc['values_um'])}"
        )
    bearing = config["bearing"]
    for key in ("ball_diameter_mm", "catalogue_ball_diameter_mm"):
        if bearing[key] >= bearing["pitch_diameter_mm"]:
            problems.append(f"config key 'bearing.{key}' = {bearing[key]} must be below 'bearing.pitch_diameter_mm'")
    classes = bearing["clearance_classes_um"]
    for name, (low, high) in classes.items():
        if high <= low:
            problems.append(f"config key 'bearing.clearance_classes_um.{name}' = {[low, high]} must be [low, high]")
    normal = config["sensitivity"]["normal_class"]
    if normal not in classes:
        problems.append(
            f"config key 'sensitivity.normal_class' = {normal!r} must be one of the classes {sorted(classes)}"
        )
    rig = config["rig"]
    for key in ("inner_count_range", "outer_count_range"):
        low, high = rig[key]
        if high < low:
            problems.append(f"config key 'rig.{key}' = {[low, high]} must be [low, high]")
    pre = config["preprocessing"]
    if pre["lowpass_hz"] >= config["experiment"]["analysis_rate_hz"] / 2:
        problems.append(
            f"config key 'preprocessing.lowpass_hz' = {pre['lowpass_hz']} must be below the Nyquist frequency "
            f"{config['experiment']['analysis_rate_hz'] / 2} Hz of 'experiment.analysis_rate_hz'"
        )
    return problems


_TEXT_TYPES = {"integer": (int,), "number": (int, float), "boolean": (bool,), "null": (type(None),)}


def _from_text(text: str, types: list[str]) -> Any:
    """``text`` as the YAML scalar it spells (as ``--configfile`` would read it) if that is of one of the schema
    ``types``, else ``text`` unchanged."""
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        return text
    for name in types:
        wanted = _TEXT_TYPES.get(name)
        if wanted and isinstance(value, wanted) and (name == "boolean" or not isinstance(value, bool)):
            return value
    return text


def coerce_text_scalars(config: Any, schema: dict[str, Any]) -> Any:
    """Convert, in place, text where the schema wants a number, an integer, a boolean or null, and put every
    section's keys in the schema's order.

    Snakemake parses nested ``--config key='{"rate": 0.06}'`` values with YAML's BaseLoader, so every scalar
    inside arrives as text; ``--configfile`` gives the same value typed. Text that does not spell a value of
    the wanted type (``rate: fast``) is left as it is, for validation to refuse with the key's name."""
    if isinstance(config, dict):
        props = schema.get("properties", {})
        extra = schema.get("additionalProperties")
        for key, value in config.items():
            sub = props.get(key, extra if isinstance(extra, dict) else None)
            if sub is not None:
                config[key] = coerce_text_scalars(value, sub)
        # keys in the schema's order: an override (`--config rqa='{"v_min": 2, "l_min": 2}'`) merged in another
        # order must not read as a changed rule parameter (Snakemake compares params as written)
        rank = {key: i for i, key in enumerate(props)}
        ordered = sorted(config.items(), key=lambda item: rank.get(item[0], len(rank)))
        config.clear()
        config.update(ordered)
        return config
    if isinstance(config, list):
        items = schema.get("items")
        if isinstance(items, dict):
            config[:] = [coerce_text_scalars(v, items) for v in config]
        elif isinstance(items, list):  # tuple-like arrays
            config[:] = [coerce_text_scalars(v, s) for v, s in zip(config, items, strict=False)] + config[len(items):]
        return config
    if isinstance(config, str):
        types = schema.get("type", [])
        types = [types] if isinstance(types, str) else list(types)
        if "string" not in types and any(t in _TEXT_TYPES for t in types):
            return _from_text(config, types)
    return config


def validate_config(config: dict[str, Any], schema_file: str | Path | None = None) -> None:
    """Raise ConfigError listing every problem of ``config`` (schema first, then cross-key checks).

    Text that the schema wants as a number, integer, boolean or null (nested ``--config`` values) is converted
    in place first (:func:`coerce_text_scalars`)."""
    schema = json.loads(Path(schema_file or schema_path()).read_text())
    coerce_text_scalars(config, schema)
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(config), key=lambda e: list(map(str, e.absolute_path)))
    problems = [_describe(e) for e in errors]
    if not problems:
        problems = _cross_checks(config)
    if problems:
        raise ConfigError("invalid configuration:\n  " + "\n  ".join(problems))


def load_config(path: str | Path, schema_file: str | Path | None = None) -> dict[str, Any]:
    """Read a YAML config and validate it."""
    with open(path) as fh:
        config = yaml.safe_load(fh)
    if not isinstance(config, dict):
        raise ConfigError(f"{path}: the config must be a YAML mapping")
    validate_config(config, schema_file)
    return config


def export_library_path() -> None:
    """Prepend this library's source folder to PYTHONPATH so jobs run under ``--sdm conda`` import the same
    bearingrqa as the Snakefile (the conda env pins the dependencies, not the library itself)."""
    import os

    src = str(Path(__file__).resolve().parents[1])
    parts = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    if src not in parts:
        os.environ["PYTHONPATH"] = os.pathsep.join([src, *parts])
