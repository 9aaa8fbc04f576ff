"""The command line's shared contract: help with defaults and units, suggestions for unknown
names, a quiet end on a closed pipe, the exit status of a bug, and the Python API's manners."""
from __future__ import annotations

import argparse
import subprocess
import sys

import numpy as np
import pytest

import hydronet
from hydronet.cli import main
from hydronet.cli.main import build_parser

from .conftest import ROOT


def parsers():
    """Every (command name, parser) of the hydronet CLI, nested ones included."""
    out, todo = [], [("hydronet", build_parser())]
    while todo:
        name, p = todo.pop()
        out.append((name, p))
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                todo += [(f"{name} {k}", v) for k, v in action.choices.items()]
    return out


def test_every_option_has_help_with_its_default():
    for name, p in parsers():
        text = p.format_help()
        for action in p._actions:
            if not action.option_strings or action.help == argparse.SUPPRESS:
                continue
            flag = action.option_strings[-1]
            assert action.help, f"{name} {flag} has no help"
            if action.default not in (None, False) and action.nargs != 0:
                assert "default" in action.help or str(action.default) in text, (name, flag)


def test_float_options_state_their_unit():
    units = ("(Hz)", "(s)", "(km/h)", "(m)", "N m", "dimensionless", "(rad)", "(g,")
    for name, p in parsers():
        for action in p._actions:
            if action.type is float:
                assert any(u in action.help for u in units), (name, action.option_strings)


@pytest.mark.parametrize("argv, hint", [
    (["simulate", "arb", "--manoeuvre", "fishook"], "did you mean 'fishhook'?"),
    (["modal", "arb", "--hydraulics", "condenced"], "did you mean 'condensed'?"),
    (["frf", "sd", "--input", "wrap"], "did you mean 'warp'?"),
    (["sweep", "rhis", "--param", "acc_A.volume=1e-4:2e-4:2", "--metric", "roll_frequncy"],
     "did you mean 'roll_frequency'?"),
])
def test_unknown_names_get_a_suggestion(argv, hint, capsys):
    assert main(argv) == 2
    assert hint in capsys.readouterr().err


def test_a_closed_pipe_ends_quietly():
    cmd = f"{sys.executable} -m hydronet check arb --json | head -n 1"
    out = subprocess.run(cmd, shell=True, capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.stdout.strip() == "{" and "Traceback" not in out.stderr, out.stderr


def test_a_bug_is_exit_3_with_one_line(monkeypatch, capsys):
    from hydronet.cli import statics

    def broken(args):
        raise ZeroDivisionError("boom")
    monkeypatch.setattr(statics, "cmd_circuits", broken)
    assert main(["circuits"]) == 3
    err = capsys.readouterr().err
    assert "internal error (a bug" in err and "Traceback" not in err
    monkeypatch.setenv("HYDRONET_DEBUG", "1")
    assert main(["circuits"]) == 3
    assert "Traceback" in capsys.readouterr().err


def test_hydraulics_condensed_refuses_what_needs_states(capsys):
    assert main(["modal", "rhis", "--hydraulics", "condensed", "--json"]) == 0
    assert main(["modal", "rpitis-half", "--hydraulics", "condensed"]) == 2
    assert "need states" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["stiffness", "check", "modal", "frf", "step", "curves",
                                     "circuits"])
def test_every_analysis_writes_csv(command, tmp_path, capsys):
    out = tmp_path / "t.csv"
    argv = [command] + ([] if command == "circuits" else ["rhis"]) + ["--csv", str(out)]
    if command == "curves":
        argv += ["--points", "5"]
    assert main(argv) == 0
    lines = out.read_text().splitlines()
    assert len(lines) > 2 and "," in lines[0]


def test_the_api_takes_shipped_names_and_results_read_well():
    circuit = hydronet.load_circuit("rhis")
    stiffness = hydronet.mode_stiffness(circuit)
    assert repr(stiffness).startswith("StiffnessResult('RHIS', bounce=") and "N m/rad" in \
        repr(stiffness)
    cert = hydronet.check(circuit)
    assert "verdict='decoupled" in repr(cert) and len(repr(cert)) < 200
    system = hydronet.couple(hydronet.SuspensionModel(circuit))
    modes = hydronet.modal_analysis(system)
    response = hydronet.frequency_response(system, np.logspace(-1, 1, 20), ["warp"],
                                           ["tyre_load_FL"])
    step = hydronet.step_response(system, "front_bump", 0.01, 0.2, 0.01)
    for result in (stiffness, cert, modes, response, step):
        assert len(repr(result)) < 400 and "array(" not in repr(result)
        rows = result.rows()
        assert rows and all(set(r) == set(rows[0]) for r in rows)
    assert {r["mode"] for r in stiffness.rows()} == set(hydronet.MODES)
    assert len(response.rows()) == 20 and len(step.rows()) == 21


def test_to_dataframe_and_to_control():
    pd = pytest.importorskip("pandas")
    system = hydronet.couple(hydronet.SuspensionModel(hydronet.load_circuit("rhis")))
    frame = hydronet.modal_analysis(system).to_dataframe()
    assert isinstance(frame, pd.DataFrame) and "frequency_hz" in frame.columns
    control = pytest.importorskip("control")
    ss = system.to_control()
    assert isinstance(ss, control.StateSpace)
    assert list(ss.input_labels) == list(system.inputs)
    assert list(ss.output_labels) == list(system.outputs)


def test_circuits_lists_a_folder_with_an_unreadable_file(tmp_path, monkeypatch, capsys):
    (tmp_path / "good.toml").write_text('[suspension]\ndescription = "fine"\n')
    (tmp_path / "bad.toml").write_bytes(b'[suspension]\ndescription = "caf\xe9"\n')
    monkeypatch.setenv("HYDRONET_CIRCUITS", str(tmp_path))
    assert main(["circuits"]) == 0
    out = capsys.readouterr().out
    assert "fine" in out and "unreadable: is not UTF-8 text" in out
