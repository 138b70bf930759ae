"""Parameters of the 2-DOF bearing model (SPEC §2), built from the config; SI units inside.

``ModelParams`` is a frozen dataclass so a parameter set can be hashed, logged and varied with
``dataclasses.replace`` (the virtual rig perturbs waviness, damping and speed per recording).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from bearingrqa.bearing import cage_angular_speed

UM = 1e-6  # metres per micrometre
MM = 1e-3  # metres per millimetre

DAMPING_ASSUMPTION = (
    "ASSUMPTION: the study gives no damping numbers (SPEC §2, thesis §7.1 Fig 7.1). "
    "c_x = c_y = c0 (1 - k_ric RIC/ric_ref) (1 + k_f (f_s - f_ref)/f_span), linear in RIC, "
    "speed dependent, larger for small clearance; c0, k_ric, k_f, ric_ref, f_ref, f_span from config."
)
#: Readings of the raceway waviness (``model.waviness.angle``). ``contact`` (SPEC §2, the default): at each ball's
#: contact angle ψ_j(t), outer w_o = U_o sin(N_o ψ_j), inner w_i = U_i sin(N_i (ψ_j − ω_s t)). ``printed``: Eqs
#: 5.7–5.8 as printed, at the fixed ψ₀ = 2πj/n of Eq 5.2 (each ball's angle at t = 0), so each ball carries a
#: constant offset that travels with the cage (issue 29: one of the model family's structural readings).
WAVINESS_ANGLES = ("contact", "printed")


def damping_coefficient(damping_cfg: dict[str, Any], ric_um: float, speed_hz: float) -> float:
    """Viscous damping c(RIC, f_s) in N·s/m — the documented ASSUMPTION of SPEC §2."""
    d = damping_cfg
    c = (float(d["c0_Ns_per_m"])
         * (1.0 - float(d["k_ric"]) * ric_um / float(d["ric_ref_um"]))
         * (1.0 + float(d["k_f"]) * (speed_hz - float(d["speed_ref_hz"])) / float(d["speed_span_hz"])))
    if c < 0.0:
        raise ValueError(f"damping law gives a negative coefficient {c} N·s/m at RIC={ric_um} µm, {speed_hz} Hz")
    return c


def eccentricity_m(ecc_cfg: dict[str, Any], speed_hz: float) -> float:
    """Rotating unbalance e (m): linear interpolation in the config table (held constant beyond its ends)."""
    speeds = np.asarray(ecc_cfg["speeds_hz"], dtype=float)
    values = np.asarray(ecc_cfg["values_um"], dtype=float)
    order = np.argsort(speeds)
    return float(np.interp(speed_hz, speeds[order], values[order])) * UM


def waviness_angle(waviness_cfg: dict[str, Any]) -> str:
    """The waviness reading of ``model.waviness.angle`` (default ``contact``), checked against
    :data:`WAVINESS_ANGLES`."""
    angle = str(waviness_cfg.get("angle", "contact"))
    if angle not in WAVINESS_ANGLES:
        raise ValueError(f"model.waviness.angle: {angle!r}; one of {', '.join(WAVINESS_ANGLES)}")
    return angle


@dataclass(frozen=True)
class ModelParams:
    """Every number the integrator needs, in SI units (m, kg, s, N, rad)."""

    ric_m: float                  # radial internal clearance (row 1); row 2 = row2_ratio * ric_m
    speed_hz: float               # shaft speed f_s
    mass_kg: float
    stiffness: float              # K, N/m^gamma
    gamma: float                  # contact exponent
    row2_ratio: float
    n_balls: int
    contact_angle_rad: float
    ball_diameter_m: float
    pitch_diameter_m: float
    force_x_N: float
    force_y_N: float
    damping_x: float              # N·s/m
    damping_y: float
    eccentricity_m: float
    inner_amplitude_m: float
    inner_count: int
    inner_phase_rad: float
    outer_amplitude_m: float
    outer_count: int
    outer_phase_rad: float
    waviness_angle: str = "contact"  # WAVINESS_ANGLES

    @classmethod
    def from_config(cls, model_cfg: dict[str, Any], bearing_cfg: dict[str, Any], ric_um: float,
                    speed_hz: float) -> ModelParams:
        """Parameters for one clearance (µm) and shaft speed (Hz) from the ``model`` and ``bearing`` sections."""
        w = model_cfg["waviness"]
        c = damping_coefficient(model_cfg["damping"], ric_um, speed_hz)
        return cls(
            ric_m=float(ric_um) * UM,
            speed_hz=float(speed_hz),
            mass_kg=float(model_cfg["mass_kg"]),
            stiffness=float(model_cfg["load_deflection_factor"]),
            gamma=float(model_cfg["contact_exponent"]),
            row2_ratio=float(model_cfg["row2_clearance_ratio"]),
            n_balls=2 * int(bearing_cfg["balls_per_row"]),
            contact_angle_rad=math.radians(float(bearing_cfg["contact_angle_deg"])),
            ball_diameter_m=float(bearing_cfg["ball_diameter_mm"]) * MM,
            pitch_diameter_m=float(bearing_cfg["pitch_diameter_mm"]) * MM,
            force_x_N=float(model_cfg["force_x_N"]),
            force_y_N=float(model_cfg["force_y_N"]),
            damping_x=c,
            damping_y=c,
            eccentricity_m=eccentricity_m(model_cfg["eccentricity"], speed_hz),
            inner_amplitude_m=float(w["inner_amplitude_um"]) * UM,
            inner_count=int(w["inner_count"]),
            inner_phase_rad=float(w["inner_phase_rad"]),
            outer_amplitude_m=float(w["outer_amplitude_um"]) * UM,
            outer_count=int(w["outer_count"]),
            outer_phase_rad=float(w["outer_phase_rad"]),
            waviness_angle=waviness_angle(w),
        )

    def replace(self, **changes: Any) -> ModelParams:
        """A copy with some fields changed (``dataclasses.replace``)."""
        return dataclasses.replace(self, **changes)

    @property
    def omega_s(self) -> float:
        """Shaft angular speed, rad/s."""
        return 2.0 * math.pi * self.speed_hz

    @property
    def omega_c(self) -> float:
        """Cage angular speed, rad/s [Eq 5.3]."""
        ratio = self.ball_diameter_m * math.cos(self.contact_angle_rad) / self.pitch_diameter_m
        return cage_angular_speed(self.speed_hz, ratio)

    def clearances_m(self) -> np.ndarray:
        """Clearance of each ball: even j row 1 (RIC), odd j row 2 (ratio · RIC)."""
        c = np.full(self.n_balls, self.ric_m)
        c[1::2] *= self.row2_ratio
        return c

    def attrs(self) -> dict[str, float | int | str]:
        """Flat NetCDF attributes (prefixed ``model_``), with the damping assumption note."""
        out: dict[str, float | int | str] = {f"model_{k}": v for k, v in dataclasses.asdict(self).items()
                                             if k not in ("ric_m", "damping_x", "damping_y")}
        out["model_omega_c_rad_s"] = self.omega_c
        out["damping_note"] = DAMPING_ASSUMPTION
        return out


def ric_values_um(sweep_cfg: dict[str, Any]) -> np.ndarray:
    """RIC grid (µm) from start/stop/step, stop included, rounded to 1e-9 µm against float drift."""
    start, stop, step = (float(sweep_cfg[k]) for k in ("ric_start_um", "ric_stop_um", "ric_step_um"))
    n = int(math.floor((stop - start) / step + 1e-9)) + 1
    return np.round(start + step * np.arange(n), 9)
