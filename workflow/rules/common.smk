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

from bearingrqa.experiment import read_manifest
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


RECORDINGS = _recordings()
RIG_BEARINGS = sorted(RECORDINGS["bearing"].unique()) if USE_RIG else []


def rig_outputs_of_bearing():
    """The recordings one rig job writes, with the {bearing} wildcard left in."""
    tails = sorted({r.filename[len(r.bearing):] for r in rig_plan(config["rig"])})
    return [f"{RIG_DIR}/recordings/{{bearing}}{tail}" for tail in tails]


def recording_path(wildcards):
    return RECORDINGS.loc[wildcards.rec, "path"]


def validation_inputs(wildcards):
    """The recording, and in rig mode the rig's manifest (its mounted clearance is only known once generated)."""
    inputs = {"recording": recording_path(wildcards)}
    if USE_RIG:
        inputs["manifest"] = f"{RIG_DIR}/manifest.csv"
    return inputs


def recording_meta(wildcards):
    """Manifest fields of one recording, passed as params (a changed field reruns only that recording)."""
    row = RECORDINGS.loc[wildcards.rec]
    return {k: (v.item() if hasattr(v, "item") else v) for k, v in row.items() if k != "path"}


wildcard_constraints:
    rec="[^/]+_ric[0-9.]+um_[0-9.]+Hz",
    bearing="B[0-9]+",
