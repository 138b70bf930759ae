"""Packing recordings into jobs: a *batch* is the set of recordings one validate / prepare / RQA job handles.

A job's fixed cost (a Python process importing numpy, scipy, xarray, netCDF4 and numba, and Snakemake's own
bookkeeping) is seconds, while the analysis of a 12000-sample recording is a fraction of one; so a laptop run
packs a bearing's recordings into one job (``experiment.batch: bearing``), and a cluster run keeps one
recording per job (``recording``) and packs those into SLURM group jobs. The numbers do not depend on it.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

import pandas as pd

BATCH_MODES = ("bearing", "recording")


def batch_ids(recordings: pd.DataFrame, by: str) -> pd.Series:
    """Batch id of every recording (index: recording id such as ``B01_ric08um_30Hz``; column ``bearing``):
    the recording id's bearing part for ``by="bearing"``, the recording id itself for ``"recording"``."""
    if by not in BATCH_MODES:
        raise ValueError(f"experiment.batch = {by!r}: expected one of {', '.join(BATCH_MODES)}")
    ids = pd.Series(recordings.index.astype(str), index=recordings.index)
    if by == "recording":
        return ids
    return ids.str.rsplit("_ric", n=1).str[0]


def batches(recordings: pd.DataFrame, by: str) -> dict[str, list[str]]:
    """``{batch id: [recording ids]}``, batches and their recordings in the table's order."""
    ids = batch_ids(recordings, by)
    return {str(b): [str(r) for r in ids.index[ids == b]] for b in ids.unique()}


def recording_file(directory: str | Path, recording: str) -> Path:
    """The per-recording NetCDF file (windows or RQA) inside a batch's output directory."""
    return Path(directory) / f"{recording}.nc"


def read_summaries(paths: Iterable[str | Path]) -> dict[str, dict]:
    """The validation summaries of every recording in the batch files ``paths``, by recording id."""
    merged: dict[str, dict] = {}
    for path in paths:
        merged.update(json.loads(Path(path).read_text()))
    return merged
