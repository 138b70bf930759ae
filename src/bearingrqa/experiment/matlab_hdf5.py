"""The openers of MATLAB files (v4–v7.2 through ``scipy.io.loadmat``, loaded whole; v7.3 through ``h5py``) and
HDF5 files (``h5py``, read by range) [SPEC §16]: a key followed through structs, struct arrays, cells and groups
to one :class:`~bearingrqa.experiment.sources.Signal`."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from bearingrqa.experiment.schema import RecordingError
from bearingrqa.experiment.sources import (
    Signal,
    Source,
    Step,
    array_signal,
    key_steps,
    listed_candidates,
    listed_names,
    only_signal,
    scalar_value,
    signal_vector,
)


# MATLAB v4-v7.2: scipy.io.loadmat (whole variables) ---------------------------------------------------------------
def _matlab_node(root: Any, steps: list[Step], source: Source, key: str, top_names: Sequence[str]) -> Any:
    """Follow ``steps`` through loadmat's simplified tree (structs: dicts, struct arrays and cells: lists)."""
    node: Any = root
    walked: list[str] = []
    for step in steps:
        if not isinstance(node, Mapping):
            raise RecordingError(source.path, f"'{'.'.join(walked)}' is not a struct ({type(node).__name__}), so it "
                                 f"has no field {step.name!r}", key=key)
        if step.name not in node:
            if not walked:
                raise RecordingError(source.path, f"no variable {step.name!r}; variables: {listed_names(top_names)}",
                                     key=key)
            raise RecordingError(source.path, f"struct '{'.'.join(walked)}' has no field {step.name!r}; fields: "
                                 f"{listed_names(list(node))}", key=key)
        node = node[step.name]
        walked.append(step.name)
        if step.element is not None:
            items = node if isinstance(node, list) else list(np.atleast_1d(node)) if isinstance(node, np.ndarray) \
                and node.dtype == object else None
            if items is None or step.element >= len(items):
                size = len(items) if items is not None else 1
                raise RecordingError(source.path, f"'{'.'.join(walked)}' has {size} element(s), element "
                                     f"{step.element + 1} asked", key=key)
            node = items[step.element]
            walked[-1] += f"({step.element + 1})"
    if isinstance(node, Mapping):
        raise RecordingError(source.path, f"'{'.'.join(walked)}' is a struct; name one of its fields: "
                             f"{listed_names(list(node))}", key=key)
    return node


def open_mat5(source: Source) -> Signal:
    from scipy.io import loadmat, whosmat

    variables = whosmat(source.path)
    listed = {name: shape for name, shape, _ in variables}
    numeric = {name: shape for name, shape, cls in variables
               if cls not in ("struct", "cell", "char", "object", "function_handle", "sparse")}
    key = source.key or only_signal(numeric, source, "numeric variable")
    steps = key_steps(key, ".", source.path)

    def load(steps_: list[Step], key_: str) -> Any:
        if steps_[0].name not in listed:
            raise RecordingError(source.path, f"no variable {steps_[0].name!r}; variables: "
                                 f"{listed_names(list(listed))}", key=key_)
        tree = loadmat(source.path, variable_names=[steps_[0].name], simplify_cells=True)
        return _matlab_node(tree, steps_, source, key_, list(listed))

    values = signal_vector(load(steps, key), steps[-1].column, source, key)
    return array_signal(values, key, lambda name: scalar_value(load(key_steps(name, ".", source.path), name),
                                                                  source, name),
                        "variables: " + listed_candidates(listed))


# HDF5 and MATLAB v7.3 (h5py, read by range) ---------------------------------------------------------------------
def _h5_node(h5file: Any, steps: list[Step], source: Source, key: str) -> Any:
    """Follow ``steps`` through groups and datasets; MATLAB v7.3 struct arrays and cells are datasets of object
    references (dereferenced at the element asked)."""
    import h5py

    node: Any = h5file
    walked: list[str] = []
    element: int | None = None
    for step in steps:
        if not isinstance(node, h5py.Group):
            raise RecordingError(source.path, f"'{'/'.join(walked)}' is a dataset, so it has no member "
                                 f"{step.name!r}", key=key)
        if step.name not in node:
            where = f"group '/{'/'.join(walked)}' has" if walked else "the file has"
            members = [k for k in node if not k.startswith("#")]
            raise RecordingError(source.path, f"{where} no member {step.name!r}; members: {listed_names(members)}",
                                 key=key)
        node = node[step.name]
        walked.append(step.name)
        element = step.element if step.element is not None else element
        if isinstance(node, h5py.Dataset) and node.dtype == h5py.ref_dtype:
            refs = node[()].ravel()
            index = 0 if element is None and len(refs) == 1 else element
            if index is None or index >= len(refs):
                raise RecordingError(source.path, f"'{'/'.join(walked)}' holds {len(refs)} elements: give one, e.g. "
                                     f"{step.name}({1})", key=key)
            node, element = h5file[refs[index]], None
    return node


def _h5_members(h5file: Any) -> dict[str, tuple[int, ...]]:
    import h5py

    found: dict[str, tuple[int, ...]] = {}
    h5file.visititems(lambda name, obj: found.__setitem__(name, obj.shape) if isinstance(obj, h5py.Dataset)
                      and obj.dtype.kind in "biuf" and not name.startswith("#") else None)
    return found


def _h5_scalar(h5file: Any, dataset: Any, name: str, source: Source, matlab: bool) -> float:
    """``fs_key`` in an HDF5 file: a scalar dataset (path), else an attribute of the signal's dataset or of a group
    above it."""
    import h5py

    node = dataset
    while True:
        if name in node.attrs:
            return scalar_value(node.attrs[name], source, name)
        if node.name == "/":
            break
        node = node.parent
    try:
        target = _h5_node(h5file, key_steps(name, "./" if matlab else "/", source.path), source, name)
    except RecordingError as err:
        raise RecordingError(source.path, f"no attribute {name!r} on the signal's dataset or a group above it, and "
                             f"{str(err).split(': ', 1)[1]}", key=name) from None
    if not isinstance(target, h5py.Dataset):
        raise RecordingError(source.path, "is a group, not a number", key=name)
    return scalar_value(target[()], source, name)


def open_h5(source: Source, h5file: Any, matlab: bool) -> Signal:
    import h5py

    members = {} if source.key else _h5_members(h5file)  # the candidates: only a file read without a key lists them
    key = source.key or only_signal(members, source, "dataset")
    steps = key_steps(key, "./" if matlab else "/", source.path)
    node = _h5_node(h5file, steps, source, key)
    if not isinstance(node, h5py.Dataset):
        members = [k for k in node if not k.startswith("#")]
        raise RecordingError(source.path, f"is a group; members: {listed_names(members)}", key=key)
    if node.dtype.kind not in "biuf":
        raise RecordingError(source.path, f"holds {node.dtype} values, not numbers", key=key)
    shape = node.shape[::-1] if matlab else node.shape  # MATLAB writes column-major: an N×k matrix is (k, N) here
    column = steps[-1].column
    if column is not None:
        if len(shape) != 2 or column >= shape[1]:
            raise RecordingError(source.path, f"column {column + 1} asked of an array of shape {shape}", key=key)
        axis, fixed = (1, column) if matlab else (0, column)
    else:
        long_axes = [a for a, size in enumerate(node.shape) if size > 1]
        if len(long_axes) > 1:
            raise RecordingError(source.path, f"holds an array of shape {shape}, not one signal; pick a column with "
                                 f"(:,n), e.g. key '{key}(:,1)'", key=key)
        axis, fixed = (long_axes[0] if long_axes else 0), 0

    def read(lo: int, hi: int) -> np.ndarray:
        index: list[Any] = [fixed] * node.ndim
        index[axis] = slice(lo, hi)
        return np.asarray(node[tuple(index)], dtype=float).reshape(-1)

    return Signal(key, node.shape[axis] if node.ndim else 1, read,
                  lambda name: _h5_scalar(h5file, node, name, source, matlab),
                  holds="datasets: " + listed_candidates(members) if members else "")
