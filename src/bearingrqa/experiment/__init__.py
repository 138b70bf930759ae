"""The experiment's data way (SPEC §4–§6): recordings in the CSV schema, the virtual test rig that
generates them, the thermal clearance chain, the preprocessing (whole-series and streamed) and the
per-recording pipeline from a CSV to windows and RQA files.

Modules: ``schema`` (column names, formats, the schema's CSV dialect, the error every check raises),
``manifest`` (the manifest read and checked), ``recordings`` (recordings in the schema: chunked reading, the
one-pass scan), ``sources`` (where a recording's samples are: source, keys, the opened signal), ``openers`` and
``matlab_hdf5`` (the signal of a MATLAB, HDF5, NumPy, WAV or TDMS file), ``readers`` (recordings in any format,
CSV of any dialect included, behind one function), ``design`` (the plan of recordings and their file names),
``rig`` (virtual test rig, generated data),
``provenance`` (where each quantity the rig writes comes from), ``thermal`` (thermistor divider, operating clearance),
``resampling`` (rate checks, block-wise and whole-series resamplers), ``signal`` (preprocessing chain),
``streaming`` (the same chain block by block), ``pipeline`` (recording → windows → RQA files),
``validation`` (schema checks and summary of a recording in one pass), ``batching`` (recordings packed
into jobs).
"""

from bearingrqa._faces import lazy_exports

__all__, __getattr__, __dir__ = lazy_exports(__name__, globals(), {
    "schema": ("FORMATS", "READER_COLUMNS", "CsvDialect", "RecordingError", "TRUTH_PREFIX", "label_columns",
               "recording_format"),
    "manifest": ("manifest_row", "read_manifest"),
    "recordings": ("iter_recording", "scan_recording"),
    "sources": ("Source", "key_steps", "recording_source"),
    "openers": ("open_signal",),
    "readers": ("RecordingWarning", "csv_dialect", "read_recording", "recording_chunks", "scan_source", "source_info"),
    "design": ("PlannedRecording", "bearing_label", "plan", "recording_filename"),
    "provenance": ("PROVENANCE", "REAL_DATA_NEEDED", "SOURCES"),
    "rig": ("draw_bearing", "generate_recording", "housing_transfer",
            "recording_csv_text", "write_recording_csv"),
    "thermal": (
        "RingTemperatureMeans", "Thermistor", "clearance_reduction_tables", "clearance_reduction_um",
        "operating_clearance", "ring_temperature_difference", "study_delta_t", "study_delta_t_at",
    ),
    "resampling": (
        "AnyRatioResampler", "PolyphaseResampler", "any_ratio_plan", "check_rate", "make_resampler",
        "rational_ratio", "resample", "resample_ratio", "resampled_length",
    ),
    "signal": ("Preprocessing", "condition", "lowpass", "lowpass_sos", "n_windows", "preprocess", "windows", "zscore"),
    "streaming": ("StreamConditioner", "condition_windows", "settle_samples"),
    "validation": ("recording_summary",),
    "batching": ("BATCH_MODES", "batch_ids", "batches", "read_summaries", "recording_file",),
    "pipeline": (
        "model_rqa", "model_windows", "prepare_recording", "prepare_windows", "recording_head",
        "rqa_dataset", "rqa_windows_file",
    ),
})
