"""Invariants that hold for any network: symmetry, passivity, mirror symmetry, basis facts."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from hydronet import check, derive, mode_stiffness, parse_circuit
from hydronet.statics.numeric import compile_stiffness, evaluate

from .conftest import CIRCUITS, SHIPPED


@pytest.mark.parametrize("name", SHIPPED)
def test_strut_stiffness_is_symmetric_symbolically(load, name):
    der = derive(load(name))
    assert (der.K_s - der.K_s.T).applyfunc(sp.expand) == sp.zeros(4, 4)


@pytest.mark.parametrize("name", SHIPPED)
def test_interconnection_stiffness_is_positive_semidefinite(model, name):
    """The network and bars alone store energy, never release it (no springs included)."""
    m = model(name)
    k = evaluate(m.derivation.K_interconnection, m.derivation, m.values)
    assert np.linalg.eigvalsh(k).min() >= -1e-9 * max(1.0, np.abs(k).max())


@pytest.mark.parametrize("name", SHIPPED)
def test_valve_damping_is_symmetric_and_passive(model, name):
    m = model(name)
    if m.damping_problems:
        pytest.skip("no linear damping")
    c = evaluate(m.derivation.C_valves, m.derivation, m.values)
    np.testing.assert_allclose(c, c.T, atol=1e-9 * max(1.0, np.abs(c).max()))
    assert np.linalg.eigvalsh(c).min() >= -1e-9 * max(1.0, np.abs(c).max())


def test_mode_basis_is_orthogonal():
    phi = np.array(derive_basis())
    np.testing.assert_array_equal(phi.T @ phi, 4 * np.eye(4))


def derive_basis():
    from hydronet.circuit.modes import PHI
    return PHI


MIRROR = {"FL": "FR", "FR": "FL", "RL": "RR", "RR": "RL"}


def mirrored(text: str) -> str:
    """Swap left and right corners everywhere in a circuit file's corner lists."""
    import re
    return re.sub(r'"(FL|FR|RL|RR)"', lambda m: f'"{MIRROR[m.group(1)]}"', text)


@pytest.mark.parametrize("name", ["rhis", "phis", "rpitis", "zwhpis", "arb", "x-struts"])
def test_mirror_symmetry(name):
    """A left-right mirrored circuit has the same mode stiffnesses (roll-mode sign aside)."""
    text = (CIRCUITS / f"{name}.toml").read_text()
    a = mode_stiffness(parse_circuit(text, f"{name}.toml", folder=CIRCUITS)).stiffness
    b = mode_stiffness(parse_circuit(mirrored(text), f"{name}-mirror.toml",
                                     folder=CIRCUITS)).stiffness
    for mode in a:
        assert b[mode] == pytest.approx(a[mode], rel=1e-12, abs=1e-9)


@settings(max_examples=12, deadline=None)
@given(st.lists(st.floats(0.01, 0.06), min_size=4, max_size=4),
       st.lists(st.floats(0.2, 0.9), min_size=4, max_size=4),
       st.lists(st.floats(1.1e6, 4e6), min_size=2, max_size=2))
def test_random_rhis_like_networks_are_symmetric_positive(bores, rod_fraction, pressures):
    """Any cylinder sizes and working pressures: K_s symmetric positive semi-definite and the
    batch (compiled) evaluation equals the one-off evaluation."""
    lines = (CIRCUITS / "rhis.toml").read_text().splitlines()
    out, corner = [], None
    for line in lines:
        if line.startswith("corner = "):
            corner = line.split('"')[1]
        if line.startswith("bore = "):
            line = f"bore = {bores[('FL', 'FR', 'RL', 'RR').index(corner)]!r}"
        if line.startswith("rod = "):
            i = ("FL", "FR", "RL", "RR").index(corner)
            line = f"rod = {bores[i] * rod_fraction[i]!r}"
        out.append(line)
    text = "\n".join(out)
    text = text.replace("working_pressure = 2.0e6", f"working_pressure = {pressures[0]!r}", 1)
    text = text.replace("working_pressure = 2.0e6", f"working_pressure = {pressures[1]!r}", 1)
    from hydronet import SuspensionModel
    m = SuspensionModel(parse_circuit(text, "random.toml", folder=CIRCUITS))
    der = m.derivation
    k = evaluate(der.K_s, der, m.values)
    np.testing.assert_allclose(k, k.T, rtol=1e-12, atol=1e-6)
    assert np.linalg.eigvalsh(k).min() > 0
    batch = compile_stiffness(der)({n: np.full(3, m.values[n]) for n in der.symbols
                                    if n in m.values})
    np.testing.assert_allclose(batch["K_s"][1], k, rtol=1e-10)
    modal = check(m).modal_stiffness
    np.testing.assert_allclose(modal, modal.T, rtol=1e-12, atol=1e-6)


def test_batch_evaluation_over_arrays(model):
    """The numeric layer evaluates a whole sweep in one call (shape in, shape out)."""
    m = model("rhis")
    der = m.derivation
    fn = compile_stiffness(der)
    values = dict(m.values)
    values["k_A"] = values["k_B"] = np.linspace(0.5, 2.0, 7) * m.values["k_A"]
    out = fn(values)
    assert out["roll"].shape == (7,) and out["K_s"].shape == (7, 4, 4)
    assert np.all(np.diff(out["roll"]) > 0)
    np.testing.assert_allclose(out["pitch"], out["pitch"][0], rtol=1e-12)  # no volume in pitch
