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


def validate_config(config: dict[str, Any], schema_file: str | Path | None = None) -> None:
    """Raise ConfigError listing every problem of ``config`` (schema first, then cross-key checks)."""
    schema = json.loads(Path(schema_file or schema_path()).read_text())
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
