"""``lfd-drake bench``: speed and memory figures, each against its target (issue targets).

Every comparison is measured side by side in one process; times are medians over repeats.
The machine is shared and noisy: read the ratios, not single numbers.
"""

from __future__ import annotations

import gc
import itertools
import resource
import statistics
import time
from dataclasses import asdict, dataclass

import numpy as np


@dataclass
class Figure:
    name: str
    value: float
    unit: str
    target: str  # e.g. "<= 2.0"
    met: bool

    @classmethod
    def at_most(cls, name, value, unit, limit):
        return cls(name, float(value), unit, f"<= {limit:g}", bool(value <= limit))

    @classmethod
    def at_least(cls, name, value, unit, limit):
        return cls(name, float(value), unit, f">= {limit:g}", bool(value >= limit))

    @classmethod
    def report(cls, name, value, unit):
        return cls(name, float(value), unit, "reported", True)


def _median_seconds(function, repeats: int) -> float:
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


def _per_call(function, calls: int, repeats: int) -> float:
    return _median_seconds(lambda: [function() for _ in range(calls)], repeats) / calls


def _is_pydrake(callable_) -> bool:
    owner = getattr(callable_, "__self__", None)
    module = getattr(callable_, "__module__", None) or type(owner).__module__
    return bool(module) and module.startswith("pydrake")


def python_callbacks(function) -> int:
    """How many times Drake's C++ called into Python while ``function()`` advanced a
    Simulator: the Python outputs, updates and derivatives of its Diagram, entered from
    ``Simulator.AdvanceTo`` or from a port that a callback evaluated (Python's own calls,
    generators and builtins calling back are not counted)."""
    import inspect
    import sys

    count, in_c, advancing = 0, [], [0]

    def profile(frame, event, arg):
        nonlocal count
        if event == "c_call":
            in_c.append((frame, _is_pydrake(arg)))
            if getattr(arg, "__name__", "") == "AdvanceTo":
                advancing[0] += 1
        elif event in ("c_return", "c_exception") and in_c:
            in_c.pop()
            if getattr(arg, "__name__", "") == "AdvanceTo":
                advancing[0] -= 1
        elif event == "call" and advancing[0] and in_c:
            caller, from_drake = in_c[-1]
            generator = frame.f_code.co_flags & inspect.CO_GENERATOR
            if from_drake and frame.f_back is caller and not generator:
                count += 1

    previous = sys.getprofile()
    sys.setprofile(profile)
    try:
        function()
    finally:
        sys.setprofile(previous)
    return count


def _rss_bytes() -> int:
    with open("/proc/self/statm") as stream:
        return int(stream.read().split()[1]) * resource.getpagesize()


def _bare_plant_seconds(duration: float, integrator, python_actuation: bool = False) -> float:
    """Wall time for ``duration`` of the Quanser plant at 1 kHz with a constant zero input
    (Drake's C++ source) under ``integrator``; or with that zero computed by one Python output
    port from the plant state, the least a Python LeafSystem adds to each step."""
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.systems.framework import DiagramBuilder, LeafSystem
    from pydrake.systems.primitives import ConstantVectorSource

    from lfd_drake.station.quanser_rig import configured_simulator
    from lfd_drake.station.robots import QuanserRehabRobot

    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, time_step=1e-3)
    QuanserRehabRobot.add_to(plant)
    plant.Finalize()
    zero = np.zeros(plant.num_actuators())
    if python_actuation:

        class ZeroActuation(LeafSystem):
            def __init__(self):
                super().__init__()
                state = self.DeclareVectorInputPort("state", plant.num_multibody_states())
                self.DeclareVectorOutputPort(
                    "actuation",
                    len(zero),
                    lambda context, output: output.SetFromVector(
                        zero + 0.0 * state.Eval(context)[0]
                    ),
                    prerequisites_of_calc={state.ticket()},
                )

        source = builder.AddSystem(ZeroActuation())
        builder.Connect(plant.get_state_output_port(), source.get_input_port())
    else:
        source = builder.AddSystem(ConstantVectorSource(zero))
    builder.Connect(source.get_output_port(), plant.get_actuation_input_port())
    simulator = configured_simulator(builder.Build(), 1e-3, integrator)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(duration)
    return time.perf_counter() - start


def shipped_files() -> list:
    """The shipped experiment file of every registered experiment that has one."""
    from lfd_drake.experiments import EXPERIMENTS
    from lfd_drake.station.resources import experiment_file, shipped_experiments

    shipped = set(shipped_experiments())
    return [experiment_file(name) for name in EXPERIMENTS if name in shipped]


def offered_loops(files) -> list:
    """Every loop the experiments of ``files`` offer bench (:meth:`Experiment.bench_loops`),
    in the files' order."""
    from lfd_drake.experiments import experiment_for, load_experiment

    loops = []
    for path in files:
        config, _ = load_experiment(path)
        loops += experiment_for(config.experiment).bench_loops(config)
    return loops


def _prepared(loops, part: str) -> list:
    """The loops that offer ``part``, each prepared (its model learned) before any is timed."""
    offering = [loop for loop in loops if getattr(loop, part) is not None]
    for loop in offering:
        loop.prepare()
    return offering


def closed_loop(repeats: int, loops) -> list[Figure]:
    """Each offered loop's ``trial`` against the bare plant under the same simulator settings
    (the Quanser's, with a constant zero input), then what one Python output port costs."""
    figures = []
    for loop in _prepared(loops, "trial"):
        ours, plant = [], []
        for _ in range(repeats):
            ours.append(_median_seconds(loop.trial, 1))
            plant.append(_bare_plant_seconds(loop.duration, loop.simulator_config))
        ours_s, plant_s = statistics.median(ours), statistics.median(plant)
        steps = loop.duration / 1e-3
        name = loop.name
        ratio = f"{name}: wall time / bare plant"
        real_time = f"{name}: real-time factor"
        figures += [
            Figure.report(ratio, ours_s / plant_s, "×")
            if loop.plant_ratio_target is None
            else Figure.at_most(ratio, ours_s / plant_s, "×", loop.plant_ratio_target),
            Figure.report(real_time, loop.duration / ours_s, "×")
            if loop.real_time_target is None
            else Figure.at_least(real_time, loop.duration / ours_s, "×", loop.real_time_target),
            Figure.report(
                f"{name}: cost per 1 ms step above the bare plant",
                1e6 * (ours_s - plant_s) / steps,
                "µs",
            ),
            Figure.report(
                f"{name}: calls from Drake into Python per 1 ms step",
                python_callbacks(loop.trial) / steps,
                "",
            ),
        ]
    # What a 1 kHz Python LeafSystem costs at the least, side by side.
    duration, steps = 10.0, 1e4
    bare, python = [], []
    for _ in range(repeats):
        bare.append(_bare_plant_seconds(duration, "explicit_euler"))
        python.append(_bare_plant_seconds(duration, "explicit_euler", python_actuation=True))
    figures += [
        Figure.report("bare plant, per 1 ms step", 1e6 * statistics.median(bare) / steps, "µs"),
        Figure.report(
            "one Python output port evaluated at each step (plant input)",
            1e6 * (statistics.median(python) - statistics.median(bare)) / steps,
            "µs",
        ),
    ]
    return figures


def controller_tick(repeats: int, loops) -> list[Figure]:
    """Each offered loop's controller tick: its assistance systems alone at 1 kHz, driven by a
    recorded 10 s trial (:mod:`~lfd_drake.analysis.controller_tick`): tick percentiles in µs;
    target: the 99.9th percentile ≤ 250 µs (a 1 kHz loop with a 4× margin)."""
    from lfd_drake.analysis.controller_tick import percentiles

    figures = []
    for loop in _prepared(loops, "tick"):
        ticks = np.concatenate([loop.tick(10.0) for _ in range(max(1, repeats // 2))])
        for label, value in percentiles(ticks).items():
            name = f"{loop.tick_name}, {label}"
            if label == "99.9th percentile":
                figures.append(Figure.at_most(name, value, "µs", 250.0))
            else:
                figures.append(Figure.report(name, value, "µs"))
    return figures


def gmr_queries(repeats: int) -> list[Figure]:
    from gmr import GMM

    from lfd_drake.learning import Gmr

    rng = np.random.default_rng(0)
    k, d = 10, 3
    weights = rng.dirichlet(np.ones(k))
    means = np.column_stack([rng.normal(size=(k, 2)), np.linspace(0, 10, k)])
    factors = rng.normal(size=(k, d, d))
    covariances = factors @ np.swapaxes(factors, 1, 2) + 0.1 * np.eye(d)
    ours = Gmr(weights, means, covariances)
    peer = GMM(n_components=k, priors=weights, means=means, covariances=covariances)
    one = _per_call(lambda: ours.evaluate(4.2), 2000, repeats)
    peer_one = _per_call(lambda: peer.condition([2], [4.2]).to_mvn(), 200, repeats)
    times = np.linspace(0, 10, 10_000)
    batch = _median_seconds(lambda: ours.evaluate(times), repeats)
    return [
        Figure.at_most(
            "GMR query, one t (mean, derivative, covariance), K = 10", 1e6 * one, "µs", 10.0
        ),
        Figure.at_least(
            "GMR query speed-up over gmr's condition().to_mvn()", peer_one / one, "×", 50.0
        ),
        Figure.at_most("GMR query, 10⁴ times", 1e3 * batch, "ms", 5.0),
    ]


def _reach(samples: int, n: int = 2):
    from lfd_drake.learning.arc_length import Demonstration

    t = np.linspace(0.0, 4.0, max(2000, 4 * samples))
    s = 3 * (t / 4) ** 2 - 2 * (t / 4) ** 3
    x = np.column_stack([-0.1 + 0.2 * s, 0.06 * np.sin(np.pi * s)])
    v = np.gradient(x, t, axis=0)
    tangent = v / np.maximum(np.linalg.norm(v, axis=1, keepdims=True), 1e-12)
    forces = (3.0 * np.sin(np.pi * s))[:, None] * tangent + np.column_stack(
        [0 * s, 2.0 * np.sin(2 * np.pi * s)]
    )
    return Demonstration.checked(x, v, forces)


def fields(repeats: int) -> list[Figure]:
    from lfd_drake.learning.arc_length import resample_by_arc_length
    from lfd_drake.learning.potential_field import PotentialFieldParameters, learn_potential_field
    from lfd_drake.learning.velocity_field import VelocityField

    figures, learn_seconds = [], {}
    for m in (100, 200, 500, 1000, 2000):
        demo = _reach(m)
        parameters = PotentialFieldParameters(samples=m)
        learn_seconds[m] = _median_seconds(
            lambda d=demo, p=parameters: learn_potential_field([d], p), 1
        )
        if m in (200, 2000):
            potential = learn_potential_field([demo], parameters)
            velocity = VelocityField.from_demonstrations(
                [resample_by_arc_length(demo, m)], 0.02, 0.03
            )
            # A new x at every call (as in a control loop), near the demonstrated path.
            offsets = np.random.default_rng(0).normal(0.0, 0.01, (499, 2))
            along = np.linspace(0, len(demo.positions) - 1, 499).astype(int)
            points = itertools.cycle(list(demo.positions[along] + offsets))

            def both(u=potential, v=velocity, points=points):
                x = next(points)
                return u.force(x), v.desired_velocity(x)

            query = _per_call(both, 500, repeats)
            figures.append(
                Figure.at_most(
                    f"field query (force + desired velocity), M = {m}",
                    1e6 * query,
                    "µs",
                    5.0 if m == 200 else 20.0,  # issue 27's targets
                )
            )
    figures.append(
        Figure.at_most("potential-field learning, M = 200", learn_seconds[200], "s", 1.0)
    )
    figures.append(
        Figure.at_most("potential-field learning, M = 1000", learn_seconds[1000], "s", 5.0)
    )
    for m in (100, 500, 2000):
        figures.append(Figure.report(f"potential-field learning, M = {m}", learn_seconds[m], "s"))
    growth = np.polyfit(np.log(list(learn_seconds)), np.log(list(learn_seconds.values())), 1)[0]
    figures.append(
        Figure.report("potential-field learning growth exponent (time ∝ M^p)", growth, "p")
    )
    return figures


def learning(repeats: int) -> list[Figure]:
    from sklearn.mixture import GaussianMixture

    from lfd_drake.io import read_lasa
    from lfd_drake.learning import fit_gmm

    # 7 × 1000 samples ξ = [x; t], in millimetres as the data set gives them
    data = np.vstack([np.column_stack([1000 * d.positions, d.times]) for d in read_lasa("Angle")])
    ours = _median_seconds(lambda: fit_gmm(data), repeats)
    plain = _median_seconds(
        lambda: [GaussianMixture(k, random_state=0).fit(data).bic(data) for k in range(1, 13)],
        repeats,
    )
    return [
        Figure.at_most(
            "BIC selection, LASA Angle (7 × 1000), K = 1..12 (stops past the minimum)",
            ours,
            "s",
            1.0,
        ),
        Figure.report("plain scikit-learn sweep, same data and K range", plain, "s"),
    ]


def memory(loops) -> list[Figure]:
    """RSS growth over 100 short trials (seeds 0–99) on the Diagram kept for their kind, and
    over 100 rebuilds of a Diagram, for every loop that offers them; then each loop's long
    trial, and the bench process's peak RSS."""
    figures = []
    parts = [
        (f"RSS growth over 100 {loop.short_trial_name}", loop.short_trial, 10.0)
        for loop in _prepared(loops, "short_trial")
    ]
    parts += [
        (
            f"RSS growth over 100 rebuilds of {loop.rebuild_name}",
            lambda seed, r=loop.rebuild: r(),
            None,
        )
        for loop in _prepared(loops, "rebuild")
    ]
    for name, step, limit in parts:
        for seed in range(5):
            step(seed)
        gc.collect()
        before = _rss_bytes()
        for seed in range(100):
            step(seed)
        gc.collect()
        growth = (_rss_bytes() - before) / 2**20
        figures.append(
            Figure.report(name, growth, "MiB")
            if limit is None
            else Figure.at_most(name, growth, "MiB", limit)
        )
    for loop in _prepared(loops, "long_trial"):
        loop.long_trial()
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return [
        Figure.report("peak RSS of the bench process after the long trials", peak, "MiB"),
        *figures,
    ]


GROUPS = {"gmr": gmr_queries, "fields": fields, "learning": learning}
LOOP_GROUPS = {"closed_loop": closed_loop, "tick": controller_tick}


def run(repeats: int = 5, groups=None, progress=None, files=None) -> list[Figure]:
    """The figures of ``groups`` (all by default); the loop groups (closed loop, tick, memory)
    on what the experiments of ``files`` offer (every shipped file by default)."""
    say = progress or (lambda message: None)
    loops = None
    figures = []
    for name in groups or ["closed_loop", "tick", *GROUPS, "memory"]:
        say(name)
        if name in GROUPS:
            figures += GROUPS[name](repeats)
            continue
        if loops is None:
            loops = offered_loops(shipped_files() if files is None else files)
        figures += memory(loops) if name == "memory" else LOOP_GROUPS[name](repeats, loops)
    return figures


def table(figures: list[Figure]) -> str:
    width = max(len(f.name) for f in figures)
    lines = [f"{'figure':<{width}}  {'value':>12}  unit  target     met"]
    for f in figures:
        lines.append(
            f"{f.name:<{width}}  {f.value:>12.4g}  {f.unit:<4}  {f.target:<9}  "
            f"{'yes' if f.met else 'NO'}"
        )
    return "\n".join(lines)


def as_json(figures: list[Figure]) -> dict:
    return {f.name: {k: v for k, v in asdict(f).items() if k != "name"} for f in figures}
