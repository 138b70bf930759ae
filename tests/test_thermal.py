"""Thermistor chain and thermal clearance reduction against the study's Tables 7.3–7.7 (SPEC §5)."""

import numpy as np
import pytest

from bearingrqa.experiment import (
    Thermistor,
    clearance_reduction_tables,
    clearance_reduction_um,
    ring_temperature_difference,
    study_delta_t_at,
)

RICS = [8, 16, 25, 32, 40, 48]
# ΔRIC [µm] rows as printed in Tables 7.3–7.7 (thesis §7.3.2), per speed in Hz.
PRINTED_DELTA_RIC = {
    10: [0.989, 1.212, 1.744, 1.813, 1.148, 0.922],
    20: [1.054, 1.230, 2.017, 2.146, 1.281, 0.770],
    30: [1.322, 1.421, 2.638, 2.773, 1.557, 0.852],
    40: [1.503, 1.708, 2.977, 3.131, 1.801, 0.975],
    50: [1.596, 1.758, 3.312, 3.461, 1.885, 1.273],
}


def test_every_printed_delta_ric(config):
    table = clearance_reduction_tables(config["bearing"]["pitch_diameter_mm"], config["thermal"]["expansion_per_K"])
    assert len(table) == 30
    for speed, row in PRINTED_DELTA_RIC.items():
        for ric, printed in zip(RICS, row, strict=True):
            got = table.query("speed_hz == @speed and ric_um == @ric")["delta_ric_um"].item()
            assert abs(got - printed) <= 0.001 + 1e-12, (speed, ric, got, printed)


def test_reference_point_and_b_equation():
    therm = Thermistor()
    # At T0 the thermistor equals R0 = R2, so the divider gives V_in / 2.
    assert therm.voltage(25.0) == pytest.approx(2.5)
    assert therm.temperature_c(2.5) == pytest.approx(25.0)
    # Independent B-equation evaluation at R1 = 2 R0: 1/T = 1/T0 + ln 2 / B.
    v = 5.0 * 10_000 / (20_000 + 10_000)
    expected = 1.0 / (1.0 / 298.15 + np.log(2.0) / 3455.0) - 273.15
    assert therm.temperature_c(v) == pytest.approx(expected, abs=1e-10)
    # NTC: hotter => lower resistance => higher divider output voltage.
    assert therm.voltage(60.0) > therm.voltage(20.0)


def test_voltage_temperature_round_trip():
    therm = Thermistor()
    temps = np.linspace(-20.0, 120.0, 281)
    np.testing.assert_allclose(therm.temperature_c(therm.voltage(temps)), temps, atol=1e-9)
    volts = np.linspace(0.05, 4.95, 99)
    np.testing.assert_allclose(therm.voltage(therm.temperature_c(volts)), volts, rtol=1e-12)


@pytest.mark.parametrize("bad", [0.0, -1.0, 5.0, 6.0, np.nan])
def test_bad_voltages_raise(bad):
    with pytest.raises(ValueError, match="voltage"):
        Thermistor().temperature_c(np.array([2.0, bad]))


def test_non_positive_thermistor_parameters_raise():
    with pytest.raises(ValueError, match="beta_k"):
        Thermistor(beta_k=0.0)


def test_ring_difference_recovers_delta_t():
    therm = Thermistor()
    t_or = np.full(100, 30.0)
    v_ir, v_or = therm.voltage(t_or + 2.5), therm.voltage(t_or)
    assert ring_temperature_difference(v_ir, v_or, therm) == pytest.approx(2.5, abs=1e-9)


def test_delta_ric_formula_and_interpolation():
    assert clearance_reduction_um(1.0, 71.81, 12e-6) == pytest.approx(0.86172)
    assert study_delta_t_at(30, 25) == pytest.approx(3.061)
    assert study_delta_t_at(35, 25) == pytest.approx((3.061 + 3.455) / 2)
    assert study_delta_t_at(30, 20.5) == pytest.approx((1.649 + 3.061) / 2)
