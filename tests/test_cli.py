"""The command-line contract: stiffness, check, circuits, curves."""
from __future__ import annotations

import csv
import json

import pytest

from hydronet.cli.main import main

from .conftest import CIRCUITS, DATA, SHIPPED


def run_json(capsys, *argv):
    code = main(list(argv))
    return code, json.loads(capsys.readouterr().out)


def test_stiffness_json_contract(capsys):
    code, out = run_json(capsys, "stiffness", str(CIRCUITS / "rhis.toml"), "--json")
    assert code == 0
    assert {"bounce", "roll", "pitch", "warp", "units", "linearisation"} <= set(out)
    assert out["units"] == {"bounce": "N/m", "roll": "N m/rad", "pitch": "N m/rad",
                            "warp": "N m/rad"}
    assert out["linearisation"] == "polytropic"
    assert out["roll"] > out["spring_stiffness"]["roll"]


def test_stiffness_thesis_linearisation_is_stiffer_for_rhis(capsys):
    """gamma p / V (polytropic) vs p^2 / (p0 V0) (thesis eq 3.26 with gamma = 1)."""
    _, poly = run_json(capsys, "stiffness", str(CIRCUITS / "rhis.toml"), "--json")
    _, thesis = run_json(capsys, "stiffness", str(CIRCUITS / "rhis.toml"), "--json",
                         "--linearisation", "thesis")
    assert thesis["linearisation"] == "thesis"
    p, p0, v0, gamma = 2e6, 1e6, 3.2e-4, 1.4
    ratio = (p**2 / (p0 * v0)) / (gamma * p / (v0 * (p0 / p) ** (1 / gamma)))
    spring = poly["spring_stiffness"]["roll"]
    assert (thesis["roll"] - spring) / (poly["roll"] - spring) == pytest.approx(ratio, rel=1e-12)


def test_stiffness_symbolic(capsys):
    assert main(["stiffness", str(CIRCUITS / "sd.toml"), "--symbolic"]) == 0
    out = capsys.readouterr().out
    assert "K_roll = w_{f,r}**2*(spring_F.rate + spring_R.rate)/2" in out


def test_check_json_contract(capsys):
    code, out = run_json(capsys, "check", str(CIRCUITS / "zwhpis.toml"), "--json")
    assert code == 0
    assert out["modes"] == ["bounce", "roll", "pitch", "warp"]
    assert len(out["modal_stiffness"]) == 4 and len(out["spring_modal_stiffness"][0]) == 4
    assert out["decoupled"] is False
    assert set(out["volumes"]) == {"A", "B", "C", "D"}
    assert set(out["volumes"]["C"]) == {"bounce", "roll", "pitch", "warp"}
    assert out["expect"]["zero_stiffness warp"] is True


def test_check_exit_1_when_a_claim_fails(tmp_path, capsys):
    text = (CIRCUITS / "sd.toml").read_text().replace("decoupled = true",
                                                      'decoupled = true\nstiffens = ["roll"]')
    path = tmp_path / "sd-claims-roll.toml"
    path.write_text(text)
    assert main(["check", str(path)]) == 1
    assert "expect interconnection stiffens roll: FAIL" in capsys.readouterr().out


def test_vehicle_override(capsys, tmp_path):
    """--vehicle replaces the file's vehicle: a wider track scales SD roll by (w'/w)^2."""
    from importlib import resources
    text = (resources.files("hydronet.circuit") / "vehicles" / "suv-7dof.toml").read_text()
    wide = tmp_path / "wide.toml"
    wide.write_text(text.replace("track_front = 1.15", "track_front = 1.30")
                    .replace("track_rear = 1.15", "track_rear = 1.30"))
    _, a = run_json(capsys, "stiffness", str(CIRCUITS / "sd.toml"), "--json")
    _, b = run_json(capsys, "stiffness", str(CIRCUITS / "sd.toml"), "--json",
                    "--vehicle", str(wide))
    assert b["roll"] == pytest.approx(a["roll"] * (1.30 / 1.15) ** 2, rel=1e-12)
    assert b["pitch"] == pytest.approx(a["pitch"], rel=1e-12)


def test_set_override(capsys):
    _, a = run_json(capsys, "stiffness", "rhis", "--json")
    _, b = run_json(capsys, "stiffness", "rhis", "--json", "--set", "spring_F.rate=50e3")
    assert b["bounce"] - a["bounce"] == pytest.approx(2 * 10e3, rel=1e-9)
    assert main(["stiffness", "rhis", "--set", "spring_F.rat=1"]) == 2
    assert "did you mean spring_F.rate" in capsys.readouterr().err


def test_bare_circuit_name(capsys):
    assert main(["stiffness", "rhis"]) == 0
    assert "RHIS" in capsys.readouterr().out


def test_circuits_lists_shipped_and_presets(capsys):
    assert main(["circuits"]) == 0
    out = capsys.readouterr().out
    for name in SHIPPED + ["suv-7dof", "suv-14dof"]:
        assert name in out


def test_curves_csv_and_plot(tmp_path, capsys):
    csv_path, png = tmp_path / "curves.csv", tmp_path / "curves.png"
    assert main(["curves", str(CIRCUITS / "sd.toml"), str(CIRCUITS / "rhis.toml"),
                 "--points", "5", "--csv", str(csv_path), "--plot", str(png)]) == 0
    rows = list(csv.DictReader(csv_path.open()))
    assert len(rows) == 2 * 4 * 5
    assert {r["configuration"] for r in rows} == {"SD", "RHIS"}
    assert png.stat().st_size > 10_000


def test_damping_unavailable_note(capsys):
    assert main(["check", str(DATA / "orifice_valve.toml")]) == 0
    assert "set reference_flow" in capsys.readouterr().out
