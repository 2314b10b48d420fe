"""The shipped robot models and experiment files, in a source checkout or an installed package.

The models are the Drake package ``lfd_drake`` (``models/package.xml``): a parser from
:func:`parser` loads them as ``package://lfd_drake/<file>``. The experiment files are found by
name (``ch4_tnvic_gaps``) through :func:`experiment_file`.
"""

from __future__ import annotations

from pathlib import Path

from pydrake.multibody.parsing import PackageMap, Parser
from pydrake.multibody.plant import MultibodyPlant

PACKAGE = "lfd_drake"  # the name in models/package.xml
_PACKAGE = Path(__file__).resolve().parents[1]  # lfd_drake/


def _shipped(name: str) -> Path:
    """``lfd_drake/<name>`` when installed, ``<repository>/<name>`` in a source checkout."""
    installed = _PACKAGE / name
    return installed if installed.is_dir() else _PACKAGE.parent / name


MODELS = _shipped("models")
DIAGRAMS = _shipped("diagrams")


def add_package(package_map: PackageMap) -> PackageMap:
    """Add the package ``lfd_drake`` (the shipped models) to ``package_map`` unless it has it."""
    if not package_map.Contains(PACKAGE):
        package_map.AddPackageXml(str(MODELS / "package.xml"))
    return package_map


def parser(plant: MultibodyPlant) -> Parser:
    """A Parser into ``plant`` that resolves ``package://lfd_drake/…`` URLs."""
    result = Parser(plant)
    add_package(result.package_map())
    return result


def model_url(file_name: str) -> str:
    """The ``package://`` URL of a shipped model file, e.g. ``quanser_rehab.urdf``."""
    return f"package://{PACKAGE}/{file_name}"


def shipped_experiments() -> list[str]:
    """The names of the shipped experiment files (``ch4_tnvic_gaps``, …)."""
    return sorted(path.stem for path in DIAGRAMS.glob("*.yaml"))


def experiment_file(name_or_path: str | Path) -> Path:
    """The experiment file ``name_or_path`` names: a path, or a shipped experiment's name.

    A path that exists wins; a bare name (``ch4_tnvic_gaps``, with or without ``.yaml``) that
    is not a file in the current folder is the shipped file of that name. Anything else is a
    :class:`FileNotFoundError` naming the path and the shipped experiments.
    """
    path = Path(name_or_path)
    if path.exists():
        return path
    stem = path.name.removesuffix(".yaml")
    if path.parent == Path(".") and stem in shipped_experiments():
        return DIAGRAMS / f"{stem}.yaml"
    raise FileNotFoundError(
        f"{path}: no such file, and not the name of a shipped experiment "
        f"({', '.join(shipped_experiments())}; `lfd-drake list` shows them)"
    )
