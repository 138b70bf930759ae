"""Thermistor chain and thermal reduction of the operating clearance [SPEC §5, thesis §6.4].

Divider: V_out = V_in R2 / (R1 + R2) with the NTC thermistor R1, so R1 = R2 (V_in/V_out − 1).
B-parameter equation: 1/T = 1/T0 + ln(R1/R0)/B. Clearance reduction ΔRIC = α ΔT d_m.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib.resources import files
from typing import Any

import numpy as np
import pandas as pd

KELVIN_OFFSET = 273.15


@dataclass(frozen=True)
class Thermistor:
    """NTC thermistor in a voltage divider (Ω, V, K)."""

    supply_voltage_v: float = 5.0
    divider_resistance_ohm: float = 10_000.0
    r0_ohm: float = 10_000.0
    t0_k: float = 298.15
    beta_k: float = 3455.0

    def __post_init__(self) -> None:
        for name in ("supply_voltage_v", "divider_resistance_ohm", "r0_ohm", "t0_k", "beta_k"):
            if not getattr(self, name) > 0:
                raise ValueError(f"Thermistor.{name} must be positive, got {getattr(self, name)}")

    @classmethod
    def from_config(cls, thermal_cfg: dict[str, Any]) -> Thermistor:
        """Build from the ``thermal`` config section."""
        return cls(
            supply_voltage_v=thermal_cfg["supply_voltage_V"],
            divider_resistance_ohm=thermal_cfg["divider_resistance_ohm"],
            r0_ohm=thermal_cfg["r0_ohm"],
            t0_k=thermal_cfg["t0_K"],
            beta_k=thermal_cfg["beta_K"],
        )

    def resistance(self, v_out: np.ndarray | float) -> np.ndarray:
        """Thermistor resistance R1 in Ω from the divider output voltage in V (0 < V_out < V_in)."""
        v = np.asarray(v_out, dtype=float)
        if not np.all(np.isfinite(v)):
            raise ValueError("divider voltage contains NaN or inf")
        if np.any(v <= 0):
            raise ValueError(f"divider voltage must be positive, got min {v.min():.6g} V")
        if np.any(v >= self.supply_voltage_v):
            raise ValueError(
                f"divider voltage must be below the supply V_in = {self.supply_voltage_v} V, got max {v.max():.6g} V"
            )
        return self.divider_resistance_ohm * (self.supply_voltage_v / v - 1.0)

    def temperature_k(self, v_out: np.ndarray | float) -> np.ndarray:
        """Temperature in K from the divider voltage in V (B-parameter equation)."""
        r1 = self.resistance(v_out)
        return 1.0 / (1.0 / self.t0_k + np.log(r1 / self.r0_ohm) / self.beta_k)

    def temperature_c(self, v_out: np.ndarray | float) -> np.ndarray:
        """Temperature in °C from the divider voltage in V."""
        return self.temperature_k(v_out) - KELVIN_OFFSET

    def voltage(self, temperature_c: np.ndarray | float) -> np.ndarray:
        """Divider output voltage in V for a thermistor at ``temperature_c`` °C (inverse of temperature_c)."""
        t_k = np.asarray(temperature_c, dtype=float) + KELVIN_OFFSET
        if np.any(t_k <= 0) or not np.all(np.isfinite(t_k)):
            raise ValueError("temperature must be finite and above absolute zero")
        r1 = self.r0_ohm * np.exp(self.beta_k * (1.0 / t_k - 1.0 / self.t0_k))
        return self.supply_voltage_v * self.divider_resistance_ohm / (r1 + self.divider_resistance_ohm)


def clearance_reduction_um(
    delta_t_c: np.ndarray | float, pitch_diameter_mm: float, expansion_per_k: float
) -> np.ndarray:
    """Operating-clearance reduction ΔRIC = α ΔT d_m in µm (ΔT in °C, d_m in mm, α in 1/K)."""
    if pitch_diameter_mm <= 0 or expansion_per_k <= 0:
        raise ValueError("pitch diameter and expansion coefficient must be positive")
    return expansion_per_k * np.asarray(delta_t_c, dtype=float) * pitch_diameter_mm * 1e3


@dataclass
class RingTemperatureMeans:
    """Mean inner- and outer-ring temperatures (°C) of a recording streamed in chunks of divider voltages
    (V); ΔT = mean(T_ir − T_or) = their difference."""

    thermistor: Thermistor
    sum_inner_c: float = 0.0
    sum_outer_c: float = 0.0
    count: int = 0

    def add(self, v_ir: np.ndarray, v_or: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Take one chunk; returns its (inner, outer) temperatures in °C."""
        inner, outer = self.thermistor.temperature_c(v_ir), self.thermistor.temperature_c(v_or)
        self.sum_inner_c += float(np.sum(inner))
        self.sum_outer_c += float(np.sum(outer))
        self.count += inner.size
        return inner, outer

    @property
    def inner_c(self) -> float:
        return self.sum_inner_c / self.count if self.count else float("nan")

    @property
    def outer_c(self) -> float:
        return self.sum_outer_c / self.count if self.count else float("nan")

    @property
    def delta_t_c(self) -> float:
        return self.inner_c - self.outer_c


def ring_temperature_difference(
    v_ir: np.ndarray, v_or: np.ndarray, thermistor: Thermistor
) -> float:
    """ΔT = mean(T_ir − T_or) in °C over a recording held in memory, from the two divider voltages in V (the
    whole-series reference for the streamed :class:`RingTemperatureMeans`)."""
    return float(np.mean(thermistor.temperature_c(v_ir) - thermistor.temperature_c(v_or)))


def study_delta_t() -> pd.DataFrame:
    """The study's printed ring temperature differences (Tables 7.3–7.7): speed_hz, ric_um, delta_t_c."""
    with files("bearingrqa.data").joinpath("study_delta_t.csv").open() as fh:
        return pd.read_csv(fh, comment="#")


def study_delta_t_at(speed_hz: float, ric_um: float) -> float:
    """Study's ΔT in °C at any speed and clearance, bilinearly interpolated in Tables 7.3–7.7 (clamped)."""
    table = study_delta_t().pivot(index="speed_hz", columns="ric_um", values="delta_t_c")
    speeds = table.index.to_numpy(float)
    rics = table.columns.to_numpy(float)
    per_speed = np.array([np.interp(ric_um, rics, row) for row in table.to_numpy()])
    return float(np.interp(speed_hz, speeds, per_speed))


def clearance_reduction_tables(pitch_diameter_mm: float, expansion_per_k: float) -> pd.DataFrame:
    """Tables 7.3–7.7 from the printed ΔT: long table speed_hz, ric_um, delta_t_c, delta_ric_um."""
    table = study_delta_t()
    table["delta_ric_um"] = clearance_reduction_um(table["delta_t_c"], pitch_diameter_mm, expansion_per_k)
    return table


def operating_clearance(
    mounted_ric_um: float,
    delta_t_c: float | None,
    thermal_cfg: dict[str, Any],
    pitch_diameter_mm: float,
) -> dict[str, float | str]:
    """ΔT (°C), ΔRIC (µm) and operating clearance = mounted − ΔRIC (µm) of one recording, from its mean
    ring temperature difference ``delta_t_c`` (:class:`RingTemperatureMeans`).

    Without temperatures (``delta_t_c`` None) the operating clearance is the mounted one, and
    ``thermal_basis`` says so.
    """
    if delta_t_c is None:
        return {
            "delta_t_c": float("nan"),
            "delta_ric_um": 0.0,
            "operating_ric_um": float(mounted_ric_um),
            "thermal_basis": "no temperatures recorded: operating clearance = mounted clearance",
        }
    delta_t = float(delta_t_c)
    delta_ric = float(clearance_reduction_um(delta_t, pitch_diameter_mm, thermal_cfg["expansion_per_K"]))
    return {
        "delta_t_c": delta_t,
        "delta_ric_um": delta_ric,
        "operating_ric_um": float(mounted_ric_um) - delta_ric,
        "thermal_basis": "thermistors: operating clearance = mounted - alpha dT d_m",
    }
