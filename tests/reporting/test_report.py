"""A spreadsheet-style log goes through learn → run → report, and the report and its Meshcat
replay render in a real browser (headless Chromium, Debian packages chromium and
chromium-driver) without script errors."""

import io
import json
import shutil
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from lfd_drake.cli import main
from lfd_drake.reporting.report import ReportError, write_report

DIAGRAMS = Path(__file__).resolve().parents[2] / "diagrams"
pytestmark = pytest.mark.slow


def spreadsheet_csv(path: Path, trials: int, with_force: bool) -> None:
    """A therapist's reach typed into a spreadsheet: 0.25 s rows, a few decimals, saved as
    "CSV UTF-8" (byte-order mark, CRLF), one trial label per row."""
    rows = ["t,x1,x2" + (",f1,f2" if with_force else "") + ",trial"]
    for k in range(trials):
        t = np.arange(0.0, 6.01, 0.25)
        s = np.clip(t / 5.0, 0.0, 1.0)
        s = 3 * s**2 - 2 * s**3
        x = -0.12 + 0.22 * s
        y = -0.04 + 0.08 * s + (0.03 + 0.004 * k) * np.sin(np.pi * s)
        v = np.gradient(np.column_stack([x, y]), t, axis=0)
        f = (
            4
            * np.sin(np.pi * s)[:, None]
            * v
            / np.maximum(np.linalg.norm(v, axis=1), 1e-9)[:, None]
        )
        for i in range(len(t)):
            force = f",{f[i, 0]:.2f},{f[i, 1]:.2f}" if with_force else ""
            rows.append(f"{t[i]:.2f},{x[i]:.4f},{y[i]:.4f}{force},reach {k + 1}")
    path.write_bytes(("\r\n".join(rows) + "\r\n").encode("utf-8-sig"))


def short_config(source: Path, target: Path, changes: dict) -> Path:
    data = yaml.safe_load(source.read_text())
    for key, value in changes.items():
        *parents, last = key.split(".")
        node = data
        for part in parents:
            node = node[part]
        node[last] = value
    target.write_text(yaml.safe_dump(data))
    return target


@pytest.fixture(scope="module")
def potential_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("workflow")
    logs = folder / "reach.csv"
    spreadsheet_csv(logs, trials=1, with_force=True)
    assert main(["learn", "potential", str(logs), "-o", str(folder / "field.npz")]) == 0
    config = short_config(
        DIAGRAMS / "ch5_exp1_reaching.yaml",
        folder / "exp1.yaml",
        {
            "simulation.trial_duration": 12.0,
            "trials": [{"name": "release_A", "start": [-0.12, -0.04]}],
            # The typed-in force (4 N) is about four times what this patient and robot need:
            # the robot outruns the typed-in reach (checked below), so speed is not judged.
            "criteria.final_speed_within": None,
        },
    )
    out = folder / "run"
    code = main(
        ["run", str(config), "--model", str(folder / "field.npz"), "--out", str(out), "--meshcat"]
    )
    assert main(["report", str(out)]) == 0
    return code, out


def test_spreadsheet_log_learn_run_report(potential_run):
    code, out = potential_run
    result = json.loads((out / "result.json").read_text())
    assert code == 0 and result["passed"]
    assert result["learned_from"] == [str(out.parent / "reach.csv")]
    (trial,) = result["trials"]
    assert trial["final_distance_to_goal_m"] < 0.01 and trial["passivity_margin_J"] > -1e-3
    assert trial["speed_ratio_third_2"] > 1.5 and trial["velocity_force_along_third_2_N"] < 0.0
    assert "velocity_approaches_demonstration" not in result["criteria"]
    page = (out / "index.html").read_text()
    assert page.count("data:image/png;base64,") == len(result["figures"]) == 3
    assert 'src="replay_release_A.html"' in page and "passed" in page
    assert "Not checked for this run: <code>lfd-drake check CONFIG --out run</code>" in page


def test_gmr_from_a_spreadsheet_log_runs_the_gap_game(tmp_path):
    logs = tmp_path / "reaches.csv"
    spreadsheet_csv(logs, trials=3, with_force=False)
    model = tmp_path / "gmr.npz"
    assert main(["learn", "gmr", str(logs), "-o", str(model), "--max-components", "4"]) == 0
    config = short_config(
        DIAGRAMS / "ch4_tnvic_gaps.yaml",
        tmp_path / "ch4.yaml",
        {"simulation.trial_duration": 3.0, "assisted_trials": 1},
    )
    out = tmp_path / "run"
    assert main(["run", str(config), "--model", str(model), "--out", str(out)]) in (0, 1)
    result = json.loads((out / "result.json").read_text())
    assert [t["kind"] for t in result["trials"]].count("demonstration") == 0
    assert result["learned_from"] == [str(logs)] and 1 <= result["chosen_k"] <= 4
    assert "k_at_most_max_k" not in result["criteria"]  # a user's K is not the thesis's
    # The stability check of the same experiment and model, written beside the run.
    assert main(["check", str(config), "--model", str(model), "--out", str(out)]) == 0
    stability = json.loads((out / "stability.json").read_text())
    assert stability["stable"] and stability["lyapunov"]["non_increasing"]
    write_report(tmp_path)  # a folder of runs: an index linking each
    assert 'href="run/index.html"' in (tmp_path / "index.html").read_text()
    page = (out / "index.html").read_text()
    assert 'Stability (lfd-drake check): <span class="pass">passed</span>' in page
    assert "assisted (TNVIC, position PID)" in page and "AutoDiffXd" in page
    assert page.count("TNVIC start ") == 3 and 'alt="lyapunov_storage.png"' in page
    (out / "stability.json").write_text("{}")
    with pytest.raises(ReportError, match="not a stability file"):
        write_report(out)


def test_report_errors(tmp_path):
    with pytest.raises(ReportError, match="no result.json"):
        write_report(tmp_path)
    with pytest.raises(ReportError, match="no such folder"):
        write_report(tmp_path / "absent")
    assert main(["report", str(tmp_path)]) == 2


def chromium():
    """Headless Chromium through its driver, with the browser's console log kept."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    binary, driver = shutil.which("chromium"), shutil.which("chromedriver")
    assert binary and driver, "install the Debian packages chromium and chromium-driver"
    options = webdriver.ChromeOptions()
    for argument in (
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--enable-unsafe-swiftshader",  # software WebGL for the Meshcat replay
        "--window-size=1280,900",  # the width the report must fit
    ):
        options.add_argument(argument)
    options.binary_location = binary
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(driver), options=options)


def rendered(browser, page: Path):
    """Open ``page``; return its console errors and a screenshot as an (H, W, 3) array."""
    import matplotlib.image

    browser.get(page.as_uri())
    time.sleep(2.0)  # let the replay's scene load and draw
    errors = [entry for entry in browser.get_log("browser") if entry["level"] == "SEVERE"]
    image = matplotlib.image.imread(io.BytesIO(browser.get_screenshot_as_png()), format="png")
    return errors, image[..., :3]


def not_blank(image) -> bool:
    """More than a sliver of the page differs from its most common colour."""
    pixels = (image.reshape(-1, 3) * 255).astype(int)
    colours, counts = np.unique(pixels, axis=0, return_counts=True)
    return counts.max() / len(pixels) < 0.97 and len(colours) > 50


def test_report_and_replay_render_in_headless_chromium(potential_run):
    _, out = potential_run
    browser = chromium()
    try:
        errors, image = rendered(browser, out / "index.html")
        assert errors == [] and not_blank(image)
        # Every table fits the 1280 px window: nothing runs off the page (chapter 5's trials
        # table has 19 columns; before its fixed layout the page was 1842 px wide).
        assert browser.execute_script(
            "const d = document.documentElement; return d.scrollWidth <= d.clientWidth"
        )
        assert browser.execute_script("return document.images.length") == 3
        assert browser.execute_script(
            "return Array.from(document.images).every(i => i.complete && i.naturalWidth > 0)"
        )
        errors, image = rendered(browser, out / "replay_release_A.html")
        assert errors == [] and not_blank(image)
        assert browser.execute_script(
            "const c = document.querySelector('canvas'); return c !== null && c.width > 0"
        )
        # the checks can fail: a page with a script error, a blank page
        broken = out.parent / "broken.html"
        broken.write_text("<html><body><script>undefinedFunction();</script></body></html>")
        errors, image = rendered(browser, broken)
        assert errors and "undefinedFunction" in errors[0]["message"] and not not_blank(image)
    finally:
        browser.quit()
