"""CLI contract of the linear dynamics: modal, frf, step (JSON shapes, plots, user files)."""
from __future__ import annotations

import json

import pytest

from hydronet.cli.main import main

from .conftest import CIRCUITS

USER_CIRCUIT = """
[suspension]
name = "front roll HIS"
vehicle = "suv-7dof"
[components.springs]
type = "spring"
corners = ["FL", "FR", "RL", "RR"]
rate = 40e3
[components.dampers]
type = "damper"
corners = ["FL", "FR", "RL", "RR"]
coefficient = 2000
[components.cyl_FL]
type = "cylinder"
corner = "FL"
bore = 0.032
rod = 0.014
[components.cyl_FR]
type = "cylinder"
corner = "FR"
bore = 0.032
rod = 0.014
[components.valve_A]
type = "valve"
resistance = 2e8
[components.valve_B]
type = "valve"
resistance = 2e8
[components.acc_A]
type = "accumulator"
volume = 3.2e-4
precharge = 1e6
working_pressure = 2e6
gamma = 1.4
[components.acc_B]
type = "accumulator"
volume = 3.2e-4
precharge = 1e6
working_pressure = 2e6
gamma = 1.4
[nets]
A = ["cyl_FL.top", "cyl_FR.bottom", "valve_A.a"]
A_gas = ["valve_A.b", "acc_A.port"]
B = ["cyl_FR.top", "cyl_FL.bottom", "valve_B.a"]
B_gas = ["valve_B.b", "acc_B.port"]
"""


def test_modal_json_contract(capsys):
    assert main(["modal", str(CIRCUITS / "sd.toml"), str(CIRCUITS / "zwhpis.toml"),
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [o["file"] for o in out] == [str(CIRCUITS / "sd.toml"), str(CIRCUITS / "zwhpis.toml")]
    modes = out[1]["modes"]
    assert len(modes) == 7
    assert {"name", "frequency_hz", "damping_ratio", "shape"} <= set(modes[0])
    assert set(modes[0]["shape"]) == {"z_FL", "z_FR", "z_RL", "z_RR", "z_0", "phi", "theta"}
    warp = next(m for m in modes if m.get("name") == "warp")
    assert warp["frequency_hz"] == pytest.approx(12.28, abs=0.01)


def test_modal_side_by_side(capsys):
    assert main(["modal", "sd", "arb", "rhis"]) == 0
    out = capsys.readouterr().out
    assert "body roll" in out and "RHIS" in out and "warp" in out


def test_frf_json_and_plot(capsys, tmp_path):
    png = tmp_path / "frf.png"
    assert main(["frf", "sd", "zwhpis", "--input", "warp", "--output", "tyre_load_FL",
                 "--points", "50", "--json", "--plot", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["frequency_hz"]) == 50
    assert [len(r["magnitude"]) for r in out["responses"]] == [50, 50]
    assert {"file", "magnitude", "phase_deg"} <= set(out["responses"][0])
    assert png.stat().st_size > 10_000


def test_frf_unknown_output_is_a_one_line_error(capsys):
    assert main(["frf", "sd", "--output", "tyre_lod_FL"]) == 2
    err = capsys.readouterr().err
    assert "unknown --output 'tyre_lod_FL'; did you mean 'tyre_load_FL'?" in err and len(err.strip().splitlines()) == 1


def test_step_json_and_plot(capsys, tmp_path):
    png = tmp_path / "step.png"
    assert main(["step", "sd", "phis", "--input", "front_bump", "--json", "--duration", "1",
                 "--plot", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out[0]["input"] == "front_bump" and out[0]["amplitude"] == 0.01
    assert set(out[0]["outputs"]) == {"pitch", "pitch_acc", "heave", "heave_acc"}
    assert png.stat().st_size > 10_000


def test_user_circuit_runs_through_modal_frf_and_step(tmp_path, capsys):
    path = tmp_path / "front-roll.toml"
    path.write_text(USER_CIRCUIT)
    assert main(["check", str(path)]) == 0
    assert main(["modal", str(path), "--hydraulics", "states"]) == 0
    assert "body roll" in capsys.readouterr().out
    assert main(["frf", str(path), "--input", "roll", "--output", "roll"]) == 0
    assert main(["step", str(path), "--input", "roll_moment", "--output", "roll"]) == 0


def test_fixed_body_and_overrides(capsys):
    assert main(["modal", "rhis", "--body", "fixed-body", "--set", "acc_A.volume=2e-4",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    names = [m["name"] for m in out[0]["modes"]]
    assert not any(n.startswith("body") for n in names)
    assert len(set(names)) == len(names) == 4


def test_simulate_json_contract(capsys, tmp_path):
    csv_path, png = tmp_path / "run.csv", tmp_path / "run.png"
    assert main(["simulate", "sd-14dof", "rpitis-half", "--manoeuvre", "step-steer",
                 "--road", "bump", "--speed", "40", "--duration", "1.5", "--dt", "0.01",
                 "--json", "--csv", str(csv_path), "--plot", str(png)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [o["status"] for o in out] == ["ok", "ok"]
    keys = {"max_roll_deg", "max_pitch_deg", "rms_vertical_accel", "max_rcf", "min_tyre_load",
            "max_tyre_load_variation", "lift_off"}
    assert keys <= set(out[0]["metrics"])
    assert csv_path.read_text().count("\n") == 2 * 151 + 1
    assert png.stat().st_size > 10_000


@pytest.mark.parametrize("road", ["iso8608:C,3", "warp-sine:0.5Hz,0.01m", "four-post:7.3",
                                  "bump:0.05,0.4,both"])
def test_simulate_roads(capsys, road):
    assert main(["simulate", "rpitis-half", "--road", road, "--duration", "0.5",
                 "--dt", "0.01"]) == 0
    assert "ok" in capsys.readouterr().out


def test_simulate_bad_input_is_one_line(capsys):
    assert main(["simulate", "sd-14dof", "--road", "moon"]) == 2
    assert main(["simulate", "sd-14dof", "--manoeuvre", "wheelie"]) == 2
    assert main(["simulate", "sd-14dof", "--speed", "-3"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and "--speed" in err[2]


def test_simulate_csv_manoeuvre(tmp_path, capsys):
    path = tmp_path / "steer.csv"
    path.write_text("time,steer,torque_FL,torque_FR\n0,0,0,0\n0.5,0.05,0,0\n1.0,0.05,-100,-100\n")
    assert main(["simulate", "sd-14dof", "--manoeuvre", str(path), "--duration", "1.0",
                 "--dt", "0.01", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)[0]["metrics"]["max_roll_deg"] > 0.1
