"""Bad input: every file of the corpus gives its one-line error, exit status 2, no traceback."""
from __future__ import annotations

import subprocess
import sys

import pytest

from hydronet import CircuitFileError, load_circuit
from hydronet.cli.main import main

from .conftest import DATA

BAD = sorted((DATA / "bad").glob("*.toml"))


def expected(path) -> str:
    first = path.read_bytes().decode("utf-8", errors="replace").splitlines()[0]
    assert first.startswith("# expect: "), f"{path.name} must say what it expects"
    return first[len("# expect: "):]


@pytest.mark.parametrize("path", BAD, ids=[p.stem for p in BAD])
def test_bad_file_gives_one_line_error(path, capsys):
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert lines and all(line.startswith(f"error: {path}") for line in lines), err
    assert any(expected(path) in line for line in lines), err
    assert "Traceback" not in err


@pytest.mark.parametrize("stem", ["rod_ge_bore", "unknown_type", "hydraulic_lock"])
def test_bad_file_raises_circuit_file_error(stem):
    path = DATA / "bad" / f"{stem}.toml"
    with pytest.raises(CircuitFileError) as info:
        load_circuit(path)
    assert isinstance(info.value, ValueError)
    assert str(path) in str(info.value)


def test_every_problem_reported_at_once(tmp_path):
    bad = tmp_path / "many.toml"
    bad.write_text("""
[suspension]
vehicle = "suv-7dof"
colour = "blue"
[components.a]
type = "cylinder"
corner = "FL"
bore = -1
[components.b]
type = "spring"
corners = ["FL"]
rat = 3
[fluid]
viscosty = 0.03
""")
    with pytest.raises(CircuitFileError) as info:
        load_circuit(bad)
    keys = {p.key for p in info.value.problems}
    assert {"components.a.bore", "components.a.rod", "components.b.rat",
            "fluid.viscosty", "suspension.colour"} <= keys


def test_console_script_exit_status_and_no_traceback():
    proc = subprocess.run([sys.executable, "-m", "hydronet", "stiffness", str(BAD[0])],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stdout == "" and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) >= 1


def test_missing_file(capsys):
    assert main(["check", "no/such/file.toml"]) == 2
    assert "no such file; check the path" in capsys.readouterr().err
