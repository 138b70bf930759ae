"""The figure catalogue: which figures exist under which file stems, and which recordings they show. The
workflow reads it while it lays out its jobs, so it is light on purpose: it imports neither matplotlib nor xarray.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

#: The study's figures: number → quantifier, all for Bearing 1 at 10 Hz (thesis §7.4.3).
STUDY_FIGURES = {"7.39": "L", "7.40": "ENTR", "7.41": "LAM", "7.42": "TT", "7.43": "RPDE"}


def nearest(values: Sequence[float], targets: Sequence[float]) -> list[float]:
    """For each target the nearest value (duplicates removed, order of the targets kept)."""
    vals = np.asarray(sorted(float(v) for v in values))
    out: list[float] = []
    for t in targets:
        v = float(vals[np.argmin(np.abs(vals - float(t)))])
        if v not in out:
            out.append(v)
    return out


@dataclass(frozen=True)
class FigureCases:
    """The recordings the experiment figures show (ids of the recordings table)."""

    bearing: str
    speed_hz: float
    series: list[str]  # Figs 7.33–7.35 and 7.36–7.38, clearance order of the study (8, 25, 48 µm)
    table_4_1: str  # Table 4.1
    bearing_recordings: list[str]  # Fig 7.16: every recording of the bearing


def figure_cases(recordings: pd.DataFrame, speed_hz: float = 10.0,
                 ric_um: Sequence[float] = (8.0, 25.0, 48.0), table_ric_um: float = 25.0) -> FigureCases:
    """The study's cases on the recordings a run has (index: recording id; columns bearing, ric_um, speed_hz):
    the first bearing ('Bearing 1'), the speed nearest ``speed_hz`` (600 rpm), the clearances nearest
    ``ric_um`` (duplicates dropped); Table 4.1 from the recording nearest ``table_ric_um`` at that speed."""
    first = sorted(recordings["bearing"].unique())[0]
    rows = recordings[recordings["bearing"] == first]
    speed = nearest(rows["speed_hz"], [speed_hz])[0]
    at_speed = rows[rows["speed_hz"].astype(float) == speed]

    def rec_at(ric: float) -> str:
        return str(at_speed.index[at_speed["ric_um"].astype(float) == ric][0])

    series = [rec_at(r) for r in nearest(at_speed["ric_um"], ric_um)]
    return FigureCases(str(first), speed, series, rec_at(nearest(at_speed["ric_um"], [table_ric_um])[0]),
                       [str(r) for r in rows.index])
