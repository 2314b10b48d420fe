"""A package's exports imported when first used (PEP 562), so that importing the package, or
one light module of it, costs only what is used: an experiment file is checked before
scikit-learn, cvxpy or the Drake systems are imported."""

from __future__ import annotations


def lazy_exports(package: str, exports: dict[str, str]):
    """``__getattr__`` and ``__dir__`` for ``package``, whose name ``n`` is ``exports[n]``'s
    attribute ``n`` (``exports``: name → module). A name that is also one of the package's
    modules is refused: once that module is imported, the module would stand in its place."""
    import importlib.util

    shadowed = [name for name in exports if importlib.util.find_spec(f"{package}.{name}")]
    if shadowed:
        raise ValueError(f"{package}: {shadowed} are module names too; import them eagerly")

    def __getattr__(name: str):  # noqa: N807
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(exports[name]), name)
        setattr(importlib.import_module(package), name, value)
        return value

    def __dir__():  # noqa: N807
        return sorted(exports)

    return __getattr__, __dir__
