"""The manifest [SPEC §4, §16]: the table of recordings (bearing, clearance, speed, file), read and checked, its
reader columns typed, its label columns of numbers as floats; and one recording's row of it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from bearingrqa.experiment.schema import (
    MANIFEST_NUMERIC,
    MANIFEST_REQUIRED,
    RecordingError,
    label_columns,
    missing_columns_message,
    numeric_column,
    read_text_csv,
    recording_format,
)


def _empty(frame: pd.DataFrame, column: str) -> np.ndarray:
    """Rows whose cell of ``column`` is missing or blank (all rows if the column is absent)."""
    if column not in frame.columns:
        return np.ones(len(frame), dtype=bool)
    return frame[column].isna().to_numpy() | (frame[column].str.strip() == "").to_numpy()


def _check_reader_columns(frame: pd.DataFrame, path: Path, default_fs_hz: float) -> None:
    """The optional reader columns of a manifest (SPEC §16), checked and typed in place: ``format`` resolved
    for every row (in place where the column is given), ``fs_hz`` filled with ``default_fs_hz`` for CSV rows
    that give no rate (the schema's default), numbers parsed (``fs_hz``, ``scale``, ``start_s``, ``duration_s``)."""
    declared = frame["format"] if "format" in frame.columns else pd.Series([None] * len(frame))
    formats = []
    for row, (file, cell) in enumerate(zip(frame["path"], declared, strict=True)):
        cell = None if pd.isna(cell) or not str(cell).strip() else str(cell)
        try:
            formats.append(recording_format(file, cell))
        except RecordingError as err:
            raise RecordingError(path, f"{file}: {str(err).split(': ', 1)[1]}", "format" if cell else "path",
                                 row + 2) from None
    if "format" in frame.columns:  # resolved; not added where absent (the extension chooses)
        frame["format"] = formats
    is_csv = np.array([f == "csv" for f in formats])
    for column in ("key", "fs_key"):
        if column in frame.columns:
            frame[column] = [None if e else str(v).strip() for v, e in zip(frame[column], _empty(frame, column),
                                                                           strict=True)]
    no_rate = _empty(frame, "fs_hz") & _empty(frame, "fs_key")
    if "fs_hz" not in frame.columns:
        frame["fs_hz"] = None
    frame.loc[no_rate & is_csv, "fs_hz"] = str(default_fs_hz)
    checks = {"fs_hz": (lambda v: v > 0, "must be positive"), "scale": (lambda v: v != 0, "must not be 0"),
              "start_s": (lambda v: v >= 0, "must not be negative"),
              "duration_s": (lambda v: v > 0, "must be positive")}
    for column, (valid, rule) in checks.items():
        if column not in frame.columns:
            continue
        given = ~_empty(frame, column)
        values = np.full(len(frame), np.nan)
        if given.any():
            values[given] = numeric_column(frame[given], column, path, first_line=2, lines=np.flatnonzero(given) + 2)
        bad = np.flatnonzero(given & ~valid(np.where(given, values, 1.0)))
        if bad.size:
            raise RecordingError(path, f"{rule}, got {values[bad[0]]:g}", column, int(bad[0]) + 2)
        frame[column] = values


def _typed_labels(frame: pd.DataFrame, path: Path) -> None:
    """Label columns whose every given cell is a number become floats (NaN where empty); the others stay text."""
    for column in label_columns(frame.columns):
        given = ~_empty(frame, column)
        values = pd.to_numeric(frame[column].where(given), errors="coerce").to_numpy(dtype=float)
        if given.any() and np.isfinite(values[given]).all():
            frame[column] = values


def read_manifest(path: str | Path, default_fs_hz: float = 1562.5) -> pd.DataFrame:
    """Read and check a manifest; returns it with ``path`` resolved (absolute), ``format`` resolved (where given),
    ``fs_hz`` filled for CSV recordings (``default_fs_hz`` where neither ``fs_hz`` nor ``fs_key`` is given; other
    formats keep NaN there: their rate comes from the file or is refused when their recording is read), and
    label columns of numbers as floats."""
    path = Path(path)
    frame = read_text_csv(path)
    missing = [c for c in MANIFEST_REQUIRED if c not in frame.columns]
    if missing:
        raise RecordingError(path, missing_columns_message(path, missing, MANIFEST_REQUIRED))
    if frame.empty:
        raise RecordingError(path, "manifest lists no recordings")
    for column in MANIFEST_REQUIRED:
        empty = np.flatnonzero(_empty(frame, column))
        if empty.size:
            raise RecordingError(path, "missing value", column, int(empty[0]) + 2)
    if "mounted_ric_um" not in frame.columns:  # measured mounted clearance; default: the nominal one
        frame["mounted_ric_um"] = frame["ric_um"]
    frame["mounted_ric_um"] = frame["mounted_ric_um"].fillna(frame["ric_um"])
    for column in MANIFEST_NUMERIC:
        values = numeric_column(frame, column, path)
        nonpositive = np.flatnonzero(values <= 0)
        if nonpositive.size:
            raise RecordingError(path, f"must be positive, got {values[nonpositive[0]]}", column,
                                 int(nonpositive[0]) + 2)
        frame[column] = values
    frame["bearing"] = frame["bearing"].str.strip()
    key = frame[["bearing", "ric_um", "speed_hz"]]
    dup = np.flatnonzero(key.duplicated().to_numpy())
    if dup.size:
        row = int(dup[0])
        first = int(np.flatnonzero((key == key.iloc[row]).all(axis=1).to_numpy())[0])
        raise RecordingError(
            path,
            f"duplicate recording (bearing {frame['bearing'].iloc[row]}, ric_um {frame['ric_um'].iloc[row]:g}, "
            f"speed_hz {frame['speed_hz'].iloc[row]:g}), first listed on line {first + 2}",
            "bearing/ric_um/speed_hz", row + 2,
        )
    frame["path"] = [str((path.parent / p.strip()).resolve()) for p in frame["path"]]
    absent = [i for i, p in enumerate(frame["path"]) if not Path(p).is_file()]
    if absent:
        raise RecordingError(path, f"listed file {frame['path'].iloc[absent[0]]} does not exist", "path",
                             absent[0] + 2)
    _check_reader_columns(frame, path, default_fs_hz)
    _typed_labels(frame, path)
    frame = frame.reset_index(drop=True)
    frame.attrs["path"] = str(path)  # for errors about its rows (manifest_row)
    return frame


def manifest_row(manifest: str | Path | pd.DataFrame, bearing: str, ric_um: float, speed_hz: float) -> dict:
    """The manifest row of one recording, as a dict; ``manifest`` is the manifest's path (read and checked here)
    or a table :func:`read_manifest` returned (read once for many rows)."""
    frame = manifest if isinstance(manifest, pd.DataFrame) else read_manifest(manifest)
    path = frame.attrs.get("path", manifest if not isinstance(manifest, pd.DataFrame) else "manifest")
    hit = frame[(frame["bearing"] == bearing) & (frame["ric_um"] == float(ric_um))
                & (frame["speed_hz"] == float(speed_hz))]
    if len(hit) != 1:
        raise RecordingError(path, f"no row for bearing {bearing}, ric_um {ric_um:g}, speed_hz {speed_hz:g}")
    return hit.iloc[0].to_dict()
