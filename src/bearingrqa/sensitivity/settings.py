"""What the workflow reads of the sensitivity stage while it lays out its jobs: the clearance bases, the fits'
names, the table stems, and the config section ``sensitivity`` (:class:`SensitivitySettings`). Light on purpose
(no xarray, no scipy), so that parsing the Snakefile stays quick.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

BASES = ("mounted", "operating")


MIN_CLEARANCES = 3


TABLE_STEM = "table7_10_sensitivity_{fit}_{basis}"


COMPARISON_STEM = "table7_10_study_vs_run"


def fit_names(n_clearances: int, middle: int) -> tuple[str, str]:
    """(fit (b), fit (a)) names, headline first: e.g. ``('middle4', 'all6')`` for 6 clearances, middle 4."""
    return f"middle{min(middle, n_clearances)}", f"all{n_clearances}"


def table_stems(fits: Sequence[str]) -> list[str]:
    """File stems (no folder, no suffix) of the sensitivity tables, headline fit first, mounted before operating."""
    return [TABLE_STEM.format(fit=fit, basis=basis) for fit in fits for basis in BASES]


@dataclass(frozen=True)
class SensitivitySettings:
    """Config section ``sensitivity`` plus the normal class's range from ``bearing.clearance_classes_um``."""

    normal_class: str = "CN"
    normal_range_um: tuple[float, float] = (22.0, 39.0)
    middle_fit_clearances: int = 4

    def __post_init__(self):
        low, high = self.normal_range_um
        if not high > low:
            raise ValueError(f"normal clearance range must be [low, high], got {self.normal_range_um}")
        if self.middle_fit_clearances < MIN_CLEARANCES:
            raise ValueError(f"middle_fit_clearances must be ≥ {MIN_CLEARANCES}, got {self.middle_fit_clearances}")

    @classmethod
    def from_sections(cls, sensitivity: dict[str, Any], clearance_classes_um: dict[str, Sequence[float]]):
        name = sensitivity["normal_class"]
        if name not in clearance_classes_um:
            raise ValueError(f"sensitivity.normal_class {name!r} is not one of {sorted(clearance_classes_um)}")
        low, high = clearance_classes_um[name]
        return cls(name, (float(low), float(high)), int(sensitivity["middle_fit_clearances"]))

    @classmethod
    def from_config(cls, config: dict[str, Any]) -> SensitivitySettings:
        """From a whole config (sections ``sensitivity`` and ``bearing``)."""
        return cls.from_sections(config["sensitivity"], config["bearing"]["clearance_classes_um"])
