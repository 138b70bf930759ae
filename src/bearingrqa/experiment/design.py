"""The study's plan of recordings (SPEC §4): bearings × clearances × speeds, their labels and file names.

Kept apart from the rig that generates the recordings, so that the workflow can lay out its jobs without
importing the model and scipy.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class PlannedRecording:
    """One recording of the plan: bearing label, nominal clearance (µm), nominal speed (Hz) and indices."""

    bearing: str
    ric_um: float
    speed_hz: float
    bearing_index: int
    ric_index: int
    speed_index: int

    @property
    def filename(self) -> str:
        return recording_filename(self.bearing, self.ric_um, self.speed_hz)


def bearing_label(index: int) -> str:
    """'B01' for the first bearing."""
    return f"B{index + 1:02d}"


def recording_filename(bearing: str, ric_um: float, speed_hz: float) -> str:
    """File name of one recording, e.g. ``B01_ric08um_30Hz.csv``."""
    return f"{bearing}_ric{ric_um:04.1f}um_{speed_hz:g}Hz.csv".replace(".0um", "um")


def plan(rig_cfg: dict[str, Any]) -> list[PlannedRecording]:
    """The study's plan: every bearing × clearance × speed of the ``rig`` config section."""
    return [
        PlannedRecording(bearing_label(b), float(ric), float(speed), b, i, j)
        for b in range(int(rig_cfg["bearings"]))
        for i, ric in enumerate(rig_cfg["ric_um"])
        for j, speed in enumerate(rig_cfg["speeds_hz"])
    ]
