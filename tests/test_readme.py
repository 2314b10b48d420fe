import re
import subprocess
import sys
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_python_example_runs(tmp_path):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "README has no Python example"
    script = tmp_path / "example.py"
    script.write_text(blocks[0])
    assert len(blocks[0].strip().splitlines()) <= 30
    done = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    position = [float(v) for v in re.findall(r"-?\d+\.\d+(?:e-?\d+)?", done.stdout)]
    # The assisted robot ends at the demonstrated goal (0.1, 0) despite the patient's aim.
    assert abs(position[0] - 0.1) < 0.01 and abs(position[1]) < 0.01
