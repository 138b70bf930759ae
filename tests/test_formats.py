"""Recordings in their native formats (SPEC §16, issue 23): every format, written here with its own writer, gives
through the real workflow the windows of the same samples written in the CSV schema; every bad case is refused
naming the file and the key (or column and line), leaving no cube; manifest labels reach the cube and the
monitoring features, where monitoring.target and monitoring.group can name them."""

import warnings

import h5py
import numpy as np
import pandas as pd
import pytest
import scipy.io
import xarray as xr
import yaml
from nptdms import ChannelObject, TdmsWriter
from scipy.io import wavfile
from snakemake_runs import checkout, snakemake

from bearingrqa.experiment import (
    RecordingError,
    RecordingWarning,
    Source,
    read_manifest,
    read_recording,
    read_summaries,
    recording_chunks,
    recording_file,
    recording_source,
    scan_source,
)
from bearingrqa.experiment.rig import recording_csv_text

FS = 6250.0  # Hz: 4 s give 6250 samples at 1562.5 Hz, two 3000-sample windows
SECONDS = 4.0
G = 9.80665
PCM_SCALE = 50.0  # m/s² at full scale of the 16-bit WAV


def samples(fs=FS, seed=0):
    """A vibration-like float64 series whose values are float32 numbers (so every format holds them exactly)."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(SECONDS * fs)) / fs
    x = np.sin(2 * np.pi * 30 * t) + 0.4 * np.sin(2 * np.pi * 153.5 * t + 1) + 0.2 * rng.normal(size=t.size)
    return x.astype(np.float32).astype(float)


def write_schema_csv(path, values, fs):
    """The CSV schema with 17 significant digits: the float64 values read back exactly."""
    path.write_text(recording_csv_text(pd.DataFrame({"time_s": np.arange(len(values)) / fs, "acc_vertical": values}),
                                       digits=17))


def write_semicolon_csv(path, values, fs):
    """A European lab export: ';' between fields, decimal commas."""
    text = recording_csv_text(pd.DataFrame({"time_s": np.arange(len(values)) / fs, "acc_vertical": values}), 17)
    path.write_text(text.replace(",", ";").replace(".", ","))


def write_mat73(path, **variables):
    """A MATLAB v7.3 file as MATLAB writes one: HDF5 behind a 512-byte user block with the MAT header, arrays
    column-major (an N×1 vector is stored 1×N), each with its MATLAB_class."""
    with h5py.File(path, "w", userblock_size=512) as f:
        for name, value in variables.items():
            f.create_dataset(name, data=np.atleast_2d(value)).attrs["MATLAB_class"] = np.bytes_("double")
    header = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: Mon Jan  1 00:00:00 2024 HDF5 schema 1.00 ."
    with open(path, "r+b") as fh:
        fh.write(header.ljust(116) + b"\0" * 8 + b"\x00\x02IM")


def write_tdms(path, values, fs):
    with TdmsWriter(path) as writer:
        writer.write_segment([ChannelObject("Measurement", "Accelerometer", values,
                                            properties={"wf_increment": 1.0 / fs, "unit_string": "m/s^2"})])


FS_TDMS = 48_828.0  # a common NI DAQ rate: no small ratio to 1562.5 Hz, so the any-ratio resampler


def data_set(data):
    """Every format beside its reference in the CSV schema: manifest rows (native under bearing N, references
    under bearing R) and {native ric: reference ric}."""
    x, x_tdms = samples(), samples(FS_TDMS, seed=1)
    codes = np.round(np.clip(samples(seed=2), -3, 3) / 3 * 32000).astype(np.int16)
    write_schema_csv(data / "ref_plain.csv", x, FS)
    write_schema_csv(data / "ref_g.csv", x * G, FS)  # what the reader computes: samples in g × 9.80665
    write_schema_csv(data / "ref_pcm.csv", codes / 32768.0 * PCM_SCALE, FS)
    write_schema_csv(data / "ref_tdms.csv", x_tdms, FS_TDMS)
    scipy.io.savemat(data / "mfpt.mat", {"bearing": {"gs": x[:, None], "sr": FS, "rate": 25.0, "load": 270.0}})
    scipy.io.savemat(data / "cwru.mat", {"X097_DE_time": x[:, None], "X097_FE_time": -x[:, None], "X097RPM": 1796})
    write_mat73(data / "v73.mat", Data=x, SampleFrequency=FS)
    np.save(data / "plain.npy", x)
    np.savez(data / "arrays.npz", acc=x, fs=np.array(FS))
    wavfile.write(data / "pcm16.wav", int(FS), codes)
    wavfile.write(data / "float.wav", int(FS), x.astype(np.float32))
    write_tdms(data / "lab.tdms", x_tdms, FS_TDMS)
    with h5py.File(data / "daq.h5", "w") as f:
        f.create_dataset("sensors/acc", data=x, chunks=(4096,)).attrs["fs"] = FS
    write_semicolon_csv(data / "lab_export.csv", x, FS)
    # (file, reference, manifest fields); the reference rows get the same fields but the reader's
    native = [
        ("mfpt.mat", "ref_g.csv", {"key": "bearing.gs", "fs_key": "bearing.sr", "scale": G}),
        ("cwru.mat", "ref_plain.csv", {"key": "X097_DE_time", "fs_hz": FS}),
        ("v73.mat", "ref_plain.csv", {"key": "Data", "fs_key": "SampleFrequency"}),
        ("plain.npy", "ref_plain.csv", {"fs_hz": FS}),
        ("arrays.npz", "ref_plain.csv", {"key": "acc", "fs_key": "fs"}),
        ("pcm16.wav", "ref_pcm.csv", {"scale": PCM_SCALE}),
        ("float.wav", "ref_plain.csv", {}),
        ("lab.tdms", "ref_tdms.csv", {"key": "Measurement/Accelerometer"}),
        ("daq.h5", "ref_plain.csv", {"key": "sensors/acc", "fs_key": "fs"}),
        ("lab_export.csv", "ref_plain.csv", {"fs_hz": FS}),
    ]
    references = sorted({ref for _, ref, _ in native})
    ref_ric = {ref: 100.0 + k for k, ref in enumerate(references)}
    rows = [{"bearing": "R", "ric_um": ref_ric[ref], "speed_hz": 30, "path": ref,
             "fs_hz": FS_TDMS if ref == "ref_tdms.csv" else FS} for ref in references]
    pairs = {}
    for k, (file, ref, fields) in enumerate(native):
        rows.append({"bearing": "N", "ric_um": 1.0 + k, "speed_hz": 30, "path": file, **fields})
        pairs[1.0 + k] = ref_ric[ref]
    frame = pd.DataFrame(rows)
    frame["fault"] = ["inner" if k % 2 else "outer" for k in range(len(frame))]  # labels: any extra column
    frame["load_hp"] = [float(k % 4) for k in range(len(frame))]
    frame.to_csv(data / "manifest.csv", index=False)
    return frame, pairs


def _snakemake(args, cwd, timeout=600):
    return snakemake(args, cwd, timeout)


def _scratch(repo, root):
    checkout(root, ("Snakefile", "workflow", "config"))
    (root / "data").mkdir()


@pytest.fixture(scope="module")
def every_format(repo, tmp_path_factory):
    """One real workflow run over a manifest with one recording per format and its schema-CSV reference."""
    root = tmp_path_factory.mktemp("formats")
    _scratch(repo, root)
    frame, pairs = data_set(root / "data")
    cfg = {"experiment": {"manifest": "data/manifest.csv"},
           "monitoring": {"target": "load_hp", "group": "fault", "classes": None, "normal_class": None,
                          "bootstrap": 20, "importance_repeats": 2}}
    (root / "config" / "formats.yaml").write_text(yaml.safe_dump(cfg))
    proc = _snakemake(["results/rqa/experiment.nc", "results/monitoring/scores.csv", "-j2", "--configfile",
                       "config/test.yaml", "config/formats.yaml"], root)
    assert proc.returncode == 0, proc.stderr[-4000:]
    return root, frame, pairs


def _rec(bearing, ric):
    return f"{bearing}_ric{ric:04.1f}um_30Hz".replace(".0um", "um")


def test_every_format_gives_the_windows_of_its_csv_twin(every_format):
    root, _, pairs = every_format
    for native_ric, ref_ric in pairs.items():
        with xr.open_dataset(recording_file(root / "results/windows/N", _rec("N", native_ric))) as got, \
                xr.open_dataset(recording_file(root / "results/windows/R", _rec("R", ref_ric))) as want:
            assert got.sizes["window"] == 2
            for name in ("tau", "m", "embedding_method", "meta_n_samples", "meta_n_windows"):
                assert got.attrs[name] == want.attrs[name], (native_ric, name)
            xr.testing.assert_identical(got.drop_attrs(), want.drop_attrs())


def test_labels_reach_the_cube_and_the_features(every_format):
    root, frame, _ = every_format
    cube = xr.open_dataset(root / "results/rqa/experiment.nc")
    for _, row in frame.iterrows():
        at = {"bearing": row["bearing"], "ric": row["ric_um"], "speed": 30.0}
        assert cube["fault"].sel(at).item() == row["fault"]
        assert cube["load_hp"].sel(at).item() == row["load_hp"]
    assert "fault" in cube.coords and "format" not in cube.coords and "key" not in cube.coords
    features = pd.read_csv(root / "results/monitoring/features.csv")
    assert sorted(zip(features["fault"], features["load_hp"], strict=True)) == \
        sorted(zip(frame["fault"], frame["load_hp"], strict=True))
    scores = pd.read_csv(root / "results/monitoring/scores.csv")
    regression = scores[scores["column"] == "load_hp"]  # monitoring.target and .group name the labels
    assert len(regression) and (regression["status"] == "ok").all() and (regression["n_groups"] == 2).all()


def test_the_rate_comes_from_the_file_where_it_is_stored(every_format):
    root, _, pairs = every_format
    summaries = read_summaries([root / "results/data/validated/N.json"])
    assert summaries[_rec("N", 8.0)]["fs_hz"] == FS_TDMS  # lab.tdms: 1 / wf_increment
    assert summaries[_rec("N", 1.0)]["fs_hz"] == FS  # mfpt.mat: bearing.sr
    assert summaries[_rec("N", 6.0)]["fs_hz"] == FS  # pcm16.wav: its header
    assert np.isnan(summaries[_rec("N", 1.0)]["measured_fs_hz"])  # no time column


# ---- the readers one by one ---------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def files(tmp_path_factory):
    data = tmp_path_factory.mktemp("files")
    frame, _ = data_set(data)
    return data, frame


def source(data, frame, name):
    row = frame[frame["path"] == name].iloc[0].to_dict()
    return recording_source(data / name, row)


@pytest.mark.parametrize("name, reference", [("mfpt.mat", "ref_g.csv"), ("v73.mat", "ref_plain.csv"),
                                             ("arrays.npz", "ref_plain.csv"), ("daq.h5", "ref_plain.csv"),
                                             ("pcm16.wav", "ref_pcm.csv"), ("lab_export.csv", "ref_plain.csv")])
def test_read_recording_of_every_format_equals_its_reference(files, name, reference):
    data, frame = files
    got = read_recording(source(data, frame, name))
    want = read_recording(data / reference, FS)
    assert got.fs_hz == FS
    np.testing.assert_array_equal(got.acc_vertical, want.acc_vertical)


def test_chunks_of_a_tdms_and_an_hdf5_file_reassemble_it(files):
    data, frame = files
    for name in ("lab.tdms", "daq.h5", "pcm16.wav"):
        src = source(data, frame, name)
        whole = read_recording(src).acc_vertical
        chunks = list(recording_chunks(src, chunk_rows=1000))
        assert [c.first_line for c in chunks[:2]] == [1, 1001]
        np.testing.assert_array_equal(np.concatenate([c.columns["acc_vertical"] for c in chunks]), whole)


def test_a_stretch_is_cut_in_samples_of_the_rate(files):
    data, frame = files
    whole = read_recording(source(data, frame, "arrays.npz")).acc_vertical
    cut = Source(data / "arrays.npz", "npz", key="acc", fs_key="fs", start_s=0.5, duration_s=2.0)
    np.testing.assert_array_equal(read_recording(cut).acc_vertical, whole[3125:3125 + 12500])
    csv = read_recording(Source(data / "ref_plain.csv", "csv", fs_hz=FS, start_s=0.5, duration_s=2.0))
    np.testing.assert_array_equal(csv.acc_vertical, whole[3125:3125 + 12500])
    assert csv.time_s[0] == pytest.approx(0.5)


def test_integer_pcm_without_scale_warns_naming_the_full_scale(files):
    data, _ = files
    with pytest.warns(RecordingWarning, match=r"pcm16\.wav.*full scale ±32768"):
        rec = read_recording(Source(data / "pcm16.wav", "wav"))
    assert np.abs(rec.acc_vertical).max() <= 1.0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        read_recording(Source(data / "pcm16.wav", "wav", scale=PCM_SCALE))


@pytest.mark.parametrize("name, fields, message", [
    ("cwru.mat", {"key": "X097_BA_time"}, r"cwru\.mat, key 'X097_BA_time': no variable 'X097_BA_time'; variables: "
     r"'X097_DE_time', 'X097_FE_time', 'X097RPM'"),
    ("cwru.mat", {"fs_hz": FS}, r"cwru\.mat, column 'key': give a key: the file holds 2 numeric variables.*"
     r"'X097_DE_time' \(.*\), 'X097_FE_time'"),
    ("mfpt.mat", {"key": "bearing.gz", "fs_key": "bearing.sr"}, r"key 'bearing\.gz': struct 'bearing' has no field "
     r"'gz'; fields: 'gs', 'sr', 'rate', 'load'"),
    ("mfpt.mat", {"key": "bearing.gs.x", "fs_key": "bearing.sr"}, r"key 'bearing\.gs\.x': 'bearing\.gs' is not a "
     r"struct"),
    ("mfpt.mat", {"key": "bearing", "fs_key": "bearing.sr"}, r"key 'bearing': 'bearing' is a struct; name one of its "
     r"fields: 'gs', 'sr'"),
    ("mfpt.mat", {"key": "bearing.gs"}, r"mfpt\.mat, column 'fs_hz/fs_key': sampling rate neither given \(column "
     r"fs_hz\) nor stored \(column fs_key"),
    ("mfpt.mat", {"key": "bearing.gs", "fs_key": "bearing.fs"}, r"key 'bearing\.fs': struct 'bearing' has no field"),
    ("v73.mat", {"key": "Dta", "fs_key": "SampleFrequency"}, r"v73\.mat, key 'Dta': the file has no member 'Dta'; "
     r"members: 'Data', 'SampleFrequency'"),
    ("arrays.npz", {"key": "acc_x", "fs_hz": FS}, r"arrays\.npz, key 'acc_x': no array 'acc_x'; arrays: 'acc', 'fs'"),
    ("daq.h5", {"key": "sensors/ac", "fs_hz": FS}, r"daq\.h5, key 'sensors/ac': group '/sensors' has no member 'ac'; "
     r"members: 'acc'"),
    ("daq.h5", {"key": "sensors/acc", "fs_key": "rate"}, r"key 'rate': no attribute 'rate' on the signal's dataset"),
    ("lab.tdms", {"key": "Accel"}, r"lab\.tdms, key 'Accel': channel 'Accel' not in the file; channels: "
     r"'Measurement/Accelerometer'"),
    ("lab.tdms", {"key": "Accelerometer", "fs_hz": 50_000.0}, r"column 'fs_hz': fs_hz 50000 Hz disagrees with the "
     r"rate stored in the file, 48828 Hz \(wf_increment"),
    ("float.wav", {"key": "2"}, r"float\.wav, key '2': no channel '2': the file holds 1 "),
    ("plain.npy", {}, r"plain\.npy, column 'fs_hz/fs_key': sampling rate neither given"),
    ("lab_export.csv", {"key": "acc", "fs_hz": FS}, r"lab_export\.csv, key 'acc': no column 'acc'; columns: "
     r"\['time_s', 'acc_vertical'\]"),
])
def test_bad_cases_are_refused_naming_file_and_key(files, name, fields, message):
    data, _ = files
    with pytest.raises(RecordingError, match=message):
        scan_source(recording_source(data / name, fields), min_samples=3000, analysis_rate_hz=1562.5)


def test_non_finite_samples_are_refused_naming_the_sample(tmp_path):
    x = samples()
    x[4321] = np.nan
    with h5py.File(tmp_path / "bad.h5", "w") as f:
        f["acc"] = x
    with pytest.raises(RecordingError, match=r"bad\.h5, key 'acc', sample 4322: value is nan"):
        read_recording(Source(tmp_path / "bad.h5", "hdf5", fs_hz=FS), chunk_rows=1000)
    bad = tmp_path / "bad.csv"
    write_semicolon_csv(bad, samples(), FS)
    lines = bad.read_text().splitlines()
    lines[101] = lines[101].split(";")[0] + ";1,2x"
    bad.write_text("\n".join(lines) + "\n")
    with pytest.raises(RecordingError, match=r"bad\.csv, column 'acc_vertical', line 102: non-numeric value '1,2x'"):
        read_recording(Source(bad, "csv", fs_hz=FS))


def test_an_unknown_format_names_the_file_and_the_formats(tmp_path):
    (tmp_path / "r.bin").write_bytes(b"\xaa\x01")
    pd.DataFrame({"bearing": ["B1"], "ric_um": [8], "speed_hz": [30], "path": ["r.bin"]}).to_csv(
        tmp_path / "manifest.csv", index=False)
    with pytest.raises(RecordingError, match=r"manifest\.csv, column 'path', line 2: .*r\.bin: extension '\.bin' is "
                       r"not a format that is read; formats: csv \(.*\), mat \(\.mat\), npy.*tdms"):
        read_manifest(tmp_path / "manifest.csv")
    pd.DataFrame({"bearing": ["B1"], "ric_um": [8], "speed_hz": [30], "path": ["r.bin"], "format": ["flac"]}).to_csv(
        tmp_path / "manifest.csv", index=False)
    with pytest.raises(RecordingError, match=r"column 'format', line 2: .*format 'flac' is not read; formats: csv, "
                       r"mat"):
        read_manifest(tmp_path / "manifest.csv")
    (tmp_path / "r.mat").write_bytes(b"\xaa" * 200)  # not a MAT file: named, not a UnicodeDecodeError
    with pytest.raises(RecordingError, match=r"r\.mat: cannot be read as mat"):
        read_recording(Source(tmp_path / "r.mat", "mat", fs_hz=FS))


def test_manifest_reader_columns_are_checked(tmp_path):
    x = samples()
    np.save(tmp_path / "a.npy", x)
    base = {"bearing": ["B1"], "ric_um": [8], "speed_hz": [30], "path": ["a.npy"]}
    for column, value, message in [("scale", "0", "must not be 0"), ("start_s", "-1", "must not be negative"),
                                   ("duration_s", "zero", "non-numeric value 'zero'"),
                                   ("fs_hz", "-5", "must be positive")]:
        pd.DataFrame({**base, column: [value]}).to_csv(tmp_path / "manifest.csv", index=False)
        with pytest.raises(RecordingError, match=f"column '{column}', line 2: {message}"):
            read_manifest(tmp_path / "manifest.csv")
    pd.DataFrame(base).to_csv(tmp_path / "manifest.csv", index=False)
    table = read_manifest(tmp_path / "manifest.csv")
    assert "format" not in table and np.isnan(table.loc[0, "fs_hz"])  # no schema default for npy


def test_a_bad_recording_stops_the_run_and_leaves_no_cube(repo, tmp_path):
    _scratch(repo, tmp_path)
    data = tmp_path / "data"
    scipy.io.savemat(data / "cwru.mat", {"X097_DE_time": samples()[:, None]})
    write_schema_csv(data / "good.csv", samples(), FS)
    pd.DataFrame({"bearing": ["B1", "B1"], "ric_um": [8, 16], "speed_hz": [30, 30], "path": ["good.csv", "cwru.mat"],
                  "key": [None, "X098_DE_time"], "fs_hz": [FS, 12_000.0]}).to_csv(data / "manifest.csv", index=False)
    (tmp_path / "config" / "bad.yaml").write_text(yaml.safe_dump({"experiment": {"manifest": "data/manifest.csv"}}))
    proc = _snakemake(["results/rqa/experiment.nc", "-j1", "--configfile", "config/test.yaml", "config/bad.yaml"],
                      tmp_path)
    assert proc.returncode != 0
    assert "cwru.mat, key 'X098_DE_time': no variable 'X098_DE_time'; variables: 'X097_DE_time'" in proc.stderr
    assert not (tmp_path / "results/rqa/experiment.nc").exists()
    assert not list((tmp_path / "results").rglob("*.nc"))  # no windows, no RQA, no cube


def test_a_summary_keeps_the_manifest_reader_columns(tmp_path, config):
    """The later jobs read a recording through its validation summary: the summary's recorded duration must not be
    taken for the manifest's ``duration_s`` (a crop), which once cut the default run's last window of every
    recording (12000 samples spanning 7.679 s: 11999 samples, 3 windows)."""
    from bearingrqa.experiment import Preprocessing, prepare_recording, recording_source, recording_summary
    from bearingrqa.rqa import EmbeddingSettings

    t = np.arange(12000) / 1562.5
    path = tmp_path / "r.csv"
    path.write_text(recording_csv_text(pd.DataFrame({"time_s": t, "acc_vertical": np.sin(2 * np.pi * 30 * t)})))
    pre = Preprocessing.from_config(config)
    meta = {"bearing": "B1", "ric_um": 8.0, "speed_hz": 30.0, "fs_hz": 1562.5}
    summary = {**meta, **recording_summary(recording_source(path, meta), 1562.5, pre, config["thermal"], 71.81, 8.0)}
    assert summary["n_windows"] == 4 and recording_source(path, summary).duration_s is None
    n, _ = prepare_recording(recording_source(path, summary), summary["fs_hz"], pre,
                             EmbeddingSettings.from_config(config, "experiment"), 3000, tmp_path / "w.nc", {})
    assert n == summary["n_windows"]
    cropped = {**meta, "duration_s": 4.0}  # a manifest's crop is still honoured through the summary
    summary = {**cropped, **recording_summary(recording_source(path, cropped), 1562.5, pre, config["thermal"], 71.81,
                                              8.0)}
    assert recording_source(path, summary).duration_s == 4.0 and summary["n_windows"] == 2
