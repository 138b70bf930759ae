"""The signal a non-CSV source names, opened by its format [SPEC §16] (:func:`open_signal`): the NumPy, WAV and
TDMS openers here, the MATLAB and HDF5 ones in :mod:`bearingrqa.experiment.matlab_hdf5`."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np

from bearingrqa.experiment.matlab_hdf5 import open_h5, open_mat5
from bearingrqa.experiment.schema import RecordingError
from bearingrqa.experiment.sources import (
    Signal,
    Source,
    Step,
    array_signal,
    key_steps,
    listed_candidates,
    listed_names,
    only_signal,
    scalar_value,
    signal_vector,
)


# NumPy, WAV, TDMS -------------------------------------------------------------------------------------------------
def _open_npy(source: Source) -> Signal:
    array = np.load(source.path, mmap_mode="r")
    steps = key_steps(source.key, path=source.path) if source.key else [Step("")]
    return array_signal(signal_vector(array, steps[-1].column, source, source.key or source.path.name),
                         source.key or source.path.name, holds=f"one array of shape {array.shape}")


def _open_npz(source: Source) -> Signal:
    with np.load(source.path) as archive:
        arrays = {name: archive[name] for name in archive.files}
    key = source.key or only_signal({n: a.shape for n, a in arrays.items()}, source, "array")
    steps = key_steps(key, path=source.path)
    if steps[0].name not in arrays:
        raise RecordingError(source.path, f"no array {steps[0].name!r}; arrays: {listed_names(list(arrays))}", key=key)

    def scalar(name: str) -> float:
        if name not in arrays:
            raise RecordingError(source.path, f"no array {name!r}; arrays: {listed_names(list(arrays))}", key=name)
        return scalar_value(arrays[name], source, name)

    return array_signal(signal_vector(arrays[steps[0].name], steps[-1].column, source, key), key, scalar,
                        "arrays: " + listed_candidates({n: a.shape for n, a in arrays.items()}))


def _open_wav(source: Source) -> Signal:
    from scipy.io import wavfile

    try:  # the header through scipy; the samples are then read by range from the file itself
        rate, mapped = wavfile.read(source.path, mmap=True)
        dtype, shape, offset = mapped.dtype, mapped.shape, mapped.offset
        whole = None
        del mapped
    except ValueError:  # 24-bit and other layouts scipy cannot map: read whole
        rate, whole = wavfile.read(source.path)
        dtype, shape, offset = whole.dtype, whole.shape, 0
    channels = 1 if len(shape) == 1 else shape[1]
    if source.key is None and channels > 1:
        raise RecordingError(source.path, f"give a key: the file holds {channels} channels, key 1 to {channels}",
                             "key")
    key = source.key or "1"
    if not key.strip().isdigit() or not 1 <= int(key) <= channels:
        raise RecordingError(source.path, f"no channel {key!r}: the file holds {channels} channel(s), key 1 to "
                             f"{channels}", key=key)
    channel = int(key) - 1

    def read(lo: int, hi: int) -> np.ndarray:
        if whole is not None:
            block = whole[lo:hi]
        else:
            block = np.fromfile(source.path, dtype=dtype, count=(hi - lo) * channels,
                                offset=offset + lo * channels * dtype.itemsize)
        return (block.reshape(-1, channels)[:, channel] if channels > 1 else block).astype(float)

    signal = Signal(key, shape[0], read, stored_fs_hz=float(rate), stored_from="the WAV header",
                    holds=f"{channels} channel{'s' if channels > 1 else ''}, key 1 to {channels}")
    if dtype.kind in "iu":  # integer PCM: ±2^(bits−1) is full scale; unsigned (8-bit) is offset by 2^(bits−1)
        signal.full_scale = 2.0 ** (8 * dtype.itemsize - 1)
        signal.offset = signal.full_scale if dtype.kind == "u" else 0.0
    return signal


def _open_tdms(source: Source, tdms: Any) -> Signal:
    channels = {f"{group.name}/{channel.name}": channel for group in tdms.groups() for channel in group.channels()}
    if source.key is None:
        key = only_signal({name: (len(c),) for name, c in channels.items()}, source, "channel")
    else:
        key = source.key.strip("/")
        if key not in channels:
            named = [k for k in channels if k.split("/", 1)[1] == key]
            if len(named) != 1:
                why = "is in several groups" if named else "not in the file"
                raise RecordingError(source.path, f"channel {key!r} {why}; channels: {listed_names(list(channels))}",
                                     key=source.key)
            key = named[0]
    channel = channels[key]
    increment = channel.properties.get("wf_increment")

    def scalar(name: str) -> float:
        for owner in (channel, tdms[key.split("/", 1)[0]], tdms):
            if name in owner.properties:
                return scalar_value(owner.properties[name], source, name)
        raise RecordingError(source.path, f"no property {name!r} on channel {key!r}, its group or the file; channel "
                             f"properties: {listed_names(list(channel.properties))}", key=name)

    return Signal(key, len(channel), lambda lo, hi: np.asarray(channel.read_data(lo, hi - lo), dtype=float), scalar,
                  stored_fs_hz=float(f"{1.0 / float(increment):.12g}") if increment else None,
                  stored_from=f"wf_increment {increment} s of channel {key!r}" if increment else "",
                  holds="channels: " + listed_candidates({name: (len(c),) for name, c in channels.items()}))


@contextmanager
def open_signal(source: Source) -> Iterator[Signal]:
    """The signal a (non-CSV) source names, opened for reading by range; closed on leaving."""
    if not source.path.is_file():
        raise RecordingError(source.path, "file does not exist")
    try:
        if source.format in ("mat", "hdf5"):
            import h5py

            if h5py.is_hdf5(source.path):
                with h5py.File(source.path, "r") as h5file:
                    yield open_h5(source, h5file, matlab=source.format == "mat")
                return
            if source.format == "hdf5":
                raise RecordingError(source.path, "is not an HDF5 file")
            yield open_mat5(source)
        elif source.format == "tdms":
            from nptdms import TdmsFile

            with TdmsFile.open(source.path) as tdms:
                yield _open_tdms(source, tdms)
        else:
            yield {"npy": _open_npy, "npz": _open_npz, "wav": _open_wav}[source.format](source)
    except RecordingError:
        raise
    except (OSError, EOFError, KeyError, TypeError, ValueError, NotImplementedError) as err:  # not of its format
        raise RecordingError(source.path, f"cannot be read as {source.format} ({type(err).__name__}: {err})") \
            from None
