"""Recordings in their native formats [SPEC §16]: one function, :func:`recording_chunks`, streams any recording
as chunks of the CSV schema's columns (SI units), whatever the file's format; the rate, the stretch and the scale
applied, the CSV dialect sniffed, and the scan and the whole read built on it.

The reader is chosen by the manifest's ``format`` column or the file's extension
(:data:`bearingrqa.experiment.schema.FORMATS`) and configured by its optional columns
(:class:`~bearingrqa.experiment.sources.Source`); the files are opened by :mod:`bearingrqa.experiment.openers`:

- ``csv``: delimited text of any delimiter (``,`` ``;`` tab ``|``) and decimal mark (``.`` or ``,``), sniffed
  from the first lines. The schema's own CSV (comma, '.', the schema's columns) takes the chunked fast path of
  :func:`bearingrqa.experiment.recordings.iter_recording` unchanged; ``key`` names the acceleration column of
  another layout.
- ``mat``: MATLAB v4–v7.2 through ``scipy.io.loadmat`` (loaded whole: the format has no partial reads; only the
  variable named is loaded) and v7.3 through ``h5py`` (read in chunks). ``key`` is a variable or a dotted path
  into a struct (``bearing.gs``); ``Y(7).Data`` takes element 7 of a struct array, ``Data(:,2)`` column 2 of a
  matrix (MATLAB's 1-based indices).
- ``npy`` (memory-mapped), ``npz`` (the named array loaded whole; ``key``: the array).
- ``wav``: ``scipy.io.wavfile``'s header, samples read in chunks; integer PCM is scaled to ±1 at full scale
  (a warning names the full-scale value when no ``scale`` is given); ``key``: channel number, 1 = first.
- ``tdms``: ``npTDMS``, streamed; ``key``: ``group/channel`` or a channel name; the rate defaults to
  1/``wf_increment`` of the channel.
- ``hdf5``: ``h5py``, read in chunks; ``key``: the dataset's path.

The rate: ``fs_hz`` (given), else ``fs_key`` (a scalar the file stores: a variable, struct field, dataset,
attribute or TDMS property), else what the format stores (WAV header, TDMS ``wf_increment``); a given rate
must agree with a stored one to 0.5 %. ``scale`` multiplies the accelerations (to m/s², e.g. 9.80665 for g),
``start_s`` and ``duration_s`` cut a stretch (in samples of the rate). A file holding one signal needs no
``key``; but a file's only candidate is never taken as the signal where it is named for another role (its time
axis, above all: :data:`~bearingrqa.experiment.schema.NOT_SIGNAL_NAMES`) or steps by a constant like a time or
index vector (:func:`~bearingrqa.experiment.recordings.refuse_axis`): a ``key`` naming it reads it. Every problem
raises :class:`RecordingError` naming the file and the key (or column and line).
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from bearingrqa.experiment.openers import open_signal
from bearingrqa.experiment.recordings import (
    Chunk,
    RecordingInfo,
    iter_recording,
    recording_columns,
    refuse_axis,
    scan_recording,
)
from bearingrqa.experiment.schema import (
    CHUNK_ROWS,
    RATE_TOLERANCE,
    REQUIRED_COLUMNS,
    SCHEMA_CSV,
    CsvDialect,
    RecordingError,
)
from bearingrqa.experiment.sources import Signal, Source, only_signal, recording_source

ACCELERATIONS = ("acc_vertical", "acc_horizontal")  # the columns ``scale`` converts to m/s²
SNIFF_BYTES = 1 << 16  # the start of a text file read to find its delimiter and decimal mark
DELIMITERS = ("\t", ";", "|", ",")  # tried in this order: the first that splits every line alike wins


class RecordingWarning(UserWarning):
    """A recording is read with an assumption the user should know (e.g. the full scale of integer PCM)."""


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


# ---- the rate and the stretch --------------------------------------------------------------------------------------
def signal_rate(source: Source, signal: Signal) -> float:
    """The sampling rate (Hz) of a non-CSV source: ``fs_hz`` given, else ``fs_key``, else the format's own."""
    stored, stored_from = signal.stored_fs_hz, signal.stored_from
    if source.fs_key is not None:
        if signal.scalar is None:
            raise RecordingError(source.path, f"a {source.format} file stores no values by key", "fs_key")
        stored, stored_from = signal.scalar(source.fs_key), f"fs_key {source.fs_key!r}"
    if source.fs_hz is not None and stored is not None and abs(stored - source.fs_hz) > RATE_TOLERANCE * stored:
        raise RecordingError(source.path, f"fs_hz {source.fs_hz:g} Hz disagrees with the rate stored in the file, "
                             f"{stored:.8g} Hz ({stored_from})", "fs_hz")
    rate = source.fs_hz if source.fs_hz is not None else stored
    if rate is None:
        raise RecordingError(source.path, "sampling rate neither given (column fs_hz) nor stored (column fs_key: "
                             f"where the file keeps it, e.g. a variable or struct field); this {source.format} file "
                             "stores none of its own", "fs_hz/fs_key")
    if not (math.isfinite(rate) and rate > 0):
        raise RecordingError(source.path, f"sampling rate {rate} Hz ({stored_from or 'fs_hz'}) is not positive",
                             "fs_hz")
    return float(rate)


def crop_range(source: Source, fs_hz: float, n_samples: int | None) -> tuple[int, int | None]:
    """[first, stop) samples of the stretch ``start_s`` + ``duration_s`` (rounded to samples of ``fs_hz``);
    ``stop`` None: to the end. A stretch beyond the recording's end is refused."""
    first = round((source.start_s or 0.0) * fs_hz)
    stop = None if source.duration_s is None else first + round(source.duration_s * fs_hz)
    if n_samples is not None:
        if first >= n_samples:
            raise RecordingError(source.path, f"start_s {source.start_s:g} s is past the recording's end "
                                 f"({n_samples} samples = {n_samples / fs_hz:g} s)", "start_s")
        if stop is not None and stop > n_samples:
            raise RecordingError(source.path, f"start_s + duration_s = {stop / fs_hz:g} s is past the recording's end "
                                 f"({n_samples / fs_hz:g} s)", "duration_s")
    return first, stop


def _cropped(chunks: Iterator[Chunk], source: Source, first: int, stop: int | None) -> Iterator[Chunk]:
    """The rows [first, stop) of a chunk stream (line numbers kept)."""
    position = 0
    for chunk in chunks:
        n = len(chunk)
        lo, hi = max(first - position, 0), n if stop is None else min(stop - position, n)
        if lo < hi:
            yield Chunk(chunk.first_line + lo, {c: v[lo:hi] for c, v in chunk.columns.items()})
        position += n
        if stop is not None and position >= stop:
            return
    if position <= first or (stop is not None and position < stop):
        crop_range(source, source.fs_hz or 1.0, position)  # raises: the stretch passes the end


def _scaled(chunks: Iterator[Chunk], scale: float) -> Iterator[Chunk]:
    for chunk in chunks:
        yield replace(chunk, columns={c: v * scale if c in ACCELERATIONS else v for c, v in chunk.columns.items()})


# ---- CSV dialects ----------------------------------------------------------------------------------------------------
def _is_number(text: str) -> bool:
    try:
        float(text.replace(",", "."))
        return True
    except ValueError:
        return False


def csv_dialect(source: Source) -> CsvDialect:
    """The dialect of a delimited text recording: the schema's own CSV where the header splits on commas into the
    schema's columns (and no key is given), else the delimiter that splits the first lines alike, the decimal
    comma where numbers hold one, and the key (or the file's only column, unless it is named for another role:
    :func:`~bearingrqa.experiment.sources.only_signal`)."""
    if not source.path.is_file():
        raise RecordingError(source.path, "file does not exist")
    with open(source.path, encoding="utf-8", errors="replace") as fh:
        lines = [line.rstrip("\r\n") for line in fh.read(SNIFF_BYTES).splitlines()[:50] if line.strip()]
    if not lines:
        raise RecordingError(source.path, "file is empty")
    header = lines[0]
    if source.key is None and set(REQUIRED_COLUMNS) <= {f.strip() for f in header.split(",")}:
        return SCHEMA_CSV
    data = lines[1:-1] if len(lines) > 2 else lines[1:]  # the last line read may be cut
    sep = next((d for d in DELIMITERS if header.count(d) and all(line.count(d) == header.count(d) for line in data)),
               ",")
    fields = [f.strip().strip('"') for f in header.split(sep)]
    if all(_is_number(f) for f in fields):
        raise RecordingError(source.path, f"has no header line (line 1 is {header!r}): the first line must name the "
                             "columns", line=1)
    decimal = "," if sep != "," and any(re.search(r"\d,\d", line) for line in data) else "."
    key = source.key
    if key is None and len(fields) == 1:  # one column: the signal itself, unless it is the time axis (or the like)
        key = only_signal({fields[0]: None}, source, "column", "; a recording in the CSV schema holds its signal in "
                          "column 'acc_vertical'")
    return CsvDialect(sep, decimal, key, named=source.key is not None)


# ---- the one function: chunks of any recording ---------------------------------------------------------------------
def recording_chunks(source: str | Path | Source, columns: Sequence[str] | None = None,
                     chunk_rows: int = CHUNK_ROWS) -> Iterator[Chunk]:
    """Stream a recording of any format as :class:`Chunk` s of ``chunk_rows`` rows in the schema's columns
    (``columns``: those wanted, default all), accelerations in m/s² (``scale`` applied), the stretch of
    ``start_s``/``duration_s`` only. Memory O(chunk) except for the formats loaded whole (MATLAB v4–v7.2,
    ``.npz``). Every value must be finite; errors name the file and the column and line (text) or the key and
    sample (other formats). A CSV in the schema takes :func:`~bearingrqa.experiment.recordings.iter_recording`."""
    source = recording_source(source)
    if source.format == "csv":
        chunks = iter_recording(source.path, columns, chunk_rows, csv_dialect(source))
        if source.cropped:
            chunks = _cropped(chunks, source, *crop_range(source, _csv_rate(source), None))
        yield from chunks if source.scale is None else _scaled(chunks, source.scale)
        return
    if columns is not None and "acc_vertical" not in columns:
        return  # the other formats hold the vertical acceleration only
    with open_signal(source) as signal:
        first, stop = crop_range(source, signal_rate(source, signal), signal.n_samples) if source.cropped else (0, None)
        stop = signal.n_samples if stop is None else stop
        if signal.full_scale is not None and source.scale is None:
            warnings.warn(f"{source.path}, key '{signal.key}': integer PCM read as ±1 at full scale ±"
                          f"{signal.full_scale:.0f} with no scale given: give the manifest's 'scale' (m/s² at full "
                          "scale) to read m/s²", RecordingWarning, stacklevel=2)
        chunks = _signal_chunks(source, signal, first, stop, chunk_rows)
        if source.key is None:  # a signal no key names: never a time or index vector
            chunks = refuse_axis(chunks, source.path, signal.key, lambda: signal.holds or "this signal only")
        for chunk in chunks:
            values = chunk.columns["acc_vertical"]
            if signal.full_scale is not None:
                values = (values - signal.offset) / signal.full_scale
            if source.scale is not None:
                values = values * source.scale
            yield Chunk(chunk.first_line, {"acc_vertical": values})


def _signal_chunks(source: Source, signal: Signal, first: int, stop: int, chunk_rows: int) -> Iterator[Chunk]:
    """The samples [first, stop) of a signal as they are in the file, in chunks, every one finite."""
    for lo in range(first, stop, chunk_rows):
        values = signal.read(lo, min(stop, lo + chunk_rows))
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise RecordingError(source.path, f"value is {values[bad[0]]}: NaN and inf are not allowed",
                                 key=signal.key, sample=lo + int(bad[0]) + 1)
        yield Chunk(lo + 1, {"acc_vertical": values})


def _csv_rate(source: Source) -> float:
    if source.fs_hz is None:
        raise RecordingError(source.path, "sampling rate not given (column fs_hz)", "fs_hz")
    return source.fs_hz


@dataclass
class SourceInfo:
    """The rate and the columns a recording gives, known before its samples are read."""

    fs_hz: float
    columns: list[str] = field(default_factory=list)


def source_info(source: str | Path | Source) -> SourceInfo:
    """The sampling rate (Hz) and the schema columns of a recording (the header of a CSV, the file's rate and
    key of another format), checked; no samples are read."""
    source = recording_source(source)
    if source.format == "csv":
        return SourceInfo(_csv_rate(source), recording_columns(source.path, csv_dialect(source)))
    with open_signal(source) as signal:
        rate = signal_rate(source, signal)
        if source.cropped:
            crop_range(source, rate, signal.n_samples)
    return SourceInfo(rate, ["acc_vertical"])


def scan_source(source: str | Path | Source, chunk_rows: int = CHUNK_ROWS, **checks: Any) -> RecordingInfo:
    """:func:`~bearingrqa.experiment.recordings.scan_recording` of a recording in any format (same keywords but
    the rate, which is the source's): the same checks, one streamed pass."""
    source = recording_source(source)
    info = source_info(source)
    if source.format == "csv" and csv_dialect(source) == SCHEMA_CSV and not source.cropped and source.scale is None:
        return scan_recording(source.path, info.fs_hz, chunk_rows=chunk_rows, **checks)  # the schema's fast path
    return scan_recording(source.path, info.fs_hz, chunk_rows=chunk_rows, columns=info.columns,
                          chunks=recording_chunks(source, chunk_rows=chunk_rows), **checks)


def read_recording(source: str | Path | Source, fs_hz: float | None = None, **checks: Any) -> Recording:
    """Read one whole recording of any format into memory, checked as by :func:`scan_source` (same keywords);
    ``fs_hz`` overrides the source's rate. Without a time column, ``time_s`` counts samples from ``start_s``.

    For small recordings, tests and notebooks; the workflow streams with :func:`scan_source` and
    :func:`recording_chunks` instead, so its memory does not grow with the recording.
    """
    source = recording_source(source)
    if fs_hz is not None:
        source = replace(source, fs_hz=float(fs_hz))
    parts: list[Chunk] = []
    info = scan_source(source, on_chunk=parts.append, **checks)
    columns = {c: np.concatenate([p.columns[c] for p in parts]) for c in info.columns}
    if "time_s" not in columns:
        columns["time_s"] = (source.start_s or 0.0) + np.arange(info.n_samples) / info.fs_hz
    return Recording(
        path=info.path, fs_hz=info.fs_hz, time_s=columns["time_s"], acc_vertical=columns["acc_vertical"],
        acc_horizontal=columns.get("acc_horizontal"), v_ir=columns.get("v_ir"), v_or=columns.get("v_or"),
    )

