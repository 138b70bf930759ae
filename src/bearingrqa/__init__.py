"""bearing-rqa: radial internal clearance of a self-aligning ball bearing through recurrence analysis.

One package per stage of the data's way, each with its public face in ``__init__``: ``model`` (2-DOF
bearing model), ``experiment`` (recordings, virtual test rig, thermal chain, preprocessing, per-recording
pipeline), ``rqa`` (embedding, recurrence plots, quantifiers), ``analysis`` (sensitivity) and ``plots``.
Shared modules: ``bearing`` (geometry, characteristic frequencies), ``config``, ``cube`` (NetCDF I/O),
``atomic``, ``logs``; ``tables`` and ``report`` build the study's tables and the rendered report.
SI units inside; µm, Hz and mm only at the edges.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("bearingrqa")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0.0.0+unknown"
