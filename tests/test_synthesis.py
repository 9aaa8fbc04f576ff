"""Topology synthesis: the thesis's configurations are found by search, the written circuit
files pass ``hydronet check``, and sympy referees the integer signatures on a sample."""
from __future__ import annotations

import json
from itertools import combinations

import numpy as np
import pytest
import sympy as sp

from hydronet import check, load_circuit, parse_circuit
from hydronet.circuit.modes import MODES, PHI
from hydronet.cli.main import main
from hydronet.design.circuit_files import canonical, circuit_text, topology_of
from hydronet.design.synthesis import (
    PAIR_NAMES,
    Spec,
    Tables,
    codes,
    decode,
    signatures,
    synthesize,
)
from hydronet.design.topology import (
    ChamberSpace,
    CylinderSet,
    RelabelCode,
    assignments,
    raw_count,
    relabel,
)

from .conftest import CIRCUITS

ROLL_ONLY = "roll=stiff,bounce=unchanged,pitch=unchanged,warp=unchanged,decoupled"
PITCH_ONLY = "pitch=stiff,bounce=unchanged,roll=unchanged,warp=unchanged,decoupled"
FOUR = CylinderSet.parse("double:FL,FR,RL,RR")
STRUTS = CylinderSet.parse("single:FL,FR,RL,RR")


def found_labels(result) -> set[tuple[int, ...]]:
    return {tuple(m["labels"]) for m in result.found}


def is_found(name: str, space: ChamberSpace, result, circuits: int) -> bool:
    coder = RelabelCode(space.size, circuits, result.vented)
    labels = topology_of(load_circuit(CIRCUITS / f"{name}.toml"), space)
    return tuple(int(x) for x in canonical(labels, space, coder)) in found_labels(result)


def test_counts_of_the_four_cylinder_space():
    """8 chambers, at most 2 circuits: 2^8 raw, 2^7 set partitions into at most 2 blocks."""
    space = ChamberSpace([FOUR])
    result = synthesize(space, 2)
    assert result.raw == 256 and result.relabelled == 128
    assert 128 / 4 <= result.classes < 128  # the mirror group has order 4
    assert sum(result.histogram.values()) == result.classes


@pytest.mark.parametrize("spec, name", [(ROLL_ONLY, "rhis"), (PITCH_ONLY, "phis")])
def test_two_circuits_find_rhis_and_phis(spec, name):
    space = ChamberSpace([FOUR])
    result = synthesize(space, 2, Spec.parse(spec))
    assert is_found(name, space, result, 2)
    assert len(result.found) == 1  # the only class: see docs/synthesis.md


@pytest.mark.parametrize("symmetry", ["lr+fr", "lr", "none"])
@pytest.mark.parametrize("spec, name", [(ROLL_ONLY, "rhis"), (PITCH_ONLY, "phis")])
def test_class_reduction_never_changes_a_verdict(spec, name, symmetry):
    """--symmetry only says which topologies count as the same: RHIS and PHIS are found under
    every choice, and the matches are the same topologies (more of them without reduction)."""
    space = ChamberSpace([FOUR], symmetry)
    result = synthesize(space, 2, Spec.parse(spec))
    assert is_found(name, space, result, 2)
    reduced = synthesize(ChamberSpace([FOUR]), 2, Spec.parse(spec))
    assert result.classes >= reduced.classes and len(result.found) >= len(reduced.found)


def test_relations_decide_what_a_verdict_may_assume():
    """Without the mirror relations, RHIS's decoupling needs equal accumulators that may no
    longer be assumed: the roll spec then finds nothing."""
    space = ChamberSpace([FOUR], relations="none")
    assert not synthesize(space, 2, Spec.parse(ROLL_ONLY)).found


def test_eight_cylinders_four_circuits_find_rpitis():
    space = ChamberSpace([FOUR, FOUR])
    spec = "roll=stiff,pitch=stiff,bounce=unchanged,warp=unchanged,decoupled"
    result = synthesize(space, 4, Spec.parse(spec))
    assert result.raw == 4 ** 16
    assert is_found("rpitis", space, result, 4)
    strict = [m for m in result.found if m["signature"]["warp"] == "none"]
    assert len(result.found) == 9 and len(strict) == 1  # rod-area-free warp: RPITIS alone


def test_struts_left_right_per_axle_with_roll_cylinders_give_zero_warp():
    space = ChamberSpace([STRUTS, FOUR])
    spec = "bounce=stiff,roll=stiff,pitch=stiff,warp=free,decoupled=warp+roll"
    result = synthesize(space, 4, Spec.parse(spec))
    assert is_found("zwhpis", space, result, 4)
    assert len(result.found) == 16


def test_written_files_pass_check(tmp_path):
    """Every match of the known specifications, written out, passes hydronet check; its
    claims are the signature's (stiffened, unchanged, zero-stiffness and decoupled modes)."""
    cases = [([FOUR], 2, ROLL_ONLY), ([FOUR], 2, PITCH_ONLY),
             ([STRUTS, FOUR], 4, "bounce=stiff,roll=stiff,pitch=stiff,warp=free,"
              "decoupled=warp+roll")]
    for sets, circuits, spec in cases:
        space = ChamberSpace(sets)
        for k, match in enumerate(synthesize(space, circuits, Spec.parse(spec)).found):
            text = circuit_text(space, match, f"case{k}")
            result = check(parse_circuit(text, f"case{k}.toml"))
            assert result.passed, (spec, match["nets"], result.claims.reasons)


def test_random_classes_written_out_pass_check():
    """The referee on a sample of all classes (any signature), with and without struts."""
    rng = np.random.default_rng(5)
    for sets, circuits in (([FOUR], 2), ([FOUR], 3), ([STRUTS, FOUR], 3)):
        space = ChamberSpace(sets)
        result = synthesize(space, circuits, Spec.parse(""), limit=10 ** 6)
        for k in rng.choice(len(result.found), size=12, replace=False):
            match = result.found[k]
            text = circuit_text(space, match, f"random{k}")
            outcome = check(parse_circuit(text, f"random{k}.toml"))
            assert outcome.passed, (match["nets"], outcome.claims.reasons)


def sympy_signature(space: ChamberSpace, labels, circuits: int) -> dict:
    """The signature by sympy: K = sum_n k_n v_n v_n^T with area symbols, k equal within
    mirror orbits of the circuits (front-rear only without struts)."""
    areas = sp.symbols(space.areas, positive=True)
    k = sp.symbols(f"k0:{circuits}", positive=True)
    v = [sp.zeros(4, 1) for _ in range(circuits)]
    for ch, lab in zip(space.chambers, labels, strict=True):
        if lab >= 0:
            col = sp.Matrix([row[["FL", "FR", "RL", "RR"].index(ch.corner)] for row in PHI])
            v[lab] += ch.sign * areas[ch.area] * col
    rep = list(range(circuits))
    struts = any(space.sets[ch.set_index].kind == "single" and lab >= 0
                 for ch, lab in zip(space.chambers, labels, strict=True))
    for name, perm in space.geometric:
        image = np.asarray(labels)[perm]
        if "fr" in name and struts:
            continue
        if np.array_equal(relabel(image[None])[0], labels):
            for n in range(circuits):
                members = [i for i, lab in enumerate(labels) if lab == n]
                if members:
                    rep[n] = min(rep[n], int(image[members[0]]))
    changed = True
    while changed:  # close the orbits
        changed = False
        for n in range(circuits):
            if rep[rep[n]] != rep[n]:
                rep[n] = rep[rep[n]]
                changed = True
    K = sum((k[n] * v[n] * v[n].T for n in range(circuits)), sp.zeros(4, 4))
    K_rel = K.subs({k[n]: k[rep[n]] for n in range(circuits)})
    equal_areas = {}
    for s in range(len(space.sets)):
        names = [a for ch in space.chambers if ch.set_index == s for a in [areas[ch.area]]]
        equal_areas.update({a: names[0] for a in names})
    out = {}
    for i, m in enumerate(MODES):
        if sp.expand(K[i, i]) == 0:
            out[m] = "none"
        elif sp.expand(K[i, i].subs(equal_areas)) == 0:
            out[m] = "rod"
        else:
            out[m] = "stiff"
    out["pairs"] = {}
    for (i, j), name in zip(combinations(range(4), 2), PAIR_NAMES, strict=True):
        terms = [sp.expand(v[n][i] * v[n][j]) for n in range(circuits)]
        if all(t == 0 for t in terms):
            out["pairs"][name] = "structural"
        elif sp.expand(K_rel[i, j]) == 0:
            out["pairs"][name] = "relations"
        else:
            out["pairs"][name] = "coupled"
    return out


@pytest.mark.parametrize("sets, circuits", [([FOUR], 2), ([FOUR], 4), ([STRUTS, FOUR], 3)])
def test_sympy_referees_the_integer_signatures(sets, circuits):
    space = ChamberSpace(sets)
    tables, coder = Tables(space), RelabelCode(space.size, circuits, False)
    rows = np.vstack(list(assignments(space.size, circuits)))
    rows = rows[space.canonical(rows, coder)]
    rng = np.random.default_rng(11)
    sample = rows[rng.choice(len(rows), size=min(40, len(rows)), replace=False)]
    got = codes(signatures(sample, space, tables, circuits, coder))
    for labels, code in zip(sample, got, strict=True):
        assert decode(int(code)) == sympy_signature(space, labels, circuits), labels


def test_vented_chambers_enlarge_the_space():
    space = ChamberSpace([FOUR])
    plain = synthesize(space, 2)
    vented = synthesize(space, 2, vented=True)
    assert vented.raw == raw_count(8, 2, True) == 3 ** 8
    assert vented.classes > plain.classes


def test_relabel_code_matches_relabel():
    rng = np.random.default_rng(2)
    for n, c, v in ((8, 2, False), (12, 4, False), (9, 3, True)):
        coder = RelabelCode(n, c, v)
        labels = rng.integers(-1 if v else 0, c, size=(5000, n)).astype(np.int8)
        a, b = coder(labels), coder(relabel(labels))
        assert np.array_equal(a, b)
        same = a[:, None] == a[None, :300]
        rel = relabel(labels)
        assert np.array_equal(same, (rel[:, None, :] == rel[None, :300, :]).all(axis=2))


def test_cli_contract(tmp_path, capsys):
    rc = main(["synthesize", "--cylinders", "double:FL,FR,RL,RR", "--circuits", "2",
               "--want", ROLL_ONLY, "--write", str(tmp_path), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["raw"] == 256 and out["classes"] > 0 and len(out["matches"]) == 1
    match = out["matches"][0]
    assert set(match) >= {"nets", "signature"} and match["signature"]["roll"] == "stiff"
    assert main(["check", match["file"]]) == 0


@pytest.mark.parametrize("argv, text", [
    (["--cylinders", "triple:FL", "--circuits", "2"], "kind must be double or single"),
    (["--cylinders", "double:FL,XX", "--circuits", "2"], "corners must be"),
    (["--cylinders", "double", "--circuits", "2", "--want", "roll=hard"], "use MODE="),
    (["--cylinders", "double", "--circuits", "9"], "give a whole number from 1 to 5"),
])
def test_cli_bad_input(argv, text, capsys):
    assert main(["synthesize", *argv]) == 2
    err = capsys.readouterr().err
    assert text in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_four_diagonal_circuits_give_roll_and_pitch_with_four_cylinders():
    """A result of the search (docs/synthesis.md): one class, diagonal circuits, every pair
    decoupled, warp only through the rod area; its file passes check."""
    space = ChamberSpace([FOUR])
    spec = "roll=stiff,pitch=stiff,bounce=unchanged,warp=unchanged,decoupled"
    (match,) = synthesize(space, 4, Spec.parse(spec)).found
    assert match["lines"] == 4 and match["signature"]["warp"] == "rod"
    assert sorted(sorted(p.split(".")[0][-2:] for p in ports)
                  for ports in match["nets"].values()) == [["FL", "RR"]] * 2 + [["FR", "RL"]] * 2
    assert check(parse_circuit(circuit_text(space, match, "diag"), "diag.toml")).passed
