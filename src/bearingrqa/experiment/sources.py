"""Where a recording's samples are [SPEC §16]: its :class:`Source` (the manifest's reader columns), the keys that
name a signal inside a file, and the :class:`Signal` an opener (:mod:`bearingrqa.experiment.openers`) makes of it,
with the checks the openers share."""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bearingrqa.experiment.schema import RecordingError, named_role, recording_format


@dataclass(frozen=True)
class Source:
    """Where a recording's samples are and how to read them: the manifest's reader columns (SPEC §16).

    ``fs_hz`` (Hz), ``scale`` (factor to m/s²), ``start_s``/``duration_s`` (s) are None where not given."""

    path: Path
    format: str = "csv"
    key: str | None = None
    fs_hz: float | None = None
    fs_key: str | None = None
    scale: float | None = None
    start_s: float | None = None
    duration_s: float | None = None

    @classmethod
    def from_record(cls, path: str | Path, record: Mapping[str, Any] | None = None) -> Source:
        """The source of ``path`` from a manifest row or recording summary (its reader columns; the rest is
        ignored); the format from ``record['format']`` or else the extension."""
        record = record or {}
        value = {name: _given(record.get(name)) for name in ("format", "key", "fs_hz", "fs_key", "scale",
                                                            "start_s", "duration_s")}
        number = {name: None if value[name] is None else float(value[name])
                  for name in ("fs_hz", "scale", "start_s", "duration_s")}
        text = {name: None if value[name] is None else str(value[name]) for name in ("key", "fs_key")}
        return cls(Path(path), recording_format(path, value["format"]), **text, **number)

    @property
    def cropped(self) -> bool:
        return bool(self.start_s) or self.duration_s is not None


def _given(value: Any) -> Any:
    """None for a cell left empty (None, NaN, blank text)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return None
    if isinstance(value, str) and not value.strip():
        return None
    return value


def recording_source(path: str | Path | Source, record: Mapping[str, Any] | None = None) -> Source:
    """A :class:`Source` from a path (format from the extension) and optionally its manifest row or summary."""
    return path if isinstance(path, Source) else Source.from_record(path, record)


# ---- keys: variables, struct fields, struct-array elements, columns ---------------------------------------------
_STEP = re.compile(r"^(?P<name>[^()]*)(?:\((?P<index>[^()]*)\))?$")


@dataclass(frozen=True)
class Step:
    """One step of a key: a name, then optionally an element (0-based, of a struct array or cell) or a
    column (0-based, of a matrix), written 1-based in the key as in MATLAB: ``Y(7)``, ``Data(:,2)``."""

    name: str
    element: int | None = None
    column: int | None = None


def key_steps(key: str, separators: str = "./", path: str | Path = "") -> list[Step]:
    """Parse ``key`` (``bearing.gs``, ``Y(7).Data``, ``Data(:,2)``, ``group/dataset``) into steps; a malformed
    one raises :class:`RecordingError` naming the file ``path`` and the key."""
    steps = []
    for part in re.split(f"[{re.escape(separators)}]", key.strip().strip("/")):
        match = _STEP.match(part.strip())
        if not match:
            raise RecordingError(path, f"malformed key part {part!r}", key=key)
        index = (match["index"] or "").replace(" ", "")
        if not index:
            steps.append(Step(match["name"]))
        elif index.isdigit() and int(index) >= 1:
            steps.append(Step(match["name"], element=int(index) - 1))
        elif index.startswith(":,") and index[2:].isdigit() and int(index[2:]) >= 1:
            steps.append(Step(match["name"], column=int(index[2:]) - 1))
        else:
            raise RecordingError(path, f"index ({index}) in {part!r}: use (n) for an element or (:,n) for a column, "
                                 "counted from 1", key=key)
    return steps


def listed_names(names: Sequence[str], most: int = 30) -> str:
    shown = ", ".join(repr(n) for n in list(names)[:most])
    return shown + (f" and {len(names) - most} more" if len(names) > most else "") if names else "none"


# ---- signals: one array of a file, read by range -----------------------------------------------------------------
@dataclass
class Signal:
    """One signal of an opened file: ``n_samples`` values read by range (``read``, float64, the file's units),
    the key it was found under, and what the file stores beside it (its rate, the full scale of integer PCM)."""

    key: str
    n_samples: int
    read: Any  # (start, stop) -> np.ndarray
    scalar: Any = None  # fs_key -> float (a value the file stores), or None where the format stores none
    stored_fs_hz: float | None = None
    stored_from: str = ""
    full_scale: float | None = None  # integer PCM: the value that maps to 1
    offset: float = 0.0  # unsigned PCM: the value that maps to 0
    holds: str = ""  # what the file holds, for a refusal: "arrays: 'time' (2000,)", "1 channel"


def signal_vector(array: np.ndarray, step_column: int | None, source: Source, key: str) -> np.ndarray:
    """A numeric array as one signal: a vector (singleton axes dropped), or column ``step_column`` of a matrix."""
    array = np.asarray(array)
    if array.dtype.kind not in "biuf":
        raise RecordingError(source.path, f"holds {array.dtype} values, not numbers", key=key)
    if step_column is not None:
        if array.ndim != 2 or step_column >= array.shape[1]:
            raise RecordingError(source.path, f"column {step_column + 1} asked of an array of shape {array.shape}",
                                 key=key)
        return array[:, step_column]
    squeezed = array.squeeze()
    if squeezed.ndim != 1:
        raise RecordingError(source.path, f"holds an array of shape {array.shape}, not one signal; pick a column "
                             f"with (:,n), e.g. key '{key}(:,1)'", key=key)
    return squeezed


def array_signal(values: np.ndarray, key: str, scalar: Any = None, holds: str = "") -> Signal:
    values = np.asarray(values)
    return Signal(key, len(values), lambda lo, hi: np.asarray(values[lo:hi], dtype=float), scalar, holds=holds)


def listed_candidates(candidates: Mapping[str, tuple[int, ...] | None]) -> str:
    """Candidates (name: shape, None where not known) as a refusal lists them: ``'time' (2000,), 'fs' ()``."""
    return ", ".join(f"{name!r}" + ("" if shape is None else f" {shape}")
                     for name, shape in candidates.items()) or "none"


def only_signal(candidates: Mapping[str, tuple[int, ...] | None], source: Source, what: str, hint: str = "") -> str:
    """The one candidate (name: shape; None: length not known, a CSV column) holding more than one value: the signal
    of a file that needs no key. Never one named for another role (its time axis above all:
    :data:`~bearingrqa.experiment.schema.NOT_SIGNAL_NAMES`), which only a manifest key naming it reads; ``hint``
    is added to that refusal."""
    signals = [name for name, shape in candidates.items() if shape is None or math.prod(shape) > 1]
    listed = listed_candidates(candidates)
    if len(signals) == 1:
        role = named_role(signals[0])
        if role is None:
            return signals[0]
        raise RecordingError(source.path, f"give a key: the only {what} that could be the signal, {signals[0]!r}, is "
                             f"named as {role}, never taken as the signal; {what}s: {listed}{hint}; key "
                             f"{signals[0]!r} reads it as the signal all the same", "key")
    raise RecordingError(source.path, f"give a key: the file holds {len(signals)} {what}s of more than one value; "
                         f"{what}s: {listed}", "key")


def scalar_value(value: Any, source: Source, key: str) -> float:
    array = np.asarray(value)
    if array.dtype.kind not in "biuf" or array.size != 1:
        raise RecordingError(source.path, f"is not a single number (shape {array.shape}, {array.dtype})", key=key)
    return float(array.reshape(()))
