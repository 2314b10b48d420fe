import importlib
import pkgutil

from pydrake.systems.framework import Diagram, LeafSystem

import lfd_drake.systems


def test_every_public_system_is_exported_from_the_package():
    defined = set()
    for info in pkgutil.iter_modules(lfd_drake.systems.__path__):
        module = importlib.import_module(f"lfd_drake.systems.{info.name}")
        defined |= {
            value
            for name, value in vars(module).items()
            if not name.startswith("_")
            and isinstance(value, type)
            and issubclass(value, LeafSystem | Diagram)
            and value.__module__ == module.__name__
        }
    exported = {getattr(lfd_drake.systems, name) for name in lfd_drake.systems.__all__}
    from lfd_drake.systems import EndEffectorState, Tnvic, VelocityFieldController

    assert {EndEffectorState, Tnvic, VelocityFieldController} <= defined
    assert {system.__name__ for system in defined - exported} == set()
