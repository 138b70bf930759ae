"""Compare two results folders: are the numbers of two runs the same?

    .venv/bin/python benchmarks/compare_results.py RESULTS_A RESULTS_B [--ignore-attr NAME ...] [--figures]

Every NetCDF file (``*.nc``) must hold identical data: the same variables, coordinates, dimensions, values (NaN
equal to NaN, bit for bit otherwise) and attributes, except the attributes named by ``--ignore-attr`` (default:
the time a step took, which no two runs share). Every CSV, Markdown, TeX and JSON file must be byte-identical.
With ``--figures`` the PNG files are compared byte for byte as well (informative: a renderer's version changes
them without a number changing). Timings (``results/benchmarks``), logs, the rendered HTML pages and PDF figures
(they hold their creation time) are not compared. Prints one line per kind and one per differing or missing file;
exits 1 when anything differs.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable
from pathlib import Path

import numpy as np
import xarray as xr

TEXT_SUFFIXES = (".csv", ".md", ".tex", ".json")
#: Attributes that record how long a step took or when it ran: never the same in two runs.
DEFAULT_IGNORED_ATTRS = ("seconds", "elapsed_s", "wall_s", "created", "date_created", "history")
SKIPPED_FOLDERS = ("benchmarks",)


def _values_equal(a: xr.DataArray, b: xr.DataArray) -> bool:
    if a.dims != b.dims or a.shape != b.shape or a.dtype != b.dtype:
        return False
    x, y = np.asarray(a.values), np.asarray(b.values)
    if x.dtype.kind in "fc":
        return bool(np.array_equal(x, y, equal_nan=True))
    return bool(np.array_equal(x, y))


def _attrs_diff(what: str, a: dict, b: dict, ignored: Iterable[str]) -> list[str]:
    skip = set(ignored)
    keys = (set(a) | set(b)) - skip
    out = []
    for key in sorted(keys):
        va, vb = a.get(key, "<absent>"), b.get(key, "<absent>")
        same = np.array_equal(np.asarray(va), np.asarray(vb)) if not isinstance(va, str) else va == vb
        if not same:
            out.append(f"{what} attribute {key!r}: {str(va)[:60]!r} != {str(vb)[:60]!r}")
    return out


def netcdf_differences(path_a: Path, path_b: Path, ignored_attrs: Iterable[str] = DEFAULT_IGNORED_ATTRS
                       ) -> list[str]:
    """What differs between two NetCDF files (empty: identical data and attributes)."""
    ignored_attrs = tuple(ignored_attrs)
    with xr.open_dataset(path_a, decode_times=False) as a, xr.open_dataset(path_b, decode_times=False) as b:
        out = _attrs_diff("global", a.attrs, b.attrs, ignored_attrs)
        if dict(a.sizes) != dict(b.sizes):
            out.append(f"dimensions {dict(a.sizes)} != {dict(b.sizes)}")
            return out
        names_a = set(a.variables)
        names_b = set(b.variables)
        for name in sorted(names_a ^ names_b):
            out.append(f"variable {name!r} only in {'A' if name in names_a else 'B'}")
        for name in sorted(names_a & names_b):
            va, vb = a[name], b[name]
            if not _values_equal(va, vb):
                out.append(f"variable {name!r}: values differ")
            out += _attrs_diff(f"variable {name!r}", va.attrs, vb.attrs, ignored_attrs)
    return out


def compare(root_a: Path, root_b: Path, ignored_attrs: Iterable[str] = DEFAULT_IGNORED_ATTRS,
            figures: bool = False) -> tuple[dict[str, list[int]], list[str]]:
    """Per kind ``[identical, differing]`` counts and the lines naming every differing or missing file."""
    suffixes = (".nc", *TEXT_SUFFIXES, *((".png",) if figures else ()))

    def files(root: Path) -> set[Path]:
        return {p.relative_to(root) for p in root.rglob("*") if p.is_file() and p.suffix in suffixes
                and p.relative_to(root).parts[0] not in SKIPPED_FOLDERS}

    in_a, in_b = files(root_a), files(root_b)
    counts: dict[str, list[int]] = {}
    lines = [f"only in {'A' if rel in in_a else 'B'}: {rel}" for rel in sorted(in_a ^ in_b)]
    for rel in sorted(in_a & in_b):
        kind = rel.suffix
        if kind == ".nc":
            diff = netcdf_differences(root_a / rel, root_b / rel, ignored_attrs)
        else:
            diff = [] if (root_a / rel).read_bytes() == (root_b / rel).read_bytes() else ["bytes differ"]
        counts.setdefault(kind, [0, 0])[bool(diff)] += 1
        lines += [f"{rel}: {d}" for d in diff[:5]]
    return counts, lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", type=Path, help="first results folder")
    parser.add_argument("b", type=Path, help="second results folder")
    parser.add_argument("--ignore-attr", action="append", default=None,
                        help=f"attribute left out of the comparison (repeatable; default {DEFAULT_IGNORED_ATTRS})")
    parser.add_argument("--figures", action="store_true", help="compare the PNG figures byte for byte too")
    args = parser.parse_args(argv)
    for root in (args.a, args.b):
        if not root.is_dir():
            parser.error(f"{root} is not a folder")
    counts, lines = compare(args.a, args.b, args.ignore_attr or DEFAULT_IGNORED_ATTRS, args.figures)
    for kind, (same, differ) in sorted(counts.items()):
        print(f"{kind}: {same} identical, {differ} differing")
    for line in lines:
        print(line)
    print("identical" if not lines else f"{len(lines)} differences")
    return 1 if lines else 0


if __name__ == "__main__":
    sys.exit(main())
