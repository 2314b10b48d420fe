"""The packages that export lazily give every exported name as the object it names, also
after every one of their modules has been imported."""

import importlib
import inspect
import pkgutil

import pytest

from lfd_drake.lazy import lazy_exports


@pytest.mark.parametrize("package", ["lfd_drake.learning", "lfd_drake.io", "lfd_drake.station"])
def test_every_export_is_what_it_names_after_all_modules_are_imported(package):
    module = importlib.import_module(package)
    for info in pkgutil.iter_modules(module.__path__, f"{package}."):
        importlib.import_module(info.name)
    for name in module.__all__:
        value = getattr(module, name)
        assert not inspect.ismodule(value), f"{package}.{name} is a module"
        assert getattr(value, "__name__", name) == name


def test_a_lazy_name_that_is_also_a_module_is_refused():
    with pytest.raises(ValueError, match="tnvic_schedule"):
        lazy_exports("lfd_drake.learning", {"tnvic_schedule": "lfd_drake.learning.tnvic_schedule"})
