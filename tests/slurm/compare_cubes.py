"""Two cubes hold identical numbers: `python tests/slurm/compare_cubes.py A.nc B.nc` prints "cubes identical: …" or
fails with the first difference (variables, coordinates, values bit for bit, attributes)."""

import sys

import numpy as np
import xarray as xr


def compare(path_a: str, path_b: str) -> str:
    a, b = (xr.load_dataset(p) for p in (path_a, path_b))
    assert set(a.data_vars) == set(b.data_vars), (sorted(a.data_vars), sorted(b.data_vars))
    assert set(a.coords) == set(b.coords), (sorted(a.coords), sorted(b.coords))
    for name in list(a.coords) + list(a.data_vars):
        x, y = a[name], b[name]
        assert x.dims == y.dims and x.shape == y.shape, name
        if x.dtype.kind in "fc":
            assert np.array_equal(x.values, y.values, equal_nan=True), f"{name} differs"
        else:
            assert np.array_equal(x.values, y.values), f"{name} differs"
    assert a.equals(b), "datasets differ"
    # attributes too (provenance, data source): none may legitimately differ between the two runs
    diff = {k for k in set(a.attrs) | set(b.attrs) if str(a.attrs.get(k)) != str(b.attrs.get(k))}
    assert not diff, f"attributes differ: {sorted(diff)}"
    return f"cubes identical: {dict(a.sizes)}, {len(a.data_vars)} variables"


if __name__ == "__main__":
    print(compare(sys.argv[1], sys.argv[2]))
