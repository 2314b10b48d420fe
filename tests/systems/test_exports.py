import importlib
import pkgutil

from pydrake.systems.framework import Diagram, LeafSystem
from pydrake.systems.scalar_conversion import TemplateSystem

import lfd_drake.systems


def defined_in(value, module: str) -> bool:
    """A system class, or a system template (``Tnvic_``), that ``module`` defines."""
    if isinstance(value, TemplateSystem):
        return value[None].__module__ == module
    is_system = isinstance(value, type) and issubclass(value, LeafSystem | Diagram)
    return is_system and value.__module__ == module


def test_every_public_system_is_exported_from_the_package():
    defined = {}
    for info in pkgutil.walk_packages(lfd_drake.systems.__path__, "lfd_drake.systems."):
        module = importlib.import_module(info.name)  # the role folders' modules too
        defined |= {
            name: value
            for name, value in vars(module).items()
            if name.isidentifier()
            and not name.startswith("_")
            and defined_in(value, module.__name__)
        }
    assert {"EndEffectorState", "Tnvic", "Tnvic_", "VelocityFieldController_"} <= set(defined)
    exported = [getattr(lfd_drake.systems, name) for name in lfd_drake.systems.__all__]
    assert [name for name, value in defined.items() if value not in exported] == []
