"""Every command line and Python block shown in the README runs as written (with smaller
sizes where a run would be long), so README and CLI cannot drift apart."""
from __future__ import annotations

import re
import shlex

import pytest

from hydronet.cli import main

from .conftest import ROOT

README = (ROOT / "README.md").read_text()
BLOCKS = re.findall(r"```(\w*)\n(.*?)```", README, flags=re.S)


def command_lines() -> list[str]:
    lines = []
    for lang, body in BLOCKS:
        if lang:
            continue
        joined = re.sub(r"\\\n\s*", " ", body)
        for line in joined.splitlines():
            line = line.split(" # ")[0].strip()
            if " && " in line:  # the set-up commands: run their hydronet part
                line = line.split(" && ", 1)[1]
            if line.startswith("hydronet "):
                lines.append(line)
    return lines


SMALLER = [  # (pattern, replacement) applied to the command lines: the same features, faster
    (r"(--param \S+?):40\b", r"\1:4"),
    (r"^(hydronet simulate .*)$", r"\1 --duration 2"),
    (r"^(hydronet report .*)$", r"\1 --no-time-domain"),
]


def smaller(line: str) -> str:
    for pattern, repl in SMALLER:
        line = re.sub(pattern, repl, line)
    return line


COMMANDS = command_lines()


def test_the_readme_shows_commands():
    assert len(COMMANDS) >= 18
    assert "hydronet check circuits/rhis.toml" in COMMANDS  # the main job


@pytest.mark.parametrize("line", COMMANDS)
def test_readme_command_runs(line, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "out").mkdir()
    (tmp_path / "circuits").symlink_to(ROOT / "circuits")
    (tmp_path / "examples").symlink_to(ROOT / "examples")  # the measurement files
    argv = shlex.split(smaller(line))[1:]
    if argv[0] == "edit":  # a server: started, its page fetched with the token, stopped
        from .test_editor import run_editor_command
        run_editor_command(argv[1:], tmp_path)
        return
    status = main(argv)
    out, err = capsys.readouterr()
    assert status == 0, f"{line}: exit {status}\n{err[-2000:]}"
    assert "Traceback" not in err
    for flag in ("--plot", "--csv", "--html", "--write"):
        if flag in argv:
            target = tmp_path / argv[argv.index(flag) + 1]
            assert target.exists(), f"{line}: {target} not written"


PYTHON = [body for lang, body in BLOCKS if lang == "python"]


@pytest.mark.parametrize("code", PYTHON, ids=[f"python{k}" for k in range(len(PYTHON))])
def test_readme_python_runs(code, monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    exec(compile(code, "README.md", "exec"), {})
