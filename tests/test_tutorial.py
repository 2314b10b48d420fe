"""The tutorial notebook runs as the README says to run it: a copy executed in place with
``jupyter execute``, which leaves its outputs in the notebook, its figures inline."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]


def test_the_tutorial_runs_as_the_readme_says(tmp_path):
    text = (ROOT / "README.md").read_text()
    (block,) = [
        b for b in re.findall(r"```sh\n(.*?)```", text, flags=re.S) if "jupyter execute" in b
    ]
    commands = [line.split("#")[0].strip() for line in block.splitlines() if line.strip()]
    shutil.copytree(ROOT / "docs", tmp_path / "docs")
    scripts = Path(sys.executable).parent
    for command in commands:
        argv = command.replace(".venv/bin/", f"{scripts}/").split()
        done = subprocess.run(argv, capture_output=True, text=True, timeout=900, cwd=tmp_path)
        assert done.returncode == 0, (command, done.stderr[-3000:])
    notebook = nbformat.read(tmp_path / commands[-1].split()[-1], as_version=4)
    outputs = [o for cell in notebook.cells if cell.cell_type == "code" for o in cell.outputs]
    printed = "".join(o.get("text", "") for o in outputs)
    assert "mm from the goal" in printed and "Meshcat: http://" in printed
    assert "residual force at the target" in printed
    assert "'shoulder'" in printed and "'elbow'" in printed  # the arm it wrote, not a shipped one
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) == 1  # the figure, inline
    for name in ("my_reach.csv", "my_field.npz", "my_arm.urdf", "replay.html"):
        assert (tmp_path / "tutorial_output" / name).is_file()
