"""The input data schema [SPEC §4, §16]: the column names of a recording, a manifest and a recording summary,
the formats read, the schema's CSV dialect, and the error every check raises.

Every problem raises :class:`RecordingError` naming the file, the column and the row (the CSV line number,
header = line 1), so a user can find and fix the cell. The cells of a text CSV are parsed here
(:func:`numeric_column`); the manifest is read by :mod:`bearingrqa.experiment.manifest`, recordings in the schema
by :mod:`bearingrqa.experiment.recordings`, recordings in other formats by :mod:`bearingrqa.experiment.readers`.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

REQUIRED_COLUMNS = ("time_s", "acc_vertical")
OPTIONAL_COLUMNS = ("acc_horizontal", "v_ir", "v_or")
MANIFEST_REQUIRED = ("bearing", "ric_um", "speed_hz", "path")
MANIFEST_NUMERIC = ("ric_um", "speed_hz", "mounted_ric_um")
# optional manifest columns that say how to read a recording (SPEC §16); the others are carried as labels
READER_COLUMNS = ("format", "key", "fs_hz", "fs_key", "scale", "start_s", "duration_s")
# the reader of each format, chosen by the `format` column or else by the file's extension
FORMATS = {
    "csv": (".csv", ".tsv", ".tab", ".txt"),  # any delimiter and decimal mark (sniffed)
    "mat": (".mat",),  # MATLAB v4-v7.2 (scipy.io.loadmat) and v7.3 (HDF5)
    "npy": (".npy",),
    "npz": (".npz",),
    "wav": (".wav",),
    "tdms": (".tdms",),  # NI TDMS
    "hdf5": (".h5", ".hdf5", ".hdf", ".he5"),
}
NOT_LABELS = (*MANIFEST_REQUIRED, *READER_COLUMNS, "mounted_ric_um", "id", "batch", "data_source")
TRUTH_PREFIX = "true_"  # manifest columns holding a generated recording's true parameters
# what recording_summary adds to a recording's manifest fields (the rest of a summary are the manifest's). The
# recorded duration is not called ``duration_s``: that is the manifest's reader column (analyse only this long),
# which a summary must keep, since the later jobs read the recording again through it.
SUMMARY_FIELDS = ("fs_hz", "n_samples", "recorded_duration_s", "measured_fs_hz", "has_horizontal",
                  "has_temperatures", "n_windows", "delta_t_c", "delta_ric_um", "operating_ric_um", "thermal_basis",
                  "t_inner_c", "t_outer_c")
# Names of columns and keys that hold something other than the signal, with what they hold: a file's only candidate
# so named (its time axis, above all) is never taken as the signal; only a manifest ``key`` naming it reads it
# [issue 30]. Names as :func:`named_role` writes them (lower case, a unit in brackets dropped, spaces and dashes as
# '_'), matched whole: CWRU's ``X097_DE_time`` is a signal.
NOT_SIGNAL_NAMES: dict[str, str] = {
    **dict.fromkeys(("time_s", "time", "times", "t", "t_s", "time_ms", "time_us", "time_ns", "timestamp",
                     "timestamps", "time_stamp", "datetime", "date", "seconds", "sec", "secs", "elapsed",
                     "elapsed_time", "elapsed_s", "relative_time", "absolute_time", "x_time", "time_axis",
                     "time_vector", "tvec"), "the time axis"),
    **dict.fromkeys(("index", "idx", "i", "n", "no", "nr", "number", "sample", "samples", "sample_index",
                     "sample_no", "sample_nr", "sample_number", "count", "counter", "step", "frame", "row"),
                    "a sample index"),
    **dict.fromkeys(("v_ir", "v_or"), "a thermistor voltage"),
    **dict.fromkeys(("temperature", "temperatures", "temp", "temperature_c", "t_ir", "t_or", "t_inner", "t_outer",
                     "t_inner_c", "t_outer_c"), "a temperature"),
    **dict.fromkeys(("acc_horizontal",), "the horizontal acceleration"),
    **dict.fromkeys(("fs", "fs_hz", "sr", "rate", "sample_rate", "sampling_rate", "sample_frequency",
                     "samplefrequency", "frequency", "freq", "f", "f_hz"), "a sampling rate or frequency axis"),
    **dict.fromkeys(("rpm", "speed", "speed_hz", "tacho", "tachometer", "keyphasor"), "the shaft speed"),
}
# A series that steps by a constant (a time or index vector) is never taken as the signal either, unless a manifest
# ``key`` names it [issue 30]: strictly monotonic over at least AXIS_MIN_SAMPLES samples, its steps equal to
# AXIS_STEP_RTOL of the step plus the rounding of values stored in single precision (AXIS_VALUE_EPS × the largest
# |value|), so a float32 time vector is caught too (bearingrqa.experiment.recordings.refuse_axis).
AXIS_MIN_SAMPLES = 8
AXIS_STEP_RTOL = 1e-6
AXIS_VALUE_EPS = 4 * float(np.finfo(np.float32).eps)
CHUNK_ROWS = 1 << 18  # rows per streamed chunk: ~10 MB of floats for five columns
RATE_TOLERANCE = 5e-3  # relative disagreement allowed between the manifest's fs_hz and the time column


class RecordingError(ValueError):
    """A manifest or recording violates the input schema."""

    def __init__(self, path: str | Path, message: str, column: str | None = None, line: int | None = None,
                 key: str | None = None, sample: int | None = None):
        where = str(path)
        if column is not None:
            where += f", column '{column}'"
        if key is not None:
            where += f", key '{key}'"
        if line is not None:
            where += f", line {line}"
        if sample is not None:
            where += f", sample {sample}"
        super().__init__(f"{where}: {message}")
        self.path, self.column, self.line, self.key, self.sample = str(path), column, line, key, sample


def named_role(name: str) -> str | None:
    """What a column or key is named for where that is not the signal (:data:`NOT_SIGNAL_NAMES`: ``'Time (s)'``,
    ``'sensors/time'``, ``'Measurement/Time'`` name the time axis), else None. Its last part (after ``/`` or ``.``)
    is matched, in lower case, a trailing unit or index in brackets dropped, spaces and dashes read as '_'."""
    text = re.sub(r"\s*[(\[{][^()\[\]{}]*[)\]}]\s*$", "", str(name).strip()).strip("/")
    last = re.split(r"[/.]", text)[-1]
    return NOT_SIGNAL_NAMES.get(re.sub(r"[\s\-]+", "_", last.strip().lower()))


def numeric_column(frame: pd.DataFrame, column: str, path: Path, *, finite: bool = True,
                   first_line: int = 2, decimal: str = ".", lines: np.ndarray | None = None) -> np.ndarray:
    """Parse a text column to float, naming the first bad cell (non-numeric, empty, NaN or inf);
    ``first_line`` is the file line of the frame's first row (``lines``: the line of every row);
    ``decimal`` the decimal mark of the cells."""
    raw = frame[column]
    text = raw if decimal == "." else raw.str.replace(decimal, ".", regex=False)
    values = pd.to_numeric(text, errors="coerce").to_numpy(dtype=float)

    def line(row: int) -> int:
        return row + first_line if lines is None else int(lines[row])

    bad_text = np.flatnonzero(np.isnan(values) & raw.notna().to_numpy() & ~raw.str.strip().str.lower().isin(
        ["nan", "-nan", "+nan"]).to_numpy())
    if bad_text.size:
        row = int(bad_text[0])
        raise RecordingError(path, f"non-numeric value {raw.iloc[row]!r}", column, line(row))
    if finite:
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            row = int(bad[0])
            shown = "empty" if pd.isna(raw.iloc[row]) else repr(raw.iloc[row])
            raise RecordingError(path, f"value is {shown}: NaN, inf and empty cells are not allowed", column,
                                 line(row))
    return values


@dataclass(frozen=True)
class CsvDialect:
    """How a delimited text recording is written: delimiter ``sep``, ``decimal`` mark and, for a file outside
    the schema, the column ``key`` that holds the vertical acceleration (then other columns are ignored, but
    ``time_s``, ``acc_horizontal``, ``v_ir`` and ``v_or`` are read as in the schema where present). ``named``:
    the manifest's ``key`` names that column (else it is the schema's ``acc_vertical`` or the file's only column),
    so it is read even where it steps by a constant like a time axis. The default is the schema's own CSV: comma,
    '.', the schema's columns."""

    sep: str = ","
    decimal: str = "."
    key: str | None = None
    named: bool = False

    def options(self) -> dict[str, Any]:
        """pandas.read_csv options beyond the schema's (none for the schema's CSV)."""
        return {} if (self.sep, self.decimal) == (",", ".") else {"sep": self.sep, "decimal": self.decimal}

    def schema_name(self, column: str) -> str:
        return "acc_vertical" if column == self.key else column

    def file_column(self, name: str) -> str:
        return self.key if name == "acc_vertical" and self.key is not None else name


SCHEMA_CSV = CsvDialect()


def text_csv_options() -> dict[str, Any]:
    return {"dtype": str, "skipinitialspace": True, "keep_default_na": False, "na_values": [""]}


def read_text_csv(path: Path, nrows: int | None = None, dialect: CsvDialect = SCHEMA_CSV) -> pd.DataFrame:
    """The CSV as text cells with stripped column names (``nrows`` 0: the header only)."""
    if not path.is_file():
        raise RecordingError(path, "file does not exist")
    try:
        frame = pd.read_csv(path, nrows=nrows, **text_csv_options(), **dialect.options())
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
                        "separated values with '.' as decimal mark; recordings listed in a manifest are read in any "
                        "dialect (bearingrqa.experiment.read_recording sniffs it), a manifest must be re-exported, "
                        f"e.g. pandas.read_csv(path, sep={delimiter!r}, decimal=',').to_csv(new_path, index=False)")
            break
    return message


def recording_format(path: str | Path, declared: str | None = None) -> str:
    """The reader's format of a recording: ``declared`` (the manifest's ``format`` cell) or from the extension;
    raises, naming the file and the formats read, for anything else."""
    if declared is not None:
        name = declared.strip().lower()
        if name in ("tsv", "txt"):
            return "csv"
        if name in ("mat73", "h5"):
            return {"mat73": "mat", "h5": "hdf5"}[name]
        if name in FORMATS:
            return name
        raise RecordingError(path, f"format {declared!r} is not read; formats: {', '.join(FORMATS)}", "format")
    suffix = Path(path).suffix.lower()
    for name, suffixes in FORMATS.items():
        if suffix in suffixes:
            return name
    read = ", ".join(f"{name} ({' '.join(suffixes)})" for name, suffixes in FORMATS.items())
    raise RecordingError(path, f"extension {suffix or '(none)'!r} is not a format that is read; formats: {read}; "
                         "name one in a 'format' column of the manifest")


def label_columns(columns: Iterable[str]) -> list[str]:
    """The label columns among a manifest's (or a recording summary's) ``columns``: every one that is neither
    the schema's, a reader's nor a truth column (``true_*``), e.g. fault size, load, condition. They are
    carried into the cube and the monitoring features."""
    return [c for c in columns if c not in NOT_LABELS and c not in SUMMARY_FIELDS and not c.startswith(TRUTH_PREFIX)]
