"""Input schema [SPEC §4]: every bad input gets an error naming the file, the column and the line."""

import numpy as np
import pandas as pd
import pytest

from bearingrqa.recordings import RecordingError, read_manifest, read_recording

FS = 1562.5


def write_recording(path, n=3200, fs=FS, **columns):
    t = np.arange(n) / fs
    frame = pd.DataFrame({"time_s": t, "acc_vertical": np.sin(2 * np.pi * 30 * t)})
    for name, value in columns.items():
        frame[name] = value
    frame.to_csv(path, index=False)
    return path


def write_manifest(tmp_path, rows, columns=("bearing", "ric_um", "speed_hz", "path")):
    path = tmp_path / "manifest.csv"
    pd.DataFrame(rows, columns=list(columns)).to_csv(path, index=False)
    return path


def test_good_manifest_and_recording(tmp_path):
    write_recording(tmp_path / "r1.csv", v_ir=2.6, v_or=2.5)
    manifest = read_manifest(write_manifest(tmp_path, [["B01", 8, 30, "r1.csv"]]))
    assert manifest.loc[0, "fs_hz"] == FS and manifest.loc[0, "path"].endswith("r1.csv")
    rec = read_recording(manifest.loc[0, "path"], FS, min_samples=3000, supply_voltage_v=5.0)
    assert rec.has_temperatures and len(rec.acc_vertical) == 3200


def test_missing_and_extra_columns(tmp_path):
    path = tmp_path / "r.csv"
    pd.DataFrame({"time_s": [0.0, 1 / FS], "acc_vert": [0.0, 1.0]}).to_csv(path, index=False)
    with pytest.raises(RecordingError, match=r"r\.csv, column 'acc_vertical'.*missing required"):
        read_recording(path, FS)
    write_recording(path, temperature=1.0)
    with pytest.raises(RecordingError, match=r"column 'temperature'.*unexpected"):
        read_recording(path, FS)


def test_non_numeric_cell_names_line(tmp_path):
    path = write_recording(tmp_path / "r.csv")
    lines = path.read_text().splitlines()
    lines[11] = lines[11].split(",")[0] + ",abc"  # line 12 of the file = data row 11
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(RecordingError, match=r"column 'acc_vertical', line 12: non-numeric value 'abc'"):
        read_recording(path, FS)


@pytest.mark.parametrize("bad", ["nan", "inf", ""])
def test_nan_inf_and_empty(tmp_path, bad):
    path = write_recording(tmp_path / "r.csv")
    lines = path.read_text().splitlines()
    lines[5] = lines[5].split(",")[0] + "," + bad
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(RecordingError, match=r"column 'acc_vertical', line 6: value is"):
        read_recording(path, FS)


def test_time_not_increasing(tmp_path):
    path = tmp_path / "r.csv"
    t = np.arange(3200) / FS
    t[100] = t[99]
    pd.DataFrame({"time_s": t, "acc_vertical": np.zeros(3200)}).to_csv(path, index=False)
    with pytest.raises(RecordingError, match=r"column 'time_s', line 102: time not strictly increasing"):
        read_recording(path, FS)


def test_rate_disagrees_with_manifest(tmp_path):
    path = write_recording(tmp_path / "r.csv", fs=2000.0)
    with pytest.raises(RecordingError, match=r"sampling rate.*2000 Hz.*manifest says 1562.5"):
        read_recording(path, FS)


def test_shorter_than_window(tmp_path):
    path = write_recording(tmp_path / "r.csv", n=2999)
    with pytest.raises(RecordingError, match="shorter than one window"):
        read_recording(path, FS, min_samples=3000)
    # at 20 kHz a window of 3000 samples at 1562.5 Hz needs 38 400 raw samples
    path = write_recording(tmp_path / "r20k.csv", n=38_000, fs=20_000.0)
    with pytest.raises(RecordingError, match="38400 samples at 20000 Hz"):
        read_recording(path, 20_000.0, min_samples=3000, analysis_rate_hz=FS)


def test_lone_thermistor_and_voltage_range(tmp_path):
    path = write_recording(tmp_path / "r.csv", v_ir=2.5)
    with pytest.raises(RecordingError, match="column 'v_ir'.*pairs"):
        read_recording(path, FS)
    path = write_recording(tmp_path / "r.csv", v_ir=5.5, v_or=2.5)
    with pytest.raises(RecordingError, match=r"column 'v_ir', line 2: divider voltage 5.5 V outside"):
        read_recording(path, FS, supply_voltage_v=5.0)


def test_malformed_and_empty_csv(tmp_path):
    path = tmp_path / "r.csv"
    path.write_text("time_s,acc_vertical\n0,1\n0.1,2,3,4\n")
    with pytest.raises(RecordingError, match="malformed CSV"):
        read_recording(path, FS)
    path.write_text("")
    with pytest.raises(RecordingError, match="empty"):
        read_recording(path, FS)


def test_manifest_problems(tmp_path):
    write_recording(tmp_path / "r1.csv")
    with pytest.raises(RecordingError, match=r"manifest\.csv: missing required column\(s\) \['path'\]"):
        read_manifest(write_manifest(tmp_path, [["B01", 8, 30]], columns=("bearing", "ric_um", "speed_hz")))
    with pytest.raises(RecordingError, match=r"line 3: duplicate recording .*first listed on line 2"):
        read_manifest(write_manifest(tmp_path, [["B01", 8, 30, "r1.csv"], ["B01", 8.0, 30, "r1.csv"]]))
    with pytest.raises(RecordingError, match=r"column 'path', line 3: listed file .*r2\.csv does not exist"):
        read_manifest(write_manifest(tmp_path, [["B01", 8, 30, "r1.csv"], ["B01", 16, 30, "r2.csv"]]))
    with pytest.raises(RecordingError, match=r"column 'ric_um', line 2: missing value"):
        read_manifest(write_manifest(tmp_path, [["B01", None, 30, "r1.csv"]]))
    with pytest.raises(RecordingError, match=r"column 'speed_hz', line 2: non-numeric value 'fast'"):
        read_manifest(write_manifest(tmp_path, [["B01", 8, "fast", "r1.csv"]]))
    with pytest.raises(RecordingError, match="does not exist"):
        read_manifest(tmp_path / "nope.csv")
