# Shared helpers of the rules. Included first by the Snakefile.
from bearingrqa.config import export_library_path

export_library_path()  # jobs under --sdm conda import the library from this checkout

ENV = "../envs/bearingrqa.yaml"


def speed_label(speed_hz):
    """'30' for 30.0 Hz, '12.5' for 12.5 Hz: the {speed} wildcard of file names."""
    return f"{float(speed_hz):g}"


# ---- the recordings of the experiment branch ------------------------------------------------------------
# Known at parse time: from the virtual rig's plan (config) or from the user's manifest (read and checked
# here, so a bad manifest stops the run before any job). Each recording has an id such as B01_ric08um_30Hz.
import pandas as pd

from snakemake.exceptions import WorkflowError

from bearingrqa.experiment import RecordingError, batch_ids, batches, read_manifest, recording_file
from bearingrqa.experiment import plan as rig_plan, recording_filename

RIG_DIR = "results/rig"
USE_RIG = config["experiment"]["manifest"] is None
DATA_SOURCE = "virtual-rig" if USE_RIG else "measured"


def _recordings():
    if USE_RIG:
        rows = [
            {"bearing": r.bearing, "ric_um": r.ric_um, "speed_hz": r.speed_hz, "fs_hz": float(config["rig"]["fs_hz"]),
             "path": f"{RIG_DIR}/recordings/{r.filename}"}
            for r in rig_plan(config["rig"])
        ]
        table = pd.DataFrame(rows)
    else:
        table = read_manifest(config["experiment"]["manifest"], config["experiment"]["default_fs_hz"])
    table["id"] = [recording_filename(b, r, s)[: -len(".csv")] for b, r, s in
                   zip(table["bearing"], table["ric_um"], table["speed_hz"])]
    return table.set_index("id", drop=False)


try:
    RECORDINGS = _recordings()
except RecordingError as err:  # a bad manifest: the message alone (file, column, line), not a stack
    raise WorkflowError(str(err)) from None
RIG_BEARINGS = sorted(RECORDINGS["bearing"].unique()) if USE_RIG else []

# ---- batches: the recordings one validate / prepare / RQA job handles (experiment.batch) -------------------
# bearing: one job per bearing and step (a laptop: few process start-ups); recording: one job per recording
# (a cluster, packed into SLURM group jobs). Outputs per batch:
#   results/data/validated/{batch}.json    {recording id: summary}
#   results/windows/{batch}/{rec}.nc       windows + embedding of each recording of the batch
#   results/rqa/recordings/{batch}/{rec}.nc  RQA of each window
BATCH_BY = config["experiment"]["batch"]
BATCHES = batches(RECORDINGS, BATCH_BY)
RECORDINGS["batch"] = batch_ids(RECORDINGS, BATCH_BY)
VALIDATED = "results/data/validated/{batch}.json"
WINDOWS_DIR = "results/windows/{batch}"
RQA_DIR = "results/rqa/recordings/{batch}"


def rig_outputs_of_bearing():
    """The recordings one rig job writes, with the {bearing} wildcard left in."""
    tails = sorted({r.filename[len(r.bearing):] for r in rig_plan(config["rig"])})
    return [f"{RIG_DIR}/recordings/{{bearing}}{tail}" for tail in tails]


def batch_of(rec):
    return RECORDINGS.loc[rec, "batch"]


def batch_files(pattern, recs=None):
    """``pattern`` (VALIDATED, WINDOWS_DIR, RQA_DIR) of every batch, or of the batches holding ``recs``."""
    wanted = BATCHES if recs is None else dict.fromkeys(batch_of(r) for r in recs)
    return [pattern.format(batch=b) for b in wanted]


def batch_recordings(wildcards):
    """The recording files of one batch, and in rig mode the rig's manifest (its mounted clearance is only known
    once generated)."""
    inputs = {"recordings": [RECORDINGS.loc[r, "path"] for r in BATCHES[wildcards.batch]]}
    if USE_RIG:
        inputs["manifest"] = f"{RIG_DIR}/manifest.csv"
    return inputs


def batch_meta(wildcards):
    """Manifest fields of each recording of a batch, ``{rec: {field: value}}``, passed as params (a changed
    field reruns only that recording's batch)."""
    return {rec: {k: (v.item() if hasattr(v, "item") else v) for k, v in RECORDINGS.loc[rec].items()
                  if k not in ("path", "batch")}
            for rec in BATCHES[wildcards.batch]}


wildcard_constraints:
    rec="[^/]+_ric[0-9.]+um_[0-9.]+Hz",
    bearing="B[0-9]+",
    batch="[^/]+",
