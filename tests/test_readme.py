import re
import shutil
import subprocess
import sys
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_example_runs(tmp_path):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "README has no Python example"
    code = [
        line
        for line in blocks[0].splitlines()
        if line.strip() and not line.startswith(("from ", "import "))
    ]
    assert len(code) < 20  # builds and runs the Diagram in under 20 lines, imports aside
    # Run it as a user would from the repository's root, in a copy (it writes a model file).
    shutil.copytree(README.parent / "diagrams", tmp_path / "diagrams")
    script = tmp_path / "example.py"
    script.write_text(blocks[0])
    done = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=300, cwd=tmp_path
    )
    assert done.returncode == 0, done.stderr
    position = [float(v) for v in re.findall(r"-?\d+\.\d+(?:e-?\d+)?", done.stdout)]
    # The assisted robot ends at the demonstrated goal B despite the patient's aim.
    assert abs(position[0] - 0.10) < 0.01 and abs(position[1] - 0.04) < 0.01
    assert (tmp_path / "reaches_gmr.npz").is_file()
