"""Local stability of the experiments' closed loops, as simulated.

The robot is a discrete ``MultibodyPlant`` and every controller updates at the same period h;
the PIDs' integrals and the energy tank are continuous states integrated by the simulator's
integrator over each step. The honest linear object is therefore the **discrete step map** of
the whole Diagram, ``z_{k+1} = Φ(t_k, z_k)`` over every numeric state z (discrete and
continuous), as one :class:`~pydrake.systems.analysis.Simulator` step computes it. Its
Jacobian ``A = ∂Φ/∂z`` at an operating point (a state the trial passed through) gives the
local modes: eigenvalues λ of A, spectral radius ρ(A) = max |λ|; the loop is locally
(asymptotically) stable when ρ < 1, with margin 1 − ρ. A mode's continuous equivalent is
s = ln(λ)/h: frequency |s|/2π (Hz) and damping ratio −Re(s)/|s|.

A is taken by Drake's AutoDiffXd where every system of the Diagram is scalar-convertible
(:class:`AutoDiffStepMap`: one step of the converted Diagram, integrators included), and by
central finite differences of one float simulator step otherwise (:class:`StepMap`, for a
Diagram holding a float-only system). The two agree on the shipped closed loops of chapters
3, 4 and 5 (``tests/analysis/test_stability.py``), and where a Diagram is also purely
discrete Drake's ``Linearize`` gives the same A. States that feed no
other state (monitors, fault timers) do not take part in the loop and are left out: their
rows are decoupled and their eigenvalues (1 for a counter) say nothing about the loop.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray


@dataclass
class LoopModes:
    """The local modes of one closed loop at one operating point."""

    loop: str
    time_s: float
    spectral_radius: float
    eigenvalues: NDArray[np.complex128]
    states: list[str]
    time_step: float
    parameters: dict = field(default_factory=dict)

    @property
    def margin(self) -> float:
        return 1.0 - self.spectral_radius

    def modes(self) -> list[dict]:
        """Each eigenvalue as a continuous mode: natural frequency |s|/2π (Hz), damping ratio,
        the oscillation frequency |Im s|/2π (Hz, at most the Nyquist frequency 1/2h of the
        step) and |λ|. A fast, well-damped mode has a natural frequency above Nyquist: it
        measures how fast the mode decays (a real λ near 0), not an oscillation."""
        out = []
        for lam in self.eigenvalues:
            magnitude = abs(lam)
            if magnitude < 1e-12:
                out.append(
                    {"abs": 0.0, "eigenvalue": [0.0, 0.0], "frequency_Hz": None, "damping": 1.0}
                )
                continue
            s = np.log(complex(lam)) / self.time_step
            out.append(
                {
                    "abs": float(magnitude),
                    "eigenvalue": [float(np.real(lam)), float(np.imag(lam))],
                    "frequency_Hz": float(abs(s) / (2.0 * np.pi)),
                    "oscillation_Hz": float(abs(s.imag) / (2.0 * np.pi)),
                    "damping": float(-s.real / abs(s)) if abs(s) > 0 else 0.0,
                }
            )
        return out

    def summary(self) -> dict:
        modes = [m for m in self.modes() if m["frequency_Hz"] is not None]
        slowest = min(modes, key=lambda m: m["frequency_Hz"]) if modes else None
        fastest = max(modes, key=lambda m: m["frequency_Hz"]) if modes else None
        dominant = max(self.modes(), key=lambda m: m["abs"]) if modes else None
        return {
            "loop": self.loop,
            "time_s": self.time_s,
            "spectral_radius": self.spectral_radius,
            "margin": self.margin,
            "states": len(self.states),
            "time_step_s": self.time_step,
            "dominant_mode": dominant,
            "slowest_mode": slowest,
            "fastest_mode": fastest,
            "parameters": self.parameters,
        }


def _state_names(diagram) -> list[str]:
    """A name per numeric state, in the order of :func:`get_state`: ``system:x[i]`` for a
    continuous state, ``system:d<group>[i]`` for a discrete one; ``system`` is the path below
    the root (``tnvic/law`` for a law inside the ``tnvic`` Diagram)."""
    context = diagram.CreateDefaultContext()
    continuous, discrete = [], []
    root = diagram.GetSystemPathname()
    for system in _leaf_systems(diagram):
        sub = system.GetMyContextFromRoot(context)
        name = system.GetSystemPathname()[len(root) :].strip(":").replace("::", "/")
        continuous += [f"{name}:x[{i}]" for i in range(sub.num_continuous_states())]
        for g in range(sub.num_discrete_state_groups()):
            size = sub.get_discrete_state(g).size()
            discrete += [f"{name}:d{g}[{i}]" for i in range(size)]
    return continuous + discrete


def _leaf_systems(diagram):
    from pydrake.systems.framework import Diagram

    out = []
    for system in diagram.GetSystems():
        out += _leaf_systems(system) if isinstance(system, Diagram) else [system]
    return out


def get_state(context) -> NDArray[np.float64]:
    """Every numeric state of a root context: continuous, then each discrete group."""
    discrete = context.get_discrete_state()
    return np.concatenate(
        [context.get_continuous_state_vector().CopyToVector()]
        + [discrete.get_vector(g).CopyToVector() for g in range(discrete.num_groups())]
    )


def set_state(context, z: NDArray[np.float64]) -> None:
    nc = context.num_continuous_states()
    context.SetContinuousState(z[:nc])
    discrete = context.get_mutable_discrete_state()
    offset = nc
    for g in range(discrete.num_groups()):
        vector = discrete.get_mutable_vector(g)
        vector.SetFromVector(z[offset : offset + vector.size()])
        offset += vector.size()


class StepMap:
    """``Φ(t, z)``: one simulator step of ``diagram`` from state z at time t (a multiple of h),
    with the experiment's ``integrator`` for the continuous states; its Jacobian by central
    differences."""

    method = "finite differences"

    def __init__(self, diagram, time_step: float, integrator="explicit_euler") -> None:
        from lfd_drake.station.quanser_rig import configured_simulator

        self.diagram = diagram
        self.time_step = time_step
        self.simulator = configured_simulator(diagram, time_step, integrator)
        self.names = _state_names(diagram)

    def __call__(self, t: float, z: NDArray[np.float64], start_context) -> NDArray[np.float64]:
        context = self.simulator.get_mutable_context()
        context.SetTimeStateAndParametersFrom(start_context)
        context.SetTime(t)
        set_state(context, z)
        self.simulator.Initialize()
        self.simulator.AdvanceTo(t + self.time_step)
        return get_state(context)

    def jacobian(self, context, relative: float = 1e-6) -> NDArray[np.float64]:
        """∂Φ/∂z at ``context`` (its time and state), by central differences. A state that
        is not a finite number (a monitor's "not yet" NaN) is held: its row and column are 0."""
        t, z = context.get_time(), get_state(context)
        a = np.zeros((z.size, z.size))
        for j in np.flatnonzero(np.isfinite(z)):
            step = relative * max(1.0, abs(z[j]))
            plus, minus = z.copy(), z.copy()
            plus[j] += step
            minus[j] -= step
            a[:, j] = (self(t, plus, context) - self(t, minus, context)) / (2.0 * step)
        return np.where(np.isfinite(a), a, 0.0)


class AutoDiffStepMap:
    """``∂Φ/∂z`` by Drake's AutoDiffXd: ``diagram`` converted once; each Jacobian is one step
    of a ``Simulator_[AutoDiffXd]`` with the experiment's ``integrator`` from the state z
    seeded with unit derivatives. Raises when a system of the Diagram does not convert."""

    method = "AutoDiffXd"

    def __init__(self, diagram, time_step: float, integrator="explicit_euler") -> None:
        from lfd_drake.station.quanser_rig import configured_simulator

        self.time_step = time_step
        self.names = _state_names(diagram)
        self.simulator = configured_simulator(diagram.ToAutoDiffXd(), time_step, integrator)

    def jacobian(self, context) -> NDArray[np.float64]:
        from pydrake.autodiffutils import ExtractGradient, InitializeAutoDiff

        start = self.simulator.get_mutable_context()
        start.SetTimeStateAndParametersFrom(context)
        set_state(start, InitializeAutoDiff(get_state(context)).ravel())
        self.simulator.Initialize()
        self.simulator.AdvanceTo(context.get_time() + self.time_step)
        a = ExtractGradient(get_state(self.simulator.get_context()))
        return np.where(np.isfinite(a), a, 0.0)


def step_map(diagram, time_step: float, integrator="explicit_euler"):
    """Drake's AutoDiffXd step map where every system of ``diagram`` converts, else the
    finite-difference one."""
    try:
        return AutoDiffStepMap(diagram, time_step, integrator)
    except RuntimeError:
        return StepMap(diagram, time_step, integrator)


def loop_states(a: NDArray[np.float64], tolerance: float = 1e-9) -> NDArray[np.int64]:
    """Indices of the states that take part in the loop: repeatedly drop every state that
    feeds no other kept state (its column is zero off the diagonal) or is fed by none (its
    row is): A is then block-triangular and the dropped state's eigenvalue A_jj is not one of
    the loop's."""
    keep = np.arange(a.shape[0])
    while keep.size:
        sub = np.abs(a[np.ix_(keep, keep)])
        np.fill_diagonal(sub, 0.0)
        coupled = (sub.max(axis=0) > tolerance) & (sub.max(axis=1) > tolerance)
        if coupled.all():
            break
        keep = keep[coupled]
    return keep


def modes_of(
    loop: str, a: NDArray[np.float64], names: list[str], time_s: float, h: float, parameters
) -> LoopModes:
    keep = loop_states(a)
    eig = np.linalg.eigvals(a[np.ix_(keep, keep)]) if keep.size else np.zeros(0, complex)
    return LoopModes(
        loop=loop,
        time_s=float(time_s),
        spectral_radius=float(np.max(np.abs(eig))) if eig.size else 0.0,
        eigenvalues=eig,
        states=[names[i] for i in keep],
        time_step=h,
        parameters=dict(parameters),
    )
