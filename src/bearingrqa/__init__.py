"""bearing-rqa: radial internal clearance of a self-aligning ball bearing through recurrence analysis.

Modules: ``bearing`` (geometry, characteristic frequencies), ``thermal`` (thermistor chain, thermal
clearance reduction), ``model`` (2-DOF bearing model), ``signal`` (preprocessing), ``embedding``,
``recurrence``, ``rqa``, ``sensitivity``, ``cube`` (NetCDF I/O) and ``rig`` (virtual test rig).
SI units inside; µm, Hz and mm only at the edges.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("bearingrqa")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without install
    __version__ = "0.0.0+unknown"
