"""Config validation: out-of-range values stop the run naming the key and the allowed range."""

import copy

import pytest
import yaml
from snakemake_runs import snakemake

from bearingrqa.config import ConfigError, load_config, validate_config


def test_default_config_is_valid(repo):
    load_config(repo / "config" / "config.yaml")


@pytest.mark.parametrize(
    ("section", "key", "value", "expected"),
    [
        ("recurrence", "rate", 1.5, ["recurrence.rate", "0 < value ≤ 1"]),
        ("recurrence", "rate", 0.0, ["recurrence.rate", "0 < value ≤ 1"]),
        ("recurrence", "norm", "manhattan", ["recurrence.norm", "'max'", "'euclidean'"]),
        ("rig", "mounted_ric_sd_um", -1.0, ["rig.mounted_ric_sd_um", "value ≥ 0"]),
        ("preprocessing", "window_samples", 3000.5, ["preprocessing.window_samples", "integer"]),
        ("embedding", "mode", "guess", ["embedding.mode", "'auto'"]),
    ],
)
def test_out_of_range_values_name_key_and_range(config, section, key, value, expected):
    config[section][key] = value
    with pytest.raises(ConfigError) as err:
        validate_config(config)
    for text in expected:
        assert text in str(err.value)


def test_negative_clearance_and_string_speed(config):
    config["model"]["sweep"]["ric_start_um"] = -0.5
    config["rig"]["speeds_hz"] = [10, "twenty", 30]
    with pytest.raises(ConfigError) as err:
        validate_config(config)
    message = str(err.value)
    assert "model.sweep.ric_start_um" in message and "0 < value ≤ 500" in message
    assert "rig.speeds_hz.1" in message and "'twenty'" in message and "number" in message


def test_unknown_and_missing_keys(config):
    bad = copy.deepcopy(config)
    bad["recurrence"]["rte"] = 0.05
    with pytest.raises(ConfigError, match="rte"):
        validate_config(bad)
    del config["thermal"]["beta_K"]
    with pytest.raises(ConfigError, match="beta_K"):
        validate_config(config)


def test_cross_key_checks(config):
    config["model"]["eccentricity"]["values_um"] = [0.35, 0.8]
    with pytest.raises(ConfigError, match="same length"):
        validate_config(config)


def test_lowpass_above_nyquist(config):
    config["preprocessing"]["lowpass_hz"] = 900.0
    with pytest.raises(ConfigError, match="Nyquist"):
        validate_config(config)


def test_snakemake_stops_before_any_job(repo, tmp_path):
    """The Snakefile validates at start-up: a bad value aborts the dry run with the key in the message."""
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump({"recurrence": {"rate": 1.5}}))
    proc = snakemake(["tables", "-n", "-j1", "--configfile", str(bad)], repo, timeout=120)
    assert proc.returncode != 0
    out = proc.stdout + proc.stderr
    assert "recurrence.rate" in out and "0 < value ≤ 1" in out
    assert "Job stats" not in out


def test_text_from_nested_config_overrides_is_typed_as_the_schema_wants(config):
    """Nested `--config` values arrive as text (YAML BaseLoader); they become what --configfile would give."""
    typed = copy.deepcopy(config)
    typed["recurrence"]["rate"], typed["rqa"]["l_min"], typed["preprocessing"]["zscore"] = 0.06, 3, False
    typed["rig"]["ric_um"] = [8.0, 16, 25.5]
    text = copy.deepcopy(config)
    text["recurrence"]["rate"], text["rqa"]["l_min"], text["preprocessing"]["zscore"] = "0.06", "3", "false"
    text["rig"]["ric_um"] = ["8.0", "16", "25.5"]
    validate_config(text)
    validate_config(typed)
    assert text == typed
    assert text["experiment"]["manifest"] is None and text["recurrence"]["norm"] == "max"  # strings stay strings


@pytest.mark.parametrize(("section", "key", "value"), [("recurrence", "rate", "fast"), ("rqa", "l_min", "2.5"),
                                                        ("preprocessing", "zscore", "maybe")])
def test_text_that_is_not_of_the_wanted_type_is_refused_with_its_key(config, section, key, value):
    config[section][key] = value
    with pytest.raises(ConfigError, match=f"'{section}.{key}' = '{value}' has the wrong type"):
        validate_config(config)
