"""Recordings in the CSV schema [SPEC §4]: the header checked, the rows streamed in chunks (memory O(chunk)) and a
whole recording validated in one streamed pass (:func:`scan_recording`; other formats feed it their chunks,
:mod:`bearingrqa.experiment.readers`)."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bearingrqa.experiment.schema import (
    AXIS_MIN_SAMPLES,
    AXIS_STEP_RTOL,
    AXIS_VALUE_EPS,
    CHUNK_ROWS,
    OPTIONAL_COLUMNS,
    RATE_TOLERANCE,
    REQUIRED_COLUMNS,
    SCHEMA_CSV,
    CsvDialect,
    RecordingError,
    missing_columns_message,
    numeric_column,
    read_text_csv,
    text_csv_options,
)
from bearingrqa.experiment.sources import listed_names


def recording_columns(path: str | Path, dialect: CsvDialect = SCHEMA_CSV) -> list[str]:
    """The header of a recording, checked: required columns present, no unknown column, thermistors paired.
    With a ``dialect.key`` (a file outside the schema): that column is ``acc_vertical``, other columns named as
    the schema's are read, the rest ignored. Returns the schema names read."""
    path = Path(path)
    columns = list(read_text_csv(path, nrows=0, dialect=dialect).columns)
    if dialect.key is not None:
        if dialect.key not in columns:
            raise RecordingError(path, f"no column {dialect.key!r}; columns: {columns}", key=dialect.key)
        columns = [dialect.schema_name(c) for c in columns if c == dialect.key or (
            c in REQUIRED_COLUMNS + OPTIONAL_COLUMNS and c != "acc_vertical")]
    missing = [c for c in REQUIRED_COLUMNS if c not in columns and not (c == "time_s" and dialect.key)]
    if missing:
        raise RecordingError(path, missing_columns_message(path, missing, REQUIRED_COLUMNS), missing[0])
    extra = [c for c in columns if c not in REQUIRED_COLUMNS + OPTIONAL_COLUMNS]
    if extra:
        raise RecordingError(
            path, f"unexpected column(s) {extra}; allowed: {list(REQUIRED_COLUMNS + OPTIONAL_COLUMNS)}; to read "
            "one column of another layout, name it in the manifest's 'key' column", extra[0]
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


def _parsed_chunks(path: Path, wanted: list[str] | None, chunk_rows: int, dialect: CsvDialect = SCHEMA_CSV
                   ) -> Iterator[tuple[int, dict[str, np.ndarray]]]:
    """(first line, {column: floats}) per chunk: pandas' fast float parser while every cell is a finite
    number; from the first chunk it rejects on, the text parser that names the bad cell (or accepts what
    the float parser would not, e.g. padded cells). ``wanted`` None reads every column and checks every
    row's field count (``usecols`` would let extra fields pass). Columns are the file's (``dialect``: its
    delimiter and decimal mark)."""
    select: dict[str, Any] = {"chunksize": chunk_rows, **dialect.options()}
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
        with pd.read_csv(path, skiprows=range(1, first_line - 1), **select, **text_csv_options()) as reader:
            for frame in reader:
                frame.columns = [str(c).strip() for c in frame.columns]
                yield first_line, {c: numeric_column(frame, c, path, first_line=first_line,
                                                      decimal=dialect.decimal) for c in frame.columns}
                first_line += len(frame)
    except pd.errors.ParserError as err:
        raise RecordingError(path, f"malformed CSV ({err})") from None


def refuse_axis(chunks: Iterable[Chunk], path: str | Path, key: str, holds: Callable[[], str]) -> Iterator[Chunk]:
    """The chunks, passed on; at their end, refused where their ``acc_vertical`` steps by a constant (a time or
    sample-index vector, not a signal: strictly monotonic over at least ``AXIS_MIN_SAMPLES`` samples, every step
    the mean one to ``AXIS_STEP_RTOL`` of it plus ``AXIS_VALUE_EPS`` × the largest |value|). Every reader streams
    its signal through this unless the manifest's key names it; ``key``: the signal's column or key, ``holds``:
    what the file holds (called only to refuse)."""
    n, first, last, low, high, peak, monotonic = 0, 0.0, 0.0, np.inf, -np.inf, 0.0, True
    for chunk in chunks:
        values = chunk.columns.get("acc_vertical")
        if monotonic and values is not None and len(values):
            steps = np.diff(values if n == 0 else np.concatenate(([last], values)))
            if steps.size:
                low, high = min(low, float(steps.min())), max(high, float(steps.max()))
                monotonic = low > 0 or high < 0
            first = float(values[0]) if n == 0 else first
            last, peak, n = float(values[-1]), max(peak, float(np.abs(values).max())), n + len(values)
        yield chunk
    if not monotonic or n < max(AXIS_MIN_SAMPLES, 2):
        return
    step = (last - first) / (n - 1)
    if high - low <= AXIS_STEP_RTOL * abs(step) + AXIS_VALUE_EPS * peak:
        raise RecordingError(path, f"give a key: the signal {key!r} steps by a constant {step:.6g} over all its {n} "
                             f"samples ({first:.6g} to {last:.6g}), so it is a time or sample-index axis, never taken "
                             f"as the signal; the file holds {holds()}; key {key!r} reads it as the signal all the "
                             "same", "key")


def iter_recording(
    path: str | Path, columns: Sequence[str] | None = None, chunk_rows: int = CHUNK_ROWS,
    dialect: CsvDialect = SCHEMA_CSV,
) -> Iterator[Chunk]:
    """Stream a CSV recording in chunks of ``chunk_rows`` rows (memory O(chunk), whatever the length).

    Every cell of the ``columns`` read (default: all) must be a finite number; ``time_s``, when read, must
    increase strictly across the whole file; ``acc_vertical``, when read, must not step by a constant like a time
    axis (:func:`refuse_axis`) unless the manifest's key names its column (``dialect.named``). Errors name the
    file, the column and the line. ``dialect``: a CSV in another dialect or layout (:class:`CsvDialect`); chunks
    carry the schema's column names. For recordings in any format, see
    :func:`bearingrqa.experiment.readers.recording_chunks`.
    """
    path = Path(path)
    chunks = _csv_chunks(path, columns, chunk_rows, dialect)
    if not dialect.named:
        chunks = refuse_axis(chunks, path, dialect.file_column("acc_vertical"), lambda: "columns: " + listed_names(
            list(read_text_csv(path, nrows=0, dialect=dialect).columns)))
    yield from chunks


def _csv_chunks(path: Path, columns: Sequence[str] | None, chunk_rows: int, dialect: CsvDialect) -> Iterator[Chunk]:
    """The chunks of :func:`iter_recording`, every cell and the time checked."""
    header = recording_columns(path, dialect)
    wanted = None if columns is None else [c for c in columns if c in header]
    if dialect.key is not None:  # outside the schema: only the columns read, never the others
        wanted = [dialect.file_column(c) for c in (header if wanted is None else wanted)]
    last_time = -np.inf
    for first_line, data in _parsed_chunks(path, wanted, chunk_rows, dialect):
        if dialect.key is not None:
            data = {dialect.schema_name(c): v for c, v in data.items()}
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
    chunks: Iterable[Chunk] | None = None,
    columns: list[str] | None = None,
) -> RecordingInfo:
    """Validate a whole recording in one streamed pass; ``on_chunk`` sees every checked chunk (reductions).

    ``min_samples`` is the length of one analysis window at ``analysis_rate_hz`` (default: ``fs_hz``);
    a recording that would be shorter after resampling is rejected. ``supply_voltage_v`` bounds the
    thermistor voltages to (0, V_in). The sampling rate from the time column is the median step (the
    step-count-weighted median of the chunks' medians) and must agree with ``fs_hz``. ``chunks`` and their
    ``columns``: a recording read by another reader (:mod:`bearingrqa.experiment.readers`; default: the CSV
    ``path`` in the schema); without ``time_s`` its rate is ``fs_hz`` and ``measured_fs_hz`` is NaN.
    """
    path = Path(path)
    if chunks is None:
        columns = recording_columns(path)
        chunks = iter_recording(path, chunk_rows=chunk_rows)
    n, first_time, last_time = 0, float("nan"), float("nan")
    medians, counts = [], []
    for chunk in chunks:
        time = chunk.columns.get("time_s")
        if time is None:
            time = (n + np.arange(len(chunk))) / fs_hz
        else:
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
            f"{rate:g} Hz = {needed} samples at {fs_hz:g} Hz)", "time_s" if "time_s" in columns else None,
        )
    measured = 1.0 / _weighted_median(medians, counts) if medians else float("nan")
    if medians and abs(measured - fs_hz) > RATE_TOLERANCE * fs_hz:
        raise RecordingError(
            path, f"sampling rate from the time column is {measured:.6g} Hz, the manifest says {fs_hz:g} Hz", "time_s"
        )
    return RecordingInfo(path, float(fs_hz), n, first_time, last_time, measured, list(columns))
