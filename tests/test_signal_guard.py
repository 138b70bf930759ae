"""A recording without its signal is refused, never analysed (issue 30, item 4): in every reader, a file's only
candidate is never taken as the signal where it is named for another role (its time axis above all) or steps by a
constant like a time or index vector; the refusal names the file, what it holds and the manifest's ``key``, and
a key naming the series reads it all the same. A real recording (a sine in noise) is read by every reader."""

import re

import h5py
import numpy as np
import pandas as pd
import pytest
import scipy.io
from nptdms import ChannelObject, TdmsWriter
from scipy.io import wavfile
from test_formats import write_mat73  # the one MATLAB v7.3 writer of the tests

from bearingrqa.experiment import RecordingError, read_recording, recording_chunks, recording_source
from bearingrqa.experiment.schema import NOT_SIGNAL_NAMES, named_role

FS = 1000.0
N = 2000
TIME = np.arange(N) / FS


def vibration(seed=0):
    """A real recording: a sine in noise, float32 numbers (every format holds them exactly)."""
    noise = np.random.default_rng(seed).normal(size=N)
    return (np.sin(2 * np.pi * 30 * TIME) + 0.3 * noise).astype(np.float32).astype(float)


def write_csv(path, columns, sep=",", decimal="."):
    text = pd.DataFrame(columns).to_csv(index=False, sep=sep, float_format="%.17g")
    path.write_text(text if decimal == "." else text.replace(".", decimal))


def write_h5(path, **datasets):
    with h5py.File(path, "w") as f:
        for name, value in datasets.items():
            f.create_dataset(name, data=value)


def write_tdms(path, channel, values, increment=None):
    properties = {"wf_increment": increment} if increment else {}
    with TdmsWriter(path) as writer:
        writer.write_segment([ChannelObject("Measurement", channel, values, properties=properties)])


def refused(path, fields=None):
    """The message of the refusal of ``path`` (with manifest ``fields``), read through the workflow's readers."""
    source = recording_source(path, {"fs_hz": FS, **(fields or {})})
    with pytest.raises(RecordingError) as err:
        read_recording(source)
    with pytest.raises(RecordingError) as streamed:  # the streamed reader refuses it too
        for _ in recording_chunks(source, chunk_rows=300):
            pass
    assert str(streamed.value) == str(err.value)
    return str(err.value)


def assert_named(message, path, what, name, role="the time axis"):
    """The refusal of a file whose only candidate is named for another role: the file, the role, what the file
    holds, the key."""
    assert message.startswith(f"{path}, column 'key': give a key: the only {what} that could be the signal, "
                              f"{name!r}, is named as {role}, never taken as the signal; {what}s: {name!r}"), message
    assert message.endswith(f"key {name!r} reads it as the signal all the same"), message


def assert_ramp(message, path, key, holds):
    """The refusal of a signal that steps by a constant: the file, the steps, what the file holds, the key."""
    assert message.startswith(f"{path}, column 'key': give a key: the signal {key!r} steps by a constant "), message
    assert re.search(r"over all its \d+ samples .*a time or sample-index axis, never taken as the signal", message)
    assert f"; the file holds {holds}; key {key!r} reads it as the signal all the same" in message, message


# ---- named for another role ------------------------------------------------------------------------------------
def test_a_schema_csv_with_only_time_s_is_refused(tmp_path):
    path = tmp_path / "time_only.csv"
    write_csv(path, {"time_s": TIME})
    message = refused(path)
    assert_named(message, path, "column", "time_s")
    assert "holds its signal in column 'acc_vertical'" in message


def test_a_semicolon_csv_with_only_a_time_column_is_refused(tmp_path):
    path = tmp_path / "lab_export.csv"
    write_csv(path, {"Time (s)": TIME}, sep=";", decimal=",")
    assert_named(refused(path), path, "column", "Time (s)")


def test_an_npz_with_only_a_time_array_is_refused(tmp_path):
    path = tmp_path / "arrays.npz"
    np.savez(path, time=TIME, fs=np.array(FS))
    assert_named(refused(path), path, "array", "time")


def test_a_mat_v5_with_only_t_is_refused(tmp_path):
    path = tmp_path / "record.mat"
    scipy.io.savemat(path, {"t": TIME[:, None]})
    assert_named(refused(path), path, "numeric variable", "t")


def test_a_mat_v73_with_only_time_is_refused(tmp_path):
    path = tmp_path / "v73.mat"
    write_mat73(path, time=TIME)
    assert_named(refused(path), path, "dataset", "time")


def test_an_hdf5_with_only_time_is_refused(tmp_path):
    path = tmp_path / "daq.h5"
    write_h5(path, **{"sensors/time": TIME})
    assert_named(refused(path), path, "dataset", "sensors/time")


def test_a_tdms_with_only_a_time_channel_is_refused(tmp_path):
    path = tmp_path / "lab.tdms"
    write_tdms(path, "Time", TIME)
    assert_named(refused(path), path, "channel", "Measurement/Time")


@pytest.mark.parametrize("fmt, name, role", [
    ("csv", "timestamp", "the time axis"), ("npz", "v_ir", "a thermistor voltage"),
    ("tdms", "Temperature", "a temperature"), ("hdf5", "sample_index", "a sample index"),
])
def test_a_candidate_named_for_another_role_is_refused_whatever_it_holds(tmp_path, fmt, name, role):
    """Not a ramp (a sine in noise), yet named for another role: the name alone refuses it."""
    x = vibration()
    path = tmp_path / f"named.{ {'hdf5': 'h5'}.get(fmt, fmt)}"
    {"csv": lambda: write_csv(path, {name: x}), "npz": lambda: np.savez(path, **{name: x}),
     "tdms": lambda: write_tdms(path, name, x), "hdf5": lambda: write_h5(path, **{name: x})}[fmt]()
    what = {"csv": "column", "npz": "array", "tdms": "channel", "hdf5": "dataset"}[fmt]
    key = f"Measurement/{name}" if fmt == "tdms" else name
    assert_named(refused(path), path, what, key, role)


def test_names_are_matched_whole_with_units_and_paths_dropped():
    assert named_role("Time (s)") == named_role("time[s]") == named_role("sensors/time") == "the time axis"
    assert named_role("Measurement/Time") == named_role("time_s") == NOT_SIGNAL_NAMES["t"] == "the time axis"
    for signal in ("X097_DE_time", "acc", "acc_vertical", "bearing.gs", "Accelerometer", "vibration_1", "Data"):
        assert named_role(signal) is None, signal


# ---- a series stepping by a constant ---------------------------------------------------------------------------
def test_an_npy_of_a_linear_ramp_is_refused(tmp_path):
    path = tmp_path / "ramp.npy"
    np.save(path, TIME)
    assert_ramp(refused(path), path, "ramp.npy", "one array of shape (2000,)")


def test_a_wav_whose_only_channel_is_a_ramp_is_refused(tmp_path):
    path = tmp_path / "ramp.wav"
    wavfile.write(path, int(FS), TIME.astype(np.float32))  # single precision: steps equal to its rounding
    assert_ramp(refused(path), path, "1", "1 channel, key 1 to 1")


def test_a_schema_csv_whose_acc_vertical_is_its_time_axis_is_refused(tmp_path):
    path = tmp_path / "copied.csv"
    write_csv(path, {"time_s": TIME, "acc_vertical": TIME})
    assert_ramp(refused(path), path, "acc_vertical", "columns: 'time_s', 'acc_vertical'")


def test_a_csv_whose_only_column_is_an_index_is_refused(tmp_path):
    path = tmp_path / "one_column.csv"
    write_csv(path, {"x": np.arange(N, 0, -1)})  # counting down steps by a constant too
    assert_ramp(refused(path), path, "x", "columns: 'x'")


@pytest.mark.parametrize("fmt", ["hdf5", "mat73", "mat", "npz", "tdms"])
def test_a_ramp_under_a_signal_name_is_refused_in_every_keyed_format(tmp_path, fmt):
    ramp = 3 + 0.25 * np.arange(N)
    path = tmp_path / f"acc.{ {'hdf5': 'h5', 'mat73': 'mat'}.get(fmt, fmt)}"
    {"hdf5": lambda: write_h5(path, acc=ramp), "mat73": lambda: write_mat73(path, acc=ramp),
     "mat": lambda: scipy.io.savemat(path, {"acc": ramp[:, None]}), "npz": lambda: np.savez(path, acc=ramp),
     "tdms": lambda: write_tdms(path, "acc", ramp)}[fmt]()
    key = "Measurement/acc" if fmt == "tdms" else "acc"
    holds = {"hdf5": "datasets: 'acc' (2000,)", "mat73": "datasets: 'acc' (1, 2000)",
             "mat": "variables: 'acc' (2000, 1)", "npz": "arrays: 'acc' (2000,)",
             "tdms": "channels: 'Measurement/acc' (2000,)"}[fmt]
    assert_ramp(refused(path), path, key, holds)


# ---- what is still read ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("fmt, fields", [
    ("csv", {"key": "time_s"}), ("npy", {"key": "ramp"}), ("npz", {"key": "time"}), ("mat", {"key": "t"}),
    ("hdf5", {"key": "sensors/time"}), ("wav", {"key": "1"}), ("tdms", {"key": "Time"}),
    ("schema", {"key": "acc_vertical"}),
])
def test_a_key_naming_a_ramp_reads_it(tmp_path, fmt, fields):
    """The user said so: a key naming a time axis (or any ramp) reads it as the signal."""
    path = tmp_path / f"ramp.{ {'hdf5': 'h5', 'schema': 'csv'}.get(fmt, fmt)}"
    {"csv": lambda: write_csv(path, {"time_s": TIME}), "npy": lambda: np.save(path, TIME),
     "npz": lambda: np.savez(path, time=TIME), "mat": lambda: scipy.io.savemat(path, {"t": TIME[:, None]}),
     "hdf5": lambda: write_h5(path, **{"sensors/time": TIME}), "wav": lambda: wavfile.write(path, int(FS), TIME),
     "tdms": lambda: write_tdms(path, "Time", TIME),
     "schema": lambda: write_csv(path, {"time_s": TIME, "acc_vertical": TIME})}[fmt]()
    rec = read_recording(recording_source(path, {"fs_hz": FS, **fields}))
    np.testing.assert_array_equal(rec.acc_vertical, TIME)


@pytest.mark.parametrize("fmt", ["schema", "semicolon", "one_column", "npy", "npz", "mat", "mat73", "hdf5",
                                 "wav", "tdms"])
def test_a_real_recording_is_read_by_every_reader_without_a_key(tmp_path, fmt):
    x = vibration()
    suffix = {"schema": "csv", "semicolon": "csv", "one_column": "csv", "mat73": "mat", "hdf5": "h5"}.get(fmt, fmt)
    path = tmp_path / f"real.{suffix}"
    {"schema": lambda: write_csv(path, {"time_s": TIME, "acc_vertical": x}),
     "semicolon": lambda: write_csv(path, {"time_s": TIME, "acc_vertical": x}, sep=";", decimal=","),
     "one_column": lambda: write_csv(path, {"Accelerometer (m/s2)": x}),
     "npy": lambda: np.save(path, x), "npz": lambda: np.savez(path, acc=x, fs=np.array(FS)),
     "mat": lambda: scipy.io.savemat(path, {"X097_DE_time": x[:, None], "X097RPM": 1796}),
     "mat73": lambda: write_mat73(path, Data=x, SampleFrequency=FS),
     "hdf5": lambda: write_h5(path, **{"sensors/acc": x}),
     "wav": lambda: wavfile.write(path, int(FS), x.astype(np.float32)),
     "tdms": lambda: write_tdms(path, "Accelerometer", x, 1.0 / FS)}[fmt]()
    rec = read_recording(recording_source(path, {"fs_hz": FS}))
    np.testing.assert_allclose(rec.acc_vertical, x, rtol=1e-15, atol=1e-15)
