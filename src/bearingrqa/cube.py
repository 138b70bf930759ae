"""NetCDF cube I/O with provenance: every result file carries the config hash and package version."""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Any

import xarray as xr

from bearingrqa import __version__


def config_hash(config: dict[str, Any]) -> str:
    """SHA-256 (first 16 hex digits) of the config, serialised with sorted keys."""
    text = json.dumps(config, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def provenance_attrs(config: dict[str, Any], data_source: str | None = None) -> dict[str, str]:
    """Attributes every output cube carries: package version, config hash and, if known, the data source."""
    attrs = {
        "bearingrqa_version": __version__,
        "config_hash": config_hash(config),
        "conventions": "SI inside; ric in µm, speed in Hz at coordinates",
    }
    if data_source is not None:
        if data_source not in ("virtual-rig", "measured", "model"):
            raise ValueError(f"data_source must be 'virtual-rig', 'measured' or 'model', not {data_source!r}")
        attrs["data_source"] = data_source
    return attrs


def _netcdf_safe(attrs: dict[str, Any]) -> dict[str, Any]:
    """NetCDF attributes must be str, numbers or 1-D arrays: bools become ints, None and dicts become strings."""
    safe = {}
    for key, value in attrs.items():
        if isinstance(value, bool):
            safe[key] = int(value)
        elif value is None or isinstance(value, dict):
            safe[key] = json.dumps(value, default=str)
        else:
            safe[key] = value
    return safe


def write_cube(ds: xr.Dataset, path: str | os.PathLike) -> None:
    """Write ``ds`` atomically (temp file + rename): a failed write leaves no partial file behind."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    ds = ds.copy()
    ds.attrs = _netcdf_safe(ds.attrs)
    for name in ds.variables:
        ds[name].attrs = _netcdf_safe(ds[name].attrs)
    fd, tmp = tempfile.mkstemp(suffix=".nc.part", dir=path.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def read_cube(path: str | os.PathLike) -> xr.Dataset:
    """Load a cube fully into memory and close the file."""
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()
