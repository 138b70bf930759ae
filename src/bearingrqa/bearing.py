"""Geometry and characteristic frequencies of the double-row self-aligning ball bearing [SPEC §1]."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class BearingGeometry:
    """Bearing geometry in SI units (m, rad)."""

    pitch_diameter_m: float
    ball_diameter_m: float
    contact_angle_rad: float
    balls_per_row: int

    def __post_init__(self) -> None:
        if not 0 < self.ball_diameter_m < self.pitch_diameter_m:
            raise ValueError(
                f"ball diameter {self.ball_diameter_m} m must be positive and below the pitch diameter "
                f"{self.pitch_diameter_m} m"
            )
        if not 0 <= self.contact_angle_rad < math.pi / 2:
            raise ValueError(f"contact angle {self.contact_angle_rad} rad must lie in [0, π/2)")
        if self.balls_per_row < 1:
            raise ValueError(f"balls_per_row must be >= 1, got {self.balls_per_row}")

    @classmethod
    def from_config(cls, bearing_cfg: dict[str, Any], *, catalogue: bool = False) -> BearingGeometry:
        """Build from the ``bearing`` config section (mm, degrees).

        ``catalogue=True`` uses the Table 6.6 ball diameter (15.870 mm) from which the study computed
        Table 6.7; the default is the model's 15.875 mm [Table 7.1].
        """
        key = "catalogue_ball_diameter_mm" if catalogue else "ball_diameter_mm"
        return cls(
            pitch_diameter_m=bearing_cfg["pitch_diameter_mm"] * 1e-3,
            ball_diameter_m=bearing_cfg[key] * 1e-3,
            contact_angle_rad=math.radians(bearing_cfg["contact_angle_deg"]),
            balls_per_row=int(bearing_cfg["balls_per_row"]),
        )

    @property
    def diameter_ratio(self) -> float:
        """r = D cos α / d_m (dimensionless)."""
        return self.ball_diameter_m * math.cos(self.contact_angle_rad) / self.pitch_diameter_m

    def cage_angular_speed(self, shaft_speed_hz: float) -> float:
        """Cage (ball-set) angular speed in rad/s (:func:`cage_angular_speed`)."""
        return cage_angular_speed(shaft_speed_hz, self.diameter_ratio)


def cage_angular_speed(shaft_speed_hz: float, diameter_ratio: float) -> float:
    """ω_c = ω_s/2 (1 − r) in rad/s with r = D cos α / d_m, outer ring fixed [Eqs 5.1–5.3]."""
    return math.pi * shaft_speed_hz * (1.0 - diameter_ratio)


@dataclass(frozen=True)
class CharacteristicFrequencies:
    """Characteristic defect frequencies in Hz [Eqs 4.1–4.4]."""

    ftf: float
    bpfo: float
    bpfi: float
    bsf: float

    def as_dict(self) -> dict[str, float]:
        return {"FTF": self.ftf, "BPFO": self.bpfo, "BPFI": self.bpfi, "BSF": self.bsf}


def characteristic_frequencies(geometry: BearingGeometry, shaft_speed_hz: float = 1.0) -> CharacteristicFrequencies:
    """FTF, BPFO, BPFI and BSF in Hz at ``shaft_speed_hz`` (N = balls per row, stationary outer ring)."""
    if shaft_speed_hz < 0:
        raise ValueError(f"shaft speed must be non-negative, got {shaft_speed_hz} Hz")
    r = geometry.diameter_ratio
    n = geometry.balls_per_row
    f = shaft_speed_hz
    return CharacteristicFrequencies(
        ftf=0.5 * (1.0 - r) * f,
        bpfo=0.5 * n * (1.0 - r) * f,
        bpfi=0.5 * n * (1.0 + r) * f,
        bsf=geometry.pitch_diameter_m / (2.0 * geometry.ball_diameter_m) * (1.0 - r * r) * f,
    )


def clearance_class_of(ric_um: float, classes_um: dict[str, list[float]]) -> list[str]:
    """Names of the clearance classes [Table 6.8] whose [low, high] µm range contains ``ric_um``."""
    return [name for name, (low, high) in classes_um.items() if low <= ric_um <= high]
