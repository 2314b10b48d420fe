"""``lfd-drake sweep``: every combination of a parameter grid × seeds as a task on Dask
distributed, one row per task in ``sweep.csv``.

Each task's seed comes from ``SeedSequence([sweep seed, combination, seed index])``, so the
results do not depend on scheduling or on the number of workers. A task that fails is a row
with its error, not the end of the sweep. Workers are separate processes that the nanny
restarts past a memory limit (trials run on kept Diagrams, so a worker's memory grows only
with the trial kinds it meets: see :mod:`lfd_drake.experiments.kept_diagrams`). A stopped sweep
keeps its finished tasks in a journal and the same sweep resumes from them
(:mod:`lfd_drake.analysis.sweep_journal`).
"""

from __future__ import annotations

import copy
import csv
import io
import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from lfd_drake.experiments import ConfigError, load_yaml
from lfd_drake.experiments.common import SimulationConfig
from lfd_drake.reporting.results import RunResult


@dataclass(frozen=True)
class Task:
    index: int
    parameters: dict
    seed: int


def parse_grid(items: list[str]) -> dict[str, list]:
    """``["tnvic.max_stiffness=900,1800", ...]`` → ``{"tnvic.max_stiffness": [900, 1800]}``;
    the values are read as one YAML flow list (numbers, true/false, strings, [lists])."""
    grid: dict[str, list] = {}
    for item in items:
        key, separator, values = item.partition("=")
        if not separator or not key or not values:
            raise ValueError(f"--grid {item!r}: expected key=value1,value2,…")
        if key in grid:
            raise ValueError(f"--grid {key}: given twice")
        try:
            grid[key] = yaml.safe_load(f"[{values}]")  # a YAML flow list: 1,2 or [0, 1],[2, 3]
        except yaml.YAMLError as error:
            raise ValueError(f"--grid {key}: values are not valid YAML: {error}") from None
    return grid


def set_path(data: dict, dotted: str, value) -> None:
    """Set ``a.b.0.c`` in nested mappings/lists; the path must already exist in the file."""
    *parents, last = dotted.split(".")
    node = data
    for part in parents:
        node = _child(node, part, dotted)
    if isinstance(node, list):
        node[_index(node, last, dotted)] = value
    elif isinstance(node, dict) and last in node:
        node[last] = value
    else:
        raise ValueError(f"--grid {dotted}: no such key in the experiment file{_moved(dotted)}")


def _moved(dotted: str) -> str:
    """The hint for a simulator key that Drake's config blocks replaced."""
    section, _, key = dotted.partition(".")
    moved = SimulationConfig.MOVED_KEYS.get(key) if section == "simulation" else None
    return "" if moved is None else f" (now simulation.{moved})"


def _index(node: list, part: str, dotted: str) -> int:
    if not part.isdigit() or int(part) >= len(node):
        raise ValueError(f"--grid {dotted}: {part!r} is not an index of a list of {len(node)}")
    return int(part)


def _child(node, part, dotted):
    if isinstance(node, list):
        return node[_index(node, part, dotted)]
    if isinstance(node, dict) and part in node:
        return node[part]
    raise ValueError(f"--grid {dotted}: no such key in the experiment file")


def make_tasks(grid: dict[str, list], seeds: int, sweep_seed: int) -> list[Task]:
    if seeds < 1:
        raise ValueError(f"--seeds must be ≥ 1, got {seeds}")
    keys = list(grid)
    tasks = []
    for combination, values in enumerate(itertools.product(*(grid[k] for k in keys))):
        for replicate in range(seeds):
            state = np.random.SeedSequence([sweep_seed, combination, replicate]).generate_state(1)
            tasks.append(Task(len(tasks), dict(zip(keys, values, strict=True)), int(state[0])))
    return tasks


def configure(data: dict, task: Task):
    """The experiment's typed config for one task (overrides applied, seed set)."""
    from lfd_drake.experiments import experiment_for
    from lfd_drake.io.config_file import from_mapping

    data = copy.deepcopy(data)
    for key, value in task.parameters.items():
        set_path(data, key, value)
    data["seed"] = task.seed
    experiment = experiment_for(data.get("experiment"), "sweep")
    return experiment, from_mapping(experiment.Config, data)


def run_task(data: dict, task: Task, package: str | None = None) -> dict:
    """Run one task; never raises: a failure is a row with its error. ``package``: the one
    that runs the experiment, registered in this (worker) process first."""
    row = {"task": task.index, **task.parameters, "seed": task.seed}
    try:
        if package is not None:
            from lfd_drake.experiments import register

            register(data.get("experiment"), package)
        experiment, config = configure(data, task)
        result = RunResult.from_json(experiment.run(config).summary)
    except Exception as error:  # noqa: BLE001 (a failed task is reported, not fatal)
        return row | {"passed": None, "error": f"{type(error).__name__}: {error}"}
    row |= {"passed": result.passed, "error": ""}
    if result.chosen_k is not None:
        row["chosen_k"] = result.chosen_k
    for name, value in result.criteria.items():
        row[f"criteria.{name}"] = value
    for name, value in result.observations.items():
        row[f"observations.{name}"] = value
    for trial in result.trials:
        for key, value in trial.numbers().items():
            row[f"{trial.name}.{key}"] = value
    return row


def sweep(
    config_path,
    grid: dict[str, list],
    seeds: int,
    workers: int,
    out_dir: Path,
    sweep_seed: int = 0,
    scheduler: str | None = None,
    progress: bool = True,
) -> list[dict]:
    """Run the sweep on Dask and write ``sweep.csv`` and ``sweep.png`` into ``out_dir``; the
    tasks a stopped run of the same sweep finished are taken from its journal, not run again
    (:mod:`~lfd_drake.analysis.sweep_journal`)."""
    data = load_yaml(config_path)
    tasks = make_tasks(grid, seeds, sweep_seed)
    try:
        configure(data, tasks[0])  # fail fast on a bad key or value, before any worker starts
    except ValueError as error:
        raise ConfigError(f"{config_path}: {error}") from None
    if workers < 1 and scheduler is None:
        raise ValueError(f"--workers must be ≥ 1, got {workers}")
    from lfd_drake.analysis.sweep_journal import SweepJournal, sweep_identity
    from lfd_drake.io.output_folder import check_output_folder

    experiment = data.get("experiment")
    check_output_folder(out_dir, "sweep", experiment)  # before any task runs
    from lfd_drake.experiments import EXPERIMENTS

    package = EXPERIMENTS[experiment]  # a worker knows the shipped ones, not the user's
    with SweepJournal(out_dir, sweep_identity(data, tasks, ("lfd_drake", package))) as journal:
        rows = [
            journal.finished[t.index] for t in tasks if _same_task(journal.finished.get(t.index), t)
        ]
        done = {row["task"] for row in rows}
        remaining = [task for task in tasks if task.index not in done]
        if progress and rows:
            print(f"sweep: {len(rows)} of {len(tasks)} tasks finished earlier ({journal.path})")
        if remaining:
            _run_remaining(data, remaining, package, workers, scheduler, progress, journal, rows)
        rows.sort(key=lambda row: row["task"])
        _write_results(out_dir, experiment, rows, grid)
        journal.remove()
    return rows


def _same_task(row: dict | None, task: Task) -> bool:
    """Whether a journal's ``row`` is ``task``'s: its seed and every parameter."""
    return (
        row is not None
        and row.get("seed") == task.seed
        and all(row.get(k) == v for k, v in task.parameters.items())
    )


def _run_remaining(data, tasks, package, workers, scheduler, progress, journal, rows) -> None:
    """Run ``tasks`` on Dask (each worker registering the experiment's ``package``), each
    finished row kept in ``journal`` and added to ``rows``."""
    from dask.distributed import Client, LocalCluster, as_completed
    from tqdm import tqdm

    cluster = None
    if scheduler is None:
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            memory_limit="4GiB",
        )
    client = Client(scheduler or cluster)
    try:
        shared = client.scatter(data, broadcast=True)
        futures = client.map(
            run_task, [shared] * len(tasks), tasks, [package] * len(tasks), pure=False
        )
        for future in tqdm(
            as_completed(futures), total=len(futures), disable=not progress, desc="sweep"
        ):
            row = future.result()
            journal.record(row)
            rows.append(row)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _write_results(out_dir, experiment, rows, grid) -> None:
    from lfd_drake.io.output_folder import output_folder

    with output_folder(out_dir, "sweep", experiment) as folder:
        write_rows(folder / "sweep.csv", rows)
        write_rows(
            folder / "criteria.csv",
            [
                {"criterion": name, "held": held, "tasks": total}
                for name, (held, total) in criterion_rates(rows).items()
            ],
        )
        summary_figure(folder / "sweep.png", rows, list(grid))


def criterion_rates(rows: list[dict]) -> dict[str, tuple[int, int]]:
    """Per criterion and observation: in how many of the tasks it held, of all tasks (a task
    that failed, or whose run did not check it, counts as not held)."""
    names = dict.fromkeys(
        key for row in rows for key in row if key.startswith(("criteria.", "observations."))
    )
    return {name: (sum(row.get(name) is True for row in rows), len(rows)) for name in names}


def write_rows(path: Path, rows: list[dict]) -> None:
    from lfd_drake.io.atomic import write_atomically

    columns = list(dict.fromkeys(key for row in rows for key in row))
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    write_atomically(path, text.getvalue())


def summary_figure(path: Path, rows: list[dict], keys: list[str]) -> None:
    """Over a grid: the pass rate per combination (over its seeds; failed tasks count as not
    passed). Over seeds alone: in how many seeds each criterion and observation held."""
    from lfd_drake.reporting.plotting import figure, save

    if not keys:
        rates = criterion_rates(rows)
        fig, axes = figure(1, 7.0, max(2.5, 0.3 * len(rates) + 1.0))
        ax = axes[0, 0]
        names = [name.split(".", 1)[1] for name in rates]
        ax.barh(range(len(rates)), [held for held, _ in rates.values()], color="tab:blue")
        ax.set_yticks(range(len(rates)), names, fontsize=7)
        ax.invert_yaxis()
        ax.set(xlabel="seeds in which it held", xlim=(0, len(rows)), title=f"{len(rows)} seeds")
        ax.grid(axis="x", alpha=0.3)
        save(fig, path)
        return
    groups: dict[str, list] = {}
    for row in rows:
        label = ", ".join(f"{k}={row[k]}" for k in keys)
        groups.setdefault(label, []).append(bool(row["passed"]))
    fig, axes = figure(1, max(6.0, 0.6 * len(groups)), 4.0)
    ax = axes[0, 0]
    ax.bar(range(len(groups)), [np.mean(v) for v in groups.values()], color="tab:blue")
    ax.set_xticks(range(len(groups)), list(groups), rotation=45, ha="right", fontsize=7)
    ax.set(ylabel="pass rate", ylim=(0, 1.05), title=f"{len(rows)} tasks")
    save(fig, path)
