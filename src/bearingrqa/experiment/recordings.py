"""Input data schema [SPEC §4]: a manifest CSV and one CSV per recording, read and checked.

Every problem raises :class:`RecordingError` naming the file, the column and the row (the CSV line number,
header = line 1), so a user can find and fix the cell.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

REQUIRED_COLUMNS = ("time_s", "acc_vertical")
OPTIONAL_COLUMNS = ("acc_horizontal", "v_ir", "v_or")
MANIFEST_REQUIRED = ("bearing", "ric_um", "speed_hz", "path")
MANIFEST_NUMERIC = ("ric_um", "speed_hz", "fs_hz", "mounted_ric_um")
TRUTH_PREFIX = "true_"  # manifest columns holding a generated recording's true parameters
CHUNK_ROWS = 1 << 18  # rows per streamed chunk: ~10 MB of floats for five columns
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


def _numeric_column(frame: pd.DataFrame, column: str, path: Path, *, finite: bool = True,
                    first_line: int = 2) -> np.ndarray:
    """Parse a text column to float, naming the first bad cell (non-numeric, empty, NaN or inf);
    ``first_line`` is the file line of the frame's first row."""
    raw = frame[column]
    values = pd.to_numeric(raw, errors="coerce").to_numpy(dtype=float)
    bad_text = np.flatnonzero(np.isnan(values) & raw.notna().to_numpy() & ~raw.str.strip().str.lower().isin(
        ["nan", "-nan", "+nan"]).to_numpy())
    if bad_text.size:
        row = int(bad_text[0])
        raise RecordingError(path, f"non-numeric value {raw.iloc[row]!r}", column, row + first_line)
    if finite:
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            row = int(bad[0])
            shown = "empty" if pd.isna(raw.iloc[row]) else repr(raw.iloc[row])
            raise RecordingError(path, f"value is {shown}: NaN, inf and empty cells are not allowed", column,
                                 row + first_line)
    return values


def _text_csv_options() -> dict[str, Any]:
    return {"dtype": str, "skipinitialspace": True, "keep_default_na": False, "na_values": [""]}


def _read_text_csv(path: Path, nrows: int | None = None) -> pd.DataFrame:
    """The CSV as text cells with stripped column names (``nrows`` 0: the header only)."""
    if not path.is_file():
        raise RecordingError(path, "file does not exist")
    try:
        frame = pd.read_csv(path, nrows=nrows, **_text_csv_options())
    except pd.errors.EmptyDataError:
        raise RecordingError(path, "file is empty") from None
    except pd.errors.ParserError as err:
        raise RecordingError(path, f"malformed CSV ({err})") from None
    frame.columns = [str(c).strip() for c in frame.columns]
    return frame


OTHER_DELIMITERS = {";": "semicolon", "\t": "tab", "|": "pipe"}


def missing_columns_message(path: Path, missing: list[str], required: Sequence[str]) -> str:
    """Why ``required`` columns are missing: the header as read and, for a lab export with another delimiter
    (``;`` with decimal commas, tabs), the delimiter that would have matched."""
    with open(path, encoding="utf-8", errors="replace") as fh:
        header = fh.readline().rstrip("\r\n")
    message = f"missing required column(s) {missing}; required: {list(required)}; header as read: {header!r}"
    for delimiter, name in OTHER_DELIMITERS.items():
        fields = [f.strip().strip('"') for f in header.split(delimiter)]
        if set(missing) <= set(fields):
            message += (f". The header matches with the {name} delimiter {delimiter!r}: the schema wants comma-"
                        "separated values with '.' as decimal mark; re-export the file, or convert it, e.g. "
                        f"pandas.read_csv(path, sep={delimiter!r}, decimal=',').to_csv(new_path, index=False)")
            break
    return message


def read_manifest(path: str | Path, default_fs_hz: float = 1562.5) -> pd.DataFrame:
    """Read and check a manifest; returns it with ``fs_hz`` filled and ``path`` resolved (absolute)."""
    path = Path(path)
    frame = _read_text_csv(path)
    missing = [c for c in MANIFEST_REQUIRED if c not in frame.columns]
    if missing:
        raise RecordingError(path, missing_columns_message(path, missing, MANIFEST_REQUIRED))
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


def recording_columns(path: str | Path) -> list[str]:
    """The header of a recording, checked: required columns present, no unknown column, thermistors paired."""
    path = Path(path)
    columns = list(_read_text_csv(path, nrows=0).columns)
    missing = [c for c in REQUIRED_COLUMNS if c not in columns]
    if missing:
        raise RecordingError(path, missing_columns_message(path, missing, REQUIRED_COLUMNS), missing[0])
    extra = [c for c in columns if c not in REQUIRED_COLUMNS + OPTIONAL_COLUMNS]
    if extra:
        raise RecordingError(
            path, f"unexpected column(s) {extra}; allowed: {list(REQUIRED_COLUMNS + OPTIONAL_COLUMNS)}", extra[0]
        )
    if ("v_ir" in columns) != ("v_or" in columns):
        lone = "v_ir" if "v_ir" in columns else "v_or"
        raise RecordingError(path, "thermistor voltages come in pairs: give both v_ir and v_or or neither", lone)
    return columns


@dataclass
class Chunk:
    """Consecutive rows of a recording: ``first_line`` is the file line of the first row (header = line 1)."""

    first_line: int
    columns: dict[str, np.ndarray]

    def __len__(self) -> int:
        return len(next(iter(self.columns.values())))


def _parsed_chunks(path: Path, wanted: list[str] | None, chunk_rows: int
                   ) -> Iterator[tuple[int, dict[str, np.ndarray]]]:
    """(first line, {column: floats}) per chunk: pandas' fast float parser while every cell is a finite
    number; from the first chunk it rejects on, the text parser that names the bad cell (or accepts what
    the float parser would not, e.g. padded cells). ``wanted`` None reads every column and checks every
    row's field count (``usecols`` would let extra fields pass)."""
    select: dict[str, Any] = {"chunksize": chunk_rows}
    if wanted is not None:
        select["usecols"] = lambda c: str(c).strip() in wanted
    first_line = 2
    try:
        with pd.read_csv(path, dtype=float, skipinitialspace=True, **select) as reader:
            for frame in reader:
                data = {str(c).strip(): frame[c].to_numpy(dtype=float) for c in frame.columns}
                if not all(np.isfinite(v).all() for v in data.values()):
                    break
                yield first_line, data
                first_line += len(frame)
            else:
                return
    except pd.errors.ParserError as err:
        raise RecordingError(path, f"malformed CSV ({err})") from None
    except ValueError:  # a cell that is not a float: read on as text from this chunk
        pass
    try:
        with pd.read_csv(path, skiprows=range(1, first_line - 1), **select, **_text_csv_options()) as reader:
            for frame in reader:
                frame.columns = [str(c).strip() for c in frame.columns]
                yield first_line, {c: _numeric_column(frame, c, path, first_line=first_line) for c in frame.columns}
                first_line += len(frame)
    except pd.errors.ParserError as err:
        raise RecordingError(path, f"malformed CSV ({err})") from None


def iter_recording(
    path: str | Path, columns: Sequence[str] | None = None, chunk_rows: int = CHUNK_ROWS
) -> Iterator[Chunk]:
    """Stream a recording in chunks of ``chunk_rows`` rows (memory O(chunk), whatever the length).

    Every cell of the ``columns`` read (default: all) must be a finite number; ``time_s``, when read, must
    increase strictly across the whole file. Errors name the file, the column and the line.
    """
    path = Path(path)
    header = recording_columns(path)
    wanted = None if columns is None else [c for c in columns if c in header]
    last_time = -np.inf
    for first_line, data in _parsed_chunks(path, wanted, chunk_rows):
        if "time_s" in data:
            time = data["time_s"]
            previous = np.concatenate(([last_time], time[:-1]))
            back = np.flatnonzero(time <= previous)
            if back.size:
                row = int(back[0])
                raise RecordingError(path, f"time not strictly increasing ({previous[row]!r} then {time[row]!r})",
                                     "time_s", first_line + row)
            last_time = float(time[-1])
        chunk = Chunk(first_line, data)
        if len(chunk):
            yield chunk


@dataclass
class RecordingInfo:
    """What a full pass over a recording establishes (validated): sample count, time span, rate, columns."""

    path: Path
    fs_hz: float
    n_samples: int
    first_time_s: float
    last_time_s: float
    measured_fs_hz: float
    columns: list[str]

    @property
    def has_temperatures(self) -> bool:
        return "v_ir" in self.columns and "v_or" in self.columns

    @property
    def duration_s(self) -> float:
        return self.last_time_s - self.first_time_s


def _weighted_median(values: Sequence[float], weights: Sequence[int]) -> float:
    order = np.argsort(values)
    cumulative = np.cumsum(np.asarray(weights, dtype=float)[order])
    return float(np.asarray(values, dtype=float)[order][np.searchsorted(cumulative, 0.5 * cumulative[-1])])


def scan_recording(
    path: str | Path,
    fs_hz: float,
    *,
    min_samples: int = 1,
    analysis_rate_hz: float | None = None,
    supply_voltage_v: float | None = None,
    on_chunk: Callable[[Chunk], None] | None = None,
    chunk_rows: int = CHUNK_ROWS,
) -> RecordingInfo:
    """Validate a whole recording in one streamed pass; ``on_chunk`` sees every checked chunk (reductions).

    ``min_samples`` is the length of one analysis window at ``analysis_rate_hz`` (default: ``fs_hz``);
    a recording that would be shorter after resampling is rejected. ``supply_voltage_v`` bounds the
    thermistor voltages to (0, V_in). The sampling rate from the time column is the median step (the
    step-count-weighted median of the chunks' medians) and must agree with ``fs_hz``.
    """
    path = Path(path)
    columns = recording_columns(path)
    n, first_time, last_time = 0, float("nan"), float("nan")
    medians, counts = [], []
    for chunk in iter_recording(path, chunk_rows=chunk_rows):
        time = chunk.columns["time_s"]
        steps = np.diff(time if n == 0 else np.concatenate(([last_time], time)))
        if steps.size:
            medians.append(float(np.median(steps)))
            counts.append(steps.size)
        if n == 0:
            first_time = float(time[0])
        last_time = float(time[-1])
        n += len(chunk)
        if supply_voltage_v is not None:
            for column in ("v_ir", "v_or"):
                if column in chunk.columns:
                    v = chunk.columns[column]
                    out = np.flatnonzero((v <= 0) | (v >= supply_voltage_v))
                    if out.size:
                        raise RecordingError(path, f"divider voltage {v[out[0]]} V outside (0, {supply_voltage_v}) V",
                                             column, chunk.first_line + int(out[0]))
        if on_chunk is not None:
            on_chunk(chunk)
    rate = analysis_rate_hz or fs_hz
    needed = int(np.ceil(min_samples * fs_hz / rate))
    if n < max(needed, 2):
        raise RecordingError(
            path, f"recording has {n} samples, shorter than one window ({min_samples} samples at "
            f"{rate:g} Hz = {needed} samples at {fs_hz:g} Hz)", "time_s",
        )
    measured = 1.0 / _weighted_median(medians, counts)
    if abs(measured - fs_hz) > RATE_TOLERANCE * fs_hz:
        raise RecordingError(
            path, f"sampling rate from the time column is {measured:.6g} Hz, the manifest says {fs_hz:g} Hz", "time_s"
        )
    return RecordingInfo(path, float(fs_hz), n, first_time, last_time, measured, columns)


def read_recording(path: str | Path, fs_hz: float, **checks: Any) -> Recording:
    """Read one whole recording into memory, checked as by :func:`scan_recording` (same keywords).

    For small recordings, tests and notebooks; the workflow streams with :func:`scan_recording` and
    :func:`iter_recording` instead, so its memory does not grow with the recording.
    """
    parts: list[Chunk] = []
    info = scan_recording(path, fs_hz, on_chunk=parts.append, **checks)
    columns = {c: np.concatenate([p.columns[c] for p in parts]) for c in info.columns}
    return Recording(
        path=info.path, fs_hz=float(fs_hz), time_s=columns["time_s"], acc_vertical=columns["acc_vertical"],
        acc_horizontal=columns.get("acc_horizontal"), v_ir=columns.get("v_ir"), v_or=columns.get("v_or"),
    )
