"""Input data schema [SPEC §4]: a manifest CSV and one CSV per recording, read and checked.

Every problem raises :class:`RecordingError` naming the file, the column and the row (the CSV line number,
header = line 1), so a user can find and fix the cell.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

REQUIRED_COLUMNS = ("time_s", "acc_vertical")
OPTIONAL_COLUMNS = ("acc_horizontal", "v_ir", "v_or")
MANIFEST_REQUIRED = ("bearing", "ric_um", "speed_hz", "path")
MANIFEST_NUMERIC = ("ric_um", "speed_hz", "fs_hz", "mounted_ric_um")
TRUTH_PREFIX = "true_"  # manifest columns holding a generated recording's true parameters
RATE_TOLERANCE = 5e-3  # relative disagreement allowed between the manifest's fs_hz and the time column


class RecordingError(ValueError):
    """A manifest or recording violates the input schema."""

    def __init__(self, path: str | Path, message: str, column: str | None = None, line: int | None = None):
        where = str(path)
        if column is not None:
            where += f", column '{column}'"
        if line is not None:
            where += f", line {line}"
        super().__init__(f"{where}: {message}")
        self.path, self.column, self.line = str(path), column, line


@dataclass
class Recording:
    """One validated recording: arrays in SI units (s, m/s², V); absent optional columns are None."""

    path: Path
    fs_hz: float
    time_s: np.ndarray
    acc_vertical: np.ndarray
    acc_horizontal: np.ndarray | None = None
    v_ir: np.ndarray | None = None
    v_or: np.ndarray | None = None

    @property
    def has_temperatures(self) -> bool:
        return self.v_ir is not None and self.v_or is not None


def _numeric_column(frame: pd.DataFrame, column: str, path: Path, *, finite: bool = True) -> np.ndarray:
    """Parse a text column to float, naming the first bad cell (non-numeric, empty, NaN or inf)."""
    raw = frame[column]
    values = pd.to_numeric(raw, errors="coerce").to_numpy(dtype=float)
    bad_text = np.flatnonzero(np.isnan(values) & raw.notna().to_numpy() & ~raw.str.strip().str.lower().isin(
        ["nan", "-nan", "+nan"]).to_numpy())
    if bad_text.size:
        row = int(bad_text[0])
        raise RecordingError(path, f"non-numeric value {raw.iloc[row]!r}", column, row + 2)
    if finite:
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            row = int(bad[0])
            shown = "empty" if pd.isna(raw.iloc[row]) else repr(raw.iloc[row])
            raise RecordingError(path, f"value is {shown}: NaN, inf and empty cells are not allowed", column, row + 2)
    return values


def _read_numeric_csv(path: Path) -> pd.DataFrame | None:
    """Fast path: the whole file parsed as finite floats by pandas' C parser, or None if any cell is not
    (then :func:`_read_text_csv` finds and names the bad cell)."""
    try:
        frame = pd.read_csv(path, dtype=float, skipinitialspace=True)
    except (ValueError, pd.errors.ParserError, pd.errors.EmptyDataError, FileNotFoundError):
        return None
    if frame.empty or not np.isfinite(frame.to_numpy()).all():
        return None
    frame.columns = [str(c).strip() for c in frame.columns]
    return frame


def _read_text_csv(path: Path) -> pd.DataFrame:
    if not path.is_file():
        raise RecordingError(path, "file does not exist")
    try:
        frame = pd.read_csv(path, dtype=str, skipinitialspace=True, keep_default_na=False, na_values=[""])
    except pd.errors.EmptyDataError:
        raise RecordingError(path, "file is empty") from None
    except pd.errors.ParserError as err:
        raise RecordingError(path, f"malformed CSV ({err})") from None
    frame.columns = [str(c).strip() for c in frame.columns]
    return frame


def read_manifest(path: str | Path, default_fs_hz: float = 1562.5) -> pd.DataFrame:
    """Read and check a manifest; returns it with ``fs_hz`` filled and ``path`` resolved (absolute)."""
    path = Path(path)
    frame = _read_text_csv(path)
    missing = [c for c in MANIFEST_REQUIRED if c not in frame.columns]
    if missing:
        raise RecordingError(path, f"missing required column(s) {missing}; required: {list(MANIFEST_REQUIRED)}")
    if frame.empty:
        raise RecordingError(path, "manifest lists no recordings")
    for column in MANIFEST_REQUIRED:
        empty = np.flatnonzero(frame[column].isna().to_numpy() | (frame[column].str.strip() == "").to_numpy())
        if empty.size:
            raise RecordingError(path, "missing value", column, int(empty[0]) + 2)
    if "fs_hz" not in frame.columns:
        frame["fs_hz"] = str(default_fs_hz)
    frame["fs_hz"] = frame["fs_hz"].fillna(str(default_fs_hz))
    if "mounted_ric_um" not in frame.columns:  # measured mounted clearance; default: the nominal one
        frame["mounted_ric_um"] = frame["ric_um"]
    frame["mounted_ric_um"] = frame["mounted_ric_um"].fillna(frame["ric_um"])
    for column in MANIFEST_NUMERIC:
        values = _numeric_column(frame, column, path)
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
    return frame.reset_index(drop=True)


def manifest_row(path: str | Path, bearing: str, ric_um: float, speed_hz: float) -> dict:
    """The manifest row of one recording (checked manifest), as a dict."""
    frame = read_manifest(path)
    hit = frame[(frame["bearing"] == bearing) & (frame["ric_um"] == float(ric_um))
                & (frame["speed_hz"] == float(speed_hz))]
    if len(hit) != 1:
        raise RecordingError(path, f"no row for bearing {bearing}, ric_um {ric_um:g}, speed_hz {speed_hz:g}")
    return hit.iloc[0].to_dict()


def read_recording(
    path: str | Path,
    fs_hz: float,
    *,
    min_samples: int = 1,
    analysis_rate_hz: float | None = None,
    supply_voltage_v: float | None = None,
) -> Recording:
    """Read one recording and check it against the schema.

    ``min_samples`` is the length of one analysis window at ``analysis_rate_hz`` (default: ``fs_hz``);
    a recording that would be shorter after resampling is rejected. ``supply_voltage_v`` bounds the
    thermistor voltages to (0, V_in).
    """
    path = Path(path)
    fast = _read_numeric_csv(path)
    frame = _read_text_csv(path) if fast is None else fast
    missing = [c for c in REQUIRED_COLUMNS if c not in frame.columns]
    if missing:
        raise RecordingError(path, f"missing required column(s) {missing}", missing[0])
    extra = [c for c in frame.columns if c not in REQUIRED_COLUMNS + OPTIONAL_COLUMNS]
    if extra:
        raise RecordingError(
            path, f"unexpected column(s) {extra}; allowed: {list(REQUIRED_COLUMNS + OPTIONAL_COLUMNS)}", extra[0]
        )
    if ("v_ir" in frame.columns) != ("v_or" in frame.columns):
        lone = "v_ir" if "v_ir" in frame.columns else "v_or"
        raise RecordingError(path, "thermistor voltages come in pairs: give both v_ir and v_or or neither", lone)
    if fast is None:
        columns = {c: _numeric_column(frame, c, path) for c in frame.columns}
    else:
        columns = {c: frame[c].to_numpy(dtype=float) for c in frame.columns}
    time = columns["time_s"]
    steps = np.diff(time)
    nonincreasing = np.flatnonzero(steps <= 0)
    if nonincreasing.size:
        row = int(nonincreasing[0]) + 1
        raise RecordingError(path, f"time not strictly increasing ({time[row - 1]!r} then {time[row]!r})",
                             "time_s", row + 2)
    rate = analysis_rate_hz or fs_hz
    needed = int(np.ceil(min_samples * fs_hz / rate))
    if len(time) < max(needed, 2):
        raise RecordingError(
            path, f"recording has {len(time)} samples, shorter than one window ({min_samples} samples at "
            f"{rate:g} Hz = {needed} samples at {fs_hz:g} Hz)", "time_s",
        )
    measured = 1.0 / np.median(steps)
    if abs(measured - fs_hz) > RATE_TOLERANCE * fs_hz:
        raise RecordingError(
            path, f"sampling rate from the time column is {measured:.6g} Hz, the manifest says {fs_hz:g} Hz", "time_s"
        )
    if supply_voltage_v is not None:
        for column in ("v_ir", "v_or"):
            if column in columns:
                out = np.flatnonzero((columns[column] <= 0) | (columns[column] >= supply_voltage_v))
                if out.size:
                    raise RecordingError(
                        path, f"divider voltage {columns[column][out[0]]} V outside (0, {supply_voltage_v}) V",
                        column, int(out[0]) + 2,
                    )
    return Recording(
        path=path, fs_hz=float(fs_hz), time_s=time, acc_vertical=columns["acc_vertical"],
        acc_horizontal=columns.get("acc_horizontal"), v_ir=columns.get("v_ir"), v_or=columns.get("v_or"),
    )
