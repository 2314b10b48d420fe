import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"
DOCS = README.parent / "docs"
PYTHON_API = DOCS / "python_api.md"


def python_example() -> str:
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "README has no Python example"
    return blocks[0]


def run_example(tmp_path, example: str) -> None:
    """Run it as a user would from the repository's root, in a copy (it writes a model file):
    the assisted robot ends at the demonstrated goal B despite the patient's aim."""
    shutil.copytree(README.parent / "diagrams", tmp_path / "diagrams")
    script = tmp_path / "example.py"
    script.write_text(example)
    done = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=300, cwd=tmp_path
    )
    assert done.returncode == 0, done.stderr
    position = [float(v) for v in re.findall(r"-?\d+\.\d+(?:e-?\d+)?", done.stdout)]
    assert abs(position[0] - 0.10) < 0.01 and abs(position[1] - 0.04) < 0.01
    assert (tmp_path / "reaches_gmr.npz").is_file()


def test_readme_python_example_runs(tmp_path):
    example = python_example()
    code = [
        line
        for line in example.splitlines()
        if line.strip() and not line.startswith(("from ", "import "))
    ]
    assert len(code) < 20  # builds and runs the Diagram in under 20 lines, imports aside
    run_example(tmp_path, example)


def test_readme_python_example_runs_on_an_own_robot(tmp_path):
    text = README.read_text()
    (own,) = re.findall(r"`(rig = QuanserRig\.add_to\(builder, robot=.*?\)\))`", text)
    (shipped,) = re.findall(r"^rig = QuanserRig\.add_to\(builder\).*$", python_example(), re.M)
    (imported,) = re.findall(r"`(from lfd_drake\.station import RobotDescription)`", text)
    shutil.copy(README.parent / "tests" / "table_arm.urdf", tmp_path / "my_arm.urdf")
    run_example(tmp_path, f"{imported}\n" + python_example().replace(shipped, own))


def test_readme_station_example_runs_on_an_own_robot(tmp_path):
    """The second block: the station's exported ports alone, a spring pulling the passive
    arm to its anchor."""
    blocks = re.findall(r"```python\n(.*?)```", PYTHON_API.read_text(), flags=re.S)
    (example,) = [block for block in blocks if "Station.add_to" in block]
    code = [
        line
        for line in example.splitlines()
        if line.strip() and not line.startswith(("from ", "import "))
    ]
    assert len(code) < 20
    shutil.copy(README.parent / "tests" / "table_arm.urdf", tmp_path / "my_arm.urdf")
    (tmp_path / "example.py").write_text(example)
    done = subprocess.run(
        [sys.executable, "example.py"], capture_output=True, text=True, timeout=300, cwd=tmp_path
    )
    assert done.returncode == 0, done.stderr
    position = [float(v) for v in re.findall(r"-?\d+\.\d+(?:e-?\d+)?", done.stdout)]
    assert abs(position[0] - 0.05) < 1e-3 and abs(position[1] + 0.02) < 1e-3


def _layout_tree() -> list[Path]:
    """The folders docs/layout.md's tree names, as paths from the repository's root."""
    text = (DOCS / "layout.md").read_text()
    block = re.search(r"# Layout\n.*?```\n(.*?)```", text, flags=re.S).group(1)
    folders, stack = [], []
    for line in block.splitlines():
        name = line.strip().split()[0]
        depth = (len(line) - len(line.lstrip())) // 2
        stack[depth:] = [name.rstrip("/")]
        folders.append(Path(*stack))
    return folders


def test_readme_layout_tree_matches_the_code():
    root = README.parent
    named = _layout_tree()
    assert [p for p in named if not (root / p).is_dir()] == []
    packages = {p.parent.relative_to(root) for p in (root / "lfd_drake").rglob("__init__.py")} - {
        Path("lfd_drake")
    }
    assert sorted(packages - set(named)) == []


def test_the_quick_start_runs_as_written(tmp_path):
    """The README's quick start, line by line as a user types it from the repository's root
    (``.venv/bin/`` is this environment's): each command succeeds, and the report exists."""
    text = README.read_text()
    (block,) = re.findall(r"## Quick start.*?```sh\n(.*?)```", text, flags=re.S)
    shutil.copytree(README.parent / "diagrams", tmp_path / "diagrams")
    scripts = Path(sys.executable).parent
    commands = [line.split("#")[0].strip() for line in block.splitlines() if line.strip()]
    assert [c.split()[-1] for c in commands[:1]] == ["results"]
    assert [c.split()[1] for c in commands[1:]] == ["learn", "inspect", "run", "report"]
    for command in commands:
        argv = command.replace(".venv/bin/", f"{scripts}/").split()
        done = subprocess.run(argv, capture_output=True, text=True, timeout=600, cwd=tmp_path)
        ran = 1 if argv[1] == "run" else 0  # the run: "ends passed = False with exit code 1"
        assert done.returncode == ran, (command, done.stdout[-2000:], done.stderr[-2000:])
    result = json.loads((tmp_path / "results" / "mine" / "result.json").read_text())
    failed = [name for name, held in result["criteria"].items() if not held]
    assert failed == ["velocity_approaches_demonstration"] and "`" + failed[0] + "`" in text
    assert [t["name"] for t in result["trials"]] == ["release_A"]
    assert result["trials"][0]["reached_goal"]
    assert (tmp_path / "results" / "mine" / "index.html").is_file()


def test_every_link_of_the_readme_and_the_docs_leads_to_a_file():
    broken = []
    for page in [README, *sorted(DOCS.glob("*.md"))]:
        for link in re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", page.read_text()):
            if not link.startswith(("http://", "https://")) and not (page.parent / link).exists():
                broken.append(f"{page.name}: {link}")
    assert broken == []
    assert len(re.findall(r"\]\(docs/", README.read_text())) >= 10  # the README links them all
