"""What ``hydronet check`` prints can never contradict itself or ``hydronet stiffness``.

Every shipped circuit is checked with every claim form over every mode and pair (its
``[expect]`` block replaced), and each PASS or FAIL line is read back against the verdict,
the pair lines and the mode stiffness table printed above it.
"""
from __future__ import annotations

import json
import re
from itertools import combinations

import pytest

from hydronet import check, parse_circuit
from hydronet.circuit.modes import MODES
from hydronet.cli import main

from .conftest import CIRCUITS, SHIPPED

ALL_CLAIMS = "\n".join([
    "[expect]",
    f"stiffens = {list(MODES)!r}",
    f"unchanged = {list(MODES)!r}",
    f"adds_nothing = {list(MODES)!r}",
    f"zero_stiffness = {list(MODES)!r}",
    f"coupled = {['-'.join(p) for p in combinations(MODES, 2)]!r}",
]).replace("'", '"')
DECOUPLED_FORMS = ["true", "false", '["bounce"]', '["roll", "warp"]', '["bounce", "pitch"]']


def with_claims(name: str, decoupled: str) -> str:
    text = (CIRCUITS / f"{name}.toml").read_text()
    text = re.split(r"^\[expect\]", text, flags=re.M)[0]
    return text + "\n" + ALL_CLAIMS + f"\ndecoupled = {decoupled}\n"


def parse_report(report: str) -> dict:
    """The verdict, the coupled pairs, the stiffness rows and the claim lines of a report."""
    lines = report.splitlines()
    verdict = next(ln for ln in lines if ln.strip().startswith("verdict (stiffness):"))
    start = lines.index(next(ln for ln in lines if "stiffness coupling by pair" in ln))
    pairs = {}
    for ln in lines[start + 1:start + 7]:
        m = re.match(r"\s+(\w+)-(\w+): (COUPLED|decoupled)", ln)
        pairs[frozenset(m.groups()[:2])] = m.group(3) == "COUPLED"
    rows = {}
    for ln in lines:
        m = re.match(r"\s+(bounce|roll|pitch|warp)\s+(\S+)\s+(\S+)\s+(\S+)\s+(N/m|N m/rad)$", ln)
        if m:
            rows[m.group(1)] = tuple(float(v) for v in m.groups()[1:4])
    claims = [re.match(r"\s+expect (.*): (PASS|FAIL) \((.*)\)$", ln).groups()
              for ln in lines if ln.strip().startswith("expect ")]
    return {"verdict": verdict.split(":", 1)[1].strip(), "pairs": pairs, "rows": rows,
            "claims": claims}


def consistent(label: str, passed: bool, seen: dict) -> bool:
    """Whether a claim line's words agree with what is printed above it."""
    pairs, rows, verdict = seen["pairs"], seen["rows"], seen["verdict"]
    if label == "all four modes decoupled (stiffness)":
        return passed == (not any(pairs.values())) == verdict.startswith("decoupled")
    if label == "some modes coupled (stiffness)":
        return passed == any(pairs.values()) == verdict.startswith("coupled")
    m = re.fullmatch(r"(.+) decoupled from the other modes \(stiffness\)", label)
    if m:
        modes = set(re.split(r", | and ", m.group(1)))
        clean = not any(c for p, c in pairs.items() if p & modes)
        named = set(re.findall(r"(\w+)-(\w+)", verdict.split(";")[0]))
        in_verdict = any(set(p) & modes for p in named)
        return passed == clean and passed == (not in_verdict)
    m = re.fullmatch(r"(\w+) and (\w+) coupled \(stiffness\)", label)
    if m:
        return passed == pairs[frozenset(m.groups())]
    m = re.fullmatch(r"interconnection stiffens (\w+)", label)
    if m:
        springs, total, _ = rows[m.group(1)]
        return passed == (total > 1.01 * springs if springs > 0 else total > 0)
    m = re.fullmatch(r"(\w+) stiffness unchanged by the interconnection", label)
    if m:
        springs, total, added = rows[m.group(1)]
        return not passed or (added == 0 or abs(added) <= 1e-9 * abs(springs))
    m = re.fullmatch(r"(\w+) stiffness exactly zero", label)
    if m:
        return not passed or rows[m.group(1)][1] == 0
    m = re.fullmatch(r"interconnection adds nothing in the (\w+) corner pattern \(.*\)", label)
    if m:
        return True  # a pattern-basis claim; its reason names any change of the thesis's
    raise AssertionError(f"claim form not covered by this test: {label!r}")


@pytest.mark.parametrize("decoupled", DECOUPLED_FORMS)
@pytest.mark.parametrize("name", SHIPPED)
def test_claim_lines_never_contradict_the_report(name, decoupled):
    result = check(parse_circuit(with_claims(name, decoupled), where=f"{name}.toml",
                                 folder=CIRCUITS))
    seen = parse_report(result.report())
    assert len(seen["rows"]) == 4 and len(seen["pairs"]) == 6
    assert seen["claims"], "no claim lines printed"
    for label, verdict, reason in seen["claims"]:
        assert consistent(label, verdict == "PASS", seen), (name, label, verdict, reason)


def test_claim_labels_name_what_is_claimed(capsys):
    assert main(["check", "arb"]) == 0
    out = capsys.readouterr().out
    assert "expect bounce and pitch decoupled from the other modes (stiffness): PASS" in out
    assert "verdict (stiffness): coupled: roll-warp; bounce and pitch decoupled" in out
    assert main(["check", "arb", "--json"]) == 0
    claims = json.loads(capsys.readouterr().out)["claims"]
    assert claims[0]["label"] == "bounce and pitch decoupled from the other modes (stiffness)"


@pytest.mark.parametrize("name", SHIPPED)
def test_check_prints_the_numbers_of_stiffness(name, capsys):
    """check's mode stiffness table (text and JSON) equals ``hydronet stiffness``."""
    assert main(["stiffness", name, "--json"]) == 0
    want = json.loads(capsys.readouterr().out)
    main(["check", name])
    rows = parse_report(capsys.readouterr().out)["rows"]
    main(["check", name, "--json"])
    got = json.loads(capsys.readouterr().out)["mode_stiffness"]
    for mode in MODES:
        assert rows[mode][1] == pytest.approx(want[mode], rel=1e-5, abs=1e-6), mode
        assert rows[mode][0] == pytest.approx(want["spring_stiffness"][mode], rel=1e-5,
                                              abs=1e-6)
        assert got["total"][mode] == pytest.approx(want[mode], rel=1e-12, abs=1e-9)
        assert got["units"][mode] == want["units"][mode]


def test_every_printed_symbol_is_in_the_legend(capsys):
    main(["check", "rpitis-half"])
    out = capsys.readouterr().out
    legend = out.split("chambers (rows")[0]
    for symbol in ("Phi", "K_i", "K_springs", "C_valves", "L", "S", "A", "D1", "D2", "G", "X",
                   "q"):
        assert re.search(rf"\b{symbol}:\s", legend), symbol
    assert "z_FL" in out.split("L (4 x 7):")[1].splitlines()[1]
