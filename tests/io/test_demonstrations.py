import numpy as np
import pytest

from lfd_drake.cli import main
from lfd_drake.io import DemonstrationFileError, read_demonstrations, read_lasa

GOOD = "t,x1,x2\n0.0,0.0,0.0\n0.1,0.01,0.0\n0.2,0.02,0.01\n0.3,0.03,0.02\n"


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_spreadsheet_csv_with_bom_crlf_semicolons_and_two_trials(tmp_path):
    text = (
        "# exported from a spreadsheet\r\n"
        "T; X1; X2; F1; F2; Trial\r\n"
        + "".join(f"{0.1 * k}; {0.01 * k}; {0.002 * k * k}; 1.0; 0.5; left\r\n" for k in range(5))
        + "\r\n"
        + "".join(f"{1 + 0.1 * k}; {0.01 * k}; 0.0; 2.0; 0.0; right\r\n" for k in range(4))
    )
    path = tmp_path / "logs.csv"
    path.write_bytes(text.encode("utf-8-sig"))
    left, right = read_demonstrations([path])
    assert left.name.endswith("trial 'left'") and right.name.endswith("trial 'right'")
    assert left.positions.shape == (5, 2) and right.positions.shape == (4, 2)
    np.testing.assert_allclose(right.times, [1.0, 1.1, 1.2, 1.3])
    np.testing.assert_allclose(right.forces, [[2.0, 0.0]] * 4)
    # velocities derived (second-order differences are exact on a quadratic)
    assert left.velocities_derived
    np.testing.assert_allclose(left.velocities[1:-1, 1], 0.04 * np.arange(1, 4), atol=1e-12)
    np.testing.assert_allclose(left.velocities[:, 0], 0.1, atol=1e-12)


def test_npz_columns_and_given_velocities(tmp_path):
    t = np.linspace(0.0, 1.0, 11)
    path = tmp_path / "log.npz"
    np.savez(path, t=t, x1=t, x2=t**2, v1=np.ones_like(t), v2=2 * t, x3=0 * t)
    with pytest.raises(DemonstrationFileError, match="3 v column|2 v column"):
        read_demonstrations([path])
    np.savez(path, t=t, x1=t, x2=t**2, v1=np.ones_like(t), v2=2 * t)
    (log,) = read_demonstrations([path])
    assert not log.velocities_derived and log.forces is None
    np.testing.assert_allclose(log.velocities[:, 1], 2 * t)


def test_folder_reads_every_file_in_name_order(tmp_path):
    write(tmp_path, "b.csv", GOOD)
    write(tmp_path, "a.csv", GOOD.replace("0.03,0.02", "0.05,0.02"))
    write(tmp_path, "notes.txt", "not a log")
    logs = read_demonstrations([tmp_path])
    assert [log.name.split("/")[-1] for log in logs] == ["a.csv", "b.csv"]
    assert logs[0].positions[-1, 0] == pytest.approx(0.05)


def test_lasa_shape_in_metres():
    demos = read_lasa("Angle")
    assert len(demos) == 7
    assert demos[0].positions.shape == (1000, 2)
    # LASA ends every demonstration at the origin; its span is tens of millimetres
    assert np.abs(demos[0].positions[-1]).max() < 1e-3
    assert 0.01 < np.ptp(demos[0].positions[:, 0]) < 0.1
    assert read_demonstrations(["lasa:Angle"])[3].name == "lasa:Angle demo 4"


def npz_bytes(**arrays):
    import io

    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


T = np.linspace(0.0, 1.0, 5)

# (file name, contents as str or bytes, words the error must contain)
MALFORMED = [
    ("log.txt", GOOD, "unsupported file type '.txt'"),
    ("empty.csv", "", "the file is empty"),
    ("comments.csv", "# only a comment\n\n", "the file is empty"),
    ("numbers.csv", "0.0,0.0,0.0\n0.1,0.1,0.1\n", "first line must name the columns"),
    ("no_time.csv", "x1,x2\n0,0\n1,1\n2,2\n", "missing column 't'"),
    ("one_axis.csv", "t,x1\n0,0\n1,1\n2,2\n", "at least columns x1 and x2"),
    ("gap.csv", "t,x1,x3\n0,0,0\n1,1,1\n2,2,2\n", "missing column(s) ['x2']"),
    ("twice.csv", "t,x1,x2,x1\n0,0,0,0\n1,1,1,1\n2,2,2,2\n", "['x1'] appear more than once"),
    ("unknown.csv", "t,x1,x2,speed\n0,0,0,0\n1,1,1,1\n2,2,2,2\n", "unknown column 'speed'"),
    ("ragged.csv", "t,x1,x2\n0,0,0\n1,1\n2,2,2\n", "line 3 has 2 fields, the header has 3"),
    ("text.csv", "t,x1,x2\n0,0,0\n1,abc,1\n2,2,2\n", "line 3, column 'x1': 'abc' is not a number"),
    ("nan.csv", "t,x1,x2\n0,0,0\n1,nan,1\n2,2,2\n", "column 'x1' has 1 NaN or infinite"),
    ("inf.csv", "t,x1,x2\n0,0,0\n1,1,inf\n2,2,2\n", "column 'x2' has 1 NaN or infinite"),
    ("backwards.csv", "t,x1,x2\n0,0,0\n2,1,1\n1,2,2\n", "sample 3 (t = 1 s) does not come after"),
    ("repeat.csv", "t,x1,x2\n0,0,0\n0,1,1\n1,2,2\n", "time must increase"),
    ("short.csv", "t,x1,x2\n0,0,0\n1,1,1\n", "2 sample(s); a demonstration needs at least 3"),
    ("header_only.csv", "t,x1,x2\n", "no data rows under the header"),
    ("half_velocity.csv", "t,x1,x2,v1\n0,0,0,0\n1,1,1,1\n2,2,2,2\n", "1 v column(s) for 2"),
    ("half_force.csv", "t,x1,x2,f2\n0,0,0,0\n1,1,1,1\n2,2,2,2\n", "missing column(s) ['f1']"),
    ("split_trial.csv", "t,x1,x2,trial\n0,0,0,a\n1,1,1,b\n2,2,2,a\n3,3,3,b\n", "together"),
    ("blank_trial.csv", "t,x1,x2,trial\n0,0,0,a\n1,1,1,\n2,2,2,a\n", "empty trial label"),
    ("truncated.npz", npz_bytes(t=T, x1=T, x2=T)[:60], "not a readable NPZ file"),
    ("unequal.npz", npz_bytes(t=T, x1=T, x2=T[:4]), "unequal lengths"),
    ("matrix.npz", npz_bytes(t=T, x1=T, x2=np.c_[T, T]), "'x2' must be 1-D"),
    ("strings.npz", npz_bytes(t=T, x1=T, x2=np.array(list("abcde"))), "'x2' is not numeric"),
    ("latin1.csv", "t,x1,x2\n0,0,0 \xe9\n".encode("latin-1"), "not a UTF-8 text file"),
]


@pytest.mark.parametrize("name, contents, message", MALFORMED, ids=[case[0] for case in MALFORMED])
def test_malformed_file_gets_its_own_error_and_leaves_no_model(
    tmp_path, capsys, name, contents, message
):
    path = tmp_path / name
    if isinstance(contents, bytes):
        path.write_bytes(contents)
    else:
        path.write_text(contents, encoding="utf-8")
    with pytest.raises(DemonstrationFileError) as error:
        read_demonstrations([path])
    assert message in str(error.value) and str(path) in str(error.value)
    good = write(tmp_path, "good.csv", GOOD)
    out = tmp_path / "out" / "model.npz"
    out.parent.mkdir()
    assert main(["learn", "gmr", str(good), str(path), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert list(out.parent.iterdir()) == []


def test_missing_file_empty_folder_and_mixed_dimensions(tmp_path):
    with pytest.raises(DemonstrationFileError, match="no such file"):
        read_demonstrations([tmp_path / "absent.csv"])
    (tmp_path / "empty").mkdir()
    with pytest.raises(DemonstrationFileError, match="folder holds no .csv or .npz"):
        read_demonstrations([tmp_path / "empty"])
    flat = write(tmp_path, "flat.csv", GOOD)
    space = write(tmp_path, "space.csv", "t,x1,x2,x3\n0,0,0,0\n1,1,1,1\n2,2,2,2\n")
    with pytest.raises(DemonstrationFileError, match="same dimension"):
        read_demonstrations([flat, space])


def test_npz_with_a_trial_column_holds_several_trials(tmp_path):
    t = np.tile(np.linspace(0.0, 1.0, 6), 2)
    path = tmp_path / "two.npz"
    np.savez(path, t=t, x1=t, x2=-t, f1=0 * t, f2=0 * t, trial=np.repeat(["a", "b"], 6))
    first, second = read_demonstrations([path])
    assert first.name.endswith("trial 'a'") and second.name.endswith("trial 'b'")
    np.testing.assert_allclose(second.velocities, np.tile([1.0, -1.0], (6, 1)), atol=1e-12)
    assert first.demonstration().forces.shape == (6, 2)
