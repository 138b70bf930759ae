# Shared helpers of the rules. Included first by the Snakefile.
from bearingrqa.config import export_library_path

export_library_path()  # jobs under --sdm conda import the library from this checkout

ENV = "../envs/bearingrqa.yaml"


def speed_label(speed_hz):
    """'30' for 30.0 Hz, '12.5' for 12.5 Hz: the {speed} wildcard of file names."""
    return f"{float(speed_hz):g}"
