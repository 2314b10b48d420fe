"""A mistyped key in an experiment file is reported before the heavy imports: the figures
(matplotlib.pyplot), scikit-learn, cvxpy and numba (about 2.4 s of imports on this box) wait
for a run that will happen. (pydrake's parsing imports matplotlib itself, not pyplot.)"""

import subprocess
import sys
from pathlib import Path

import pytest

DIAGRAMS = Path(__file__).resolve().parents[2] / "diagrams"
HEAVY = ("matplotlib.pyplot", "sklearn", "cvxpy", "numba", "lfd_drake.reporting.plotting")
PROBE = """
import sys
from lfd_drake.cli import main
code = main(["run", sys.argv[1], "--out", sys.argv[2]])
print(code, *[name for name in {heavy!r} if name in sys.modules])
"""


@pytest.mark.parametrize(
    "name", ["ch3_pick_and_place", "ch4_tnvic_gaps", "ch5_exp1_reaching", "ch5_exp3_tens"]
)
def test_a_mistyped_key_is_reported_without_the_heavy_imports(tmp_path, name):
    text = (DIAGRAMS / f"{name}.yaml").read_text()
    assert "\nseed:" in text
    typo = tmp_path / "typo.yaml"
    typo.write_text(text.replace("\nseed:", "\nsed:", 1))
    done = subprocess.run(
        [sys.executable, "-c", PROBE.format(heavy=HEAVY), str(typo), str(tmp_path / "out")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.stdout.split() == ["2"], done.stdout  # exit 2, none of HEAVY imported
    assert "sed: unknown key" in done.stderr
    assert not (tmp_path / "out").exists()
