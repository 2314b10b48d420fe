"""The float class of every system template is the one pydrake would make, made without a
walk of the stack."""

import inspect
import subprocess
import sys

from pydrake.common import cpp_template

from lfd_drake.systems.controllers.tnvic import Tnvic, Tnvic_, TnvicLaw
from lfd_drake.systems.templates import float_system

NO_STACK_WALK = """
import inspect

def refuse(*args, **kwargs):
    raise AssertionError("inspect.stack() called while importing")

inspect.stack = refuse
import lfd_drake.experiments.ch3_pick_and_place.run
import lfd_drake.experiments.ch4_tnvic_gaps.run
import lfd_drake.experiments.ch5_fields.run
import lfd_drake.analysis.campaign
print("imported")
"""


def test_the_float_class_is_the_templates_own_with_its_scalar_methods():
    assert TnvicLaw is Tnvic_[None] and float_system(Tnvic_) is TnvicLaw
    assert TnvicLaw.__module__ == "lfd_drake.systems.controllers.tnvic"
    assert TnvicLaw.ToScalarType._scope is sys.modules["pydrake.systems.scalar_conversion"]
    assert isinstance(Tnvic().law, TnvicLaw)  # the system to wire: the law, outputs split in C++
    assert cpp_template._get_module_from_stack.__module__ == "pydrake.common.cpp_template"


def test_the_experiments_import_without_walking_the_stack():
    done = subprocess.run(
        [sys.executable, "-c", NO_STACK_WALK], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0 and done.stdout.strip() == "imported", done.stderr[-2000:]


def test_the_lookup_finds_the_module_the_stack_walk_finds():
    from lfd_drake.systems.templates import _module_of_frame

    def like_pydrake():
        return cpp_template._get_module_from_stack(), _module_of_frame()

    walked, looked_up = like_pydrake()
    assert walked is looked_up is inspect.getmodule(sys._getframe(0))
