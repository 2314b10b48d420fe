"""The float class of a scalar-convertible system, made without pydrake's stack walk.

Making an instantiation of a ``TemplateSystem`` (``Tnvic_[None]``) adds two
``TemplateMethod``s (``ToScalarType``, ``ToScalarTypeMaybe``), each of which finds its module
with ``inspect.stack()``: that reads the source of every frame on the stack, seconds in all
on the deep stack of an import (pydrake's ``define`` avoids it when given ``scope=``; these
cannot be given one). :func:`float_system` makes the instantiation with that lookup reading
the one frame it uses: the same module, found directly.
"""

from __future__ import annotations

import contextlib
import inspect
import sys

from pydrake.common import cpp_template


def _module_of_frame(frame: int = 2):
    """What ``cpp_template._get_module_from_stack`` returns (the module of the frame
    ``frame`` levels up), without building the whole stack."""
    return inspect.getmodule(sys._getframe(frame))


@contextlib.contextmanager
def _one_frame_module_lookup():
    stack_walk = cpp_template._get_module_from_stack
    cpp_template._get_module_from_stack = _module_of_frame
    try:
        yield
    finally:
        cpp_template._get_module_from_stack = stack_walk


def float_system(template):
    """``template[None]``, the system class for ``float``."""
    with _one_frame_module_lookup():
        return template[None]
