"""The command-line corpus of tests/data/bad_cli.txt: each bad command line gives its one-line
error naming the flag, exit status 2, no traceback (entries marked ``OK`` must succeed)."""
from __future__ import annotations

import shlex

import pytest

from hydronet.cli import main

from .conftest import DATA


def corpus() -> list[tuple[str, str, str]]:
    entries, comment, argv = [], "", None
    for line in (DATA / "bad_cli.txt").read_text().splitlines():
        if line.startswith("# ") and argv is None:
            comment = line[2:]
        elif line.startswith("=> "):
            entries.append((comment, argv, line[3:]))
            argv = None
        elif line.strip() and not line.startswith("#"):
            argv = line
    return entries


CORPUS = corpus()


def test_every_entry_says_what_is_wrong():
    assert len(CORPUS) >= 40 and all(comment for comment, _, _ in CORPUS)


@pytest.mark.parametrize("comment, argv, expected", CORPUS, ids=[c for c, _, _ in CORPUS])
def test_bad_command_line(comment, argv, expected, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "out").mkdir()
    status = main(shlex.split(argv.replace("@DATA", str(DATA))))
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    if expected == "OK":
        assert status == 0, err
        return
    assert status == 2, f"{argv}: exit {status}\n{err}"
    lines = [ln for ln in err.strip().splitlines() if not ln.startswith("usage")]
    assert any(expected in ln for ln in lines), err
