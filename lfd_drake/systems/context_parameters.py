"""A system's tunable values held in the Drake Context, not in the system.

The values (one immutable object: a frozen dataclass of gains, or a learned field) are an
abstract parameter of the system, so every Context has its own: two Contexts of one Diagram,
or a Monte Carlo run, never see each other's tuning. A value derived from them (a
discretisation) can be a cache entry that Drake recomputes when the parameter changes, and
outputs that read them list the parameters among their prerequisites: live tuning writes
the parameter and nothing else.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import AbstractParameterIndex, ValueProducer


class ContextParameters:
    """Declare on ``system`` an abstract parameter whose default is ``default`` and, with
    ``derive``, a cache entry ``derive(parameters)`` that depends on it alone."""

    def __init__(self, system, default: Any, derive: Callable[[Any], Any] | None = None):
        self.default, self._type = default, type(default)
        self._index = system.DeclareAbstractParameter(AbstractValue.Make(default))
        self._derived = None
        if derive is not None:

            def calc(context, abstract_value) -> None:
                abstract_value.set_value(derive(self.get(context)))

            self._derived = system.DeclareCacheEntry(
                "values derived from the parameters",
                ValueProducer(allocate=lambda: AbstractValue.Make(derive(default)), calc=calc),
                {system.abstract_parameter_ticket(AbstractParameterIndex(self._index))},
            )

    def get(self, context) -> Any:
        """The parameters in ``context`` (the system's own Context)."""
        return context.get_abstract_parameter(self._index).get_value()

    def set(self, context, parameters: Any) -> None:
        """Write ``parameters`` (of the default's type) into ``context``: from the next
        evaluation on, every output and update of that Context uses them."""
        if not isinstance(parameters, self._type):
            raise TypeError(
                f"parameters must be a {self._type.__name__}, got {type(parameters).__name__}"
            )
        context.get_mutable_abstract_parameter(self._index).set_value(parameters)

    def derived(self, context) -> Any:
        """``derive(parameters)`` for the parameters in ``context`` (cached)."""
        return self._derived.Eval(context)


class TunedSystem:
    """Mixin for a system whose tunables are one :class:`ContextParameters` at ``_tuned``:
    ``parameters`` (the default), ``get_parameters(context)``, ``set_parameters(context, p)``
    (from the next step or evaluation on, in that Context only)."""

    _tuned: ContextParameters

    @property
    def parameters(self):
        """The default parameters (each Context holds its own: :meth:`get_parameters`)."""
        return self._tuned.default

    def get_parameters(self, context):
        return self._tuned.get(context)

    def set_parameters(self, context, parameters) -> None:
        self._tuned.set(context, parameters)


class TunedLaw:
    """Mixin for a :class:`~lfd_drake.systems.ports.StateOutputs` Diagram whose ``law`` is a
    :class:`TunedSystem`: the same ``parameters``, ``get_parameters`` and ``set_parameters``,
    taking this Diagram's Context."""

    @property
    def parameters(self):
        return self.law.parameters

    def get_parameters(self, context):
        return self.law.get_parameters(self.GetSubsystemContext(self.law, context))

    def set_parameters(self, context, parameters) -> None:
        self.law.set_parameters(self.law_context(context), parameters)


class FieldLaw:
    """Mixin for a :class:`~lfd_drake.systems.ports.StateOutputs` Diagram whose ``law`` holds
    a learned field in its Context: the law's ``get_field`` and ``set_field``, taking this
    Diagram's Context."""

    def get_field(self, context):
        return self.law.get_field(self.GetSubsystemContext(self.law, context))

    def set_field(self, context, field) -> None:
        """Use ``field`` in ``context`` from the next evaluation on (the law's ``set_field``)."""
        self.law.set_field(self.law_context(context), field)
