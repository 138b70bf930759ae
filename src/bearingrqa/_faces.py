"""Lazy public faces of the stage packages.

Each stage package (``model``, ``experiment``, ``rqa``, ``analysis``, ``plots``) names, per submodule, the
objects other stages use; they are imported on first access (PEP 562), so
``from bearingrqa.experiment import read_manifest`` loads the CSV schema alone, not the rig and its numba
model. Job start-up time matters: the workflow starts a Python process per job.
"""

from importlib import import_module


def lazy_exports(package: str, namespace: dict, names_by_module: dict[str, tuple[str, ...]]):
    """``(__all__, __getattr__, __dir__)`` of ``package``, whose public names live in its submodules."""
    exports = {name: module for module, names in names_by_module.items() for name in names}
    namespace["_EXPORTS"] = exports

    def __getattr__(name: str):
        try:
            submodule = exports[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        value = getattr(import_module(f"{package}.{submodule}"), name)
        namespace[name] = value  # later lookups bypass __getattr__
        return value

    def __dir__():
        return sorted(set(namespace) | set(exports))

    return sorted(exports), __getattr__, __dir__
