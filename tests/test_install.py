"""`pip install .` (not editable) into a fresh virtual environment works from another folder."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parents[1]

IN_THE_INSTALL = """
import sys
from pathlib import Path

from pydrake.multibody.plant import MultibodyPlant

import lfd_drake
from lfd_drake.station.resources import add_package, model_url
from lfd_drake.station.robots import QuanserRehabRobot
from pydrake.multibody.parsing import PackageMap

installed = Path(lfd_drake.__file__).parent
assert installed.is_relative_to(sys.prefix), installed
urdf = Path(add_package(PackageMap.MakeEmpty()).ResolveUrl(model_url("quanser_rehab.urdf")))
assert urdf.is_relative_to(installed) and urdf.is_file(), urdf
plant = MultibodyPlant(time_step=1e-3)
robot = QuanserRehabRobot.add_to(plant)
plant.Finalize()
assert plant.num_positions() == 2 and robot.end_effector.name() == "handle"
print("\\n".join(sorted(
    str(p.relative_to(installed)) for p in installed.rglob("*")
    if p.is_file() and "__pycache__" not in p.parts
)))
"""


def shipped_files() -> set[str]:
    """Every file of the package, the models and the experiment files, as installed."""
    files = {str(p.relative_to(REPOSITORY)) for p in (REPOSITORY / "lfd_drake").rglob("*.py")}
    files = {name.removeprefix("lfd_drake/") for name in files}
    for folder in ("models", "diagrams"):
        files |= {
            f"{folder}/{p.relative_to(REPOSITORY / folder)}"
            for p in (REPOSITORY / folder).rglob("*")
            if p.is_file()
        }
    return files


@pytest.fixture
def venv(tmp_path):
    """A fresh virtual environment's folder, removed afterwards (about 1 GB with Drake)."""
    yield tmp_path / "venv"
    shutil.rmtree(tmp_path / "venv", ignore_errors=True)


@pytest.mark.slow
def test_a_non_editable_install_runs_a_shipped_experiment_from_another_folder(tmp_path, venv):
    """About 80 s: 35–50 s to install into a fresh venv, 20 s for one chapter 5 trial."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    source = tmp_path / "source"  # a clean copy: no build/ left from an earlier build
    source.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        shutil.copy(REPOSITORY / name, source)
    for name in ("lfd_drake", "models", "diagrams"):
        ignore = shutil.ignore_patterns("__pycache__")
        shutil.copytree(REPOSITORY / name, source / name, ignore=ignore)
    subprocess.run([sys.executable, "-m", "venv", venv], check=True, timeout=120)
    subprocess.run(
        [venv / "bin" / "python", "-m", "pip", "install", "--quiet", source],
        check=True,
        timeout=300,
        env=env,
        cwd=tmp_path,
    )
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()

    def run(*argv):
        return subprocess.run(
            argv, cwd=elsewhere, env=env, capture_output=True, text=True, timeout=300
        )

    checked = run(venv / "bin" / "python", "-c", IN_THE_INSTALL)
    assert checked.returncode == 0, checked.stderr
    assert set(checked.stdout.split()) == shipped_files()

    listed = run(venv / "bin" / "lfd-drake", "list")
    assert listed.returncode == 0 and "ch5_exp1_reaching" in listed.stdout, listed.stderr

    ran = run(
        venv / "bin" / "lfd-drake",
        "run",
        "ch5_exp1_reaching",
        "--trials",
        "release_A",
        "--out",
        "result",
    )
    assert ran.returncode == 0, ran.stderr
    result = json.loads((elsewhere / "result" / "result.json").read_text())
    assert [trial["name"] for trial in result["trials"]] == ["release_A"]


def test_every_package_folder_is_listed_for_setuptools():
    import tomllib

    listed = set(
        tomllib.loads((REPOSITORY / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    )
    folders = {
        ".".join(p.parent.relative_to(REPOSITORY).parts)
        for p in (REPOSITORY / "lfd_drake").rglob("__init__.py")
    }
    assert sorted(folders - listed) == []
