"""Geometry and characteristic frequencies against the study's Table 6.7 (SPEC §1)."""

import math

import pytest

from bearingrqa.bearing import BearingGeometry, characteristic_frequencies, clearance_class_of

# Table 6.7 as printed in the thesis (Hz per 1 Hz of shaft speed).
TABLE_6_7 = {"FTF": 0.394, "BPFO": 5.116, "BPFI": 7.884, "BSF": 2.160}


def test_table_6_7_to_printed_decimals(config):
    geometry = BearingGeometry.from_config(config["bearing"], catalogue=True)
    freqs = characteristic_frequencies(geometry, 1.0).as_dict()
    for name, printed in TABLE_6_7.items():
        assert round(freqs[name], 3) == printed, name


def test_frequencies_scale_linearly_with_speed(config):
    geometry = BearingGeometry.from_config(config["bearing"])
    one = characteristic_frequencies(geometry, 1.0).as_dict()
    thirty = characteristic_frequencies(geometry, 30.0).as_dict()
    for name in one:
        assert thirty[name] == pytest.approx(30.0 * one[name], rel=1e-12)


def test_bpfo_plus_bpfi_equals_ball_count_and_ftf_relation(config):
    # Kinematic identities: BPFO + BPFI = N f_s and BPFO = N FTF.
    geometry = BearingGeometry.from_config(config["bearing"])
    f = characteristic_frequencies(geometry, 1.0)
    assert f.bpfo + f.bpfi == pytest.approx(13.0)
    assert f.bpfo == pytest.approx(13 * f.ftf)


def test_cage_speed_matches_ftf(config):
    geometry = BearingGeometry.from_config(config["bearing"])
    ftf_hz = characteristic_frequencies(geometry, 30).ftf
    assert geometry.cage_angular_speed(30.0) == pytest.approx(2 * math.pi * ftf_hz)


def test_model_uses_table_7_1_ball_diameter(config):
    assert BearingGeometry.from_config(config["bearing"]).ball_diameter_m == pytest.approx(15.875e-3)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"pitch_diameter_m": 0.07, "ball_diameter_m": 0.08, "contact_angle_rad": 0.2, "balls_per_row": 13},
        {"pitch_diameter_m": 0.07, "ball_diameter_m": 0.01, "contact_angle_rad": 2.0, "balls_per_row": 13},
        {"pitch_diameter_m": 0.07, "ball_diameter_m": 0.01, "contact_angle_rad": 0.2, "balls_per_row": 0},
    ],
)
def test_bad_geometry_raises(kwargs):
    with pytest.raises(ValueError):
        BearingGeometry(**kwargs)


def test_clearance_classes(config):
    classes = config["bearing"]["clearance_classes_um"]
    assert clearance_class_of(30.0, classes) == ["CN"]
    assert clearance_class_of(25.0, classes) == ["C2", "CN"]
    assert clearance_class_of(70.0, classes) == []
