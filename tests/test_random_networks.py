"""Properties of random valid networks: cylinders at random corners, random nets, accumulators
behind valves or pipes. For every one: the modal stiffness is symmetric positive semidefinite;
the coupled linear system is stable (dampers everywhere); the mirrored circuit's stiffness is
``S K S`` (roll and warp flip); the condensed and pressure-state forms give the same
frequencies, the same energy shares and the same mode names; and the linear model is passive,
its energy balance closing along a random input.

The forms are compared on thousands of networks: each example is a random topology (its
symbolic derivation is the expensive part) with :data:`DESIGNS` random designs of it, solved
as one batch. The normal suite runs a derandomized few hundred topologies; the long run is
``HYDRONET_PROPERTY_EXAMPLES=2000 python -m pytest tests/test_random_networks.py -q``
(random, that many topologies in every test of this file).
"""
from __future__ import annotations

import os
import warnings

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.linalg import expm

from hydronet import (
    HydronetError,
    SuspensionModel,
    couple,
    modal_analysis,
    parse_circuit,
)
from hydronet.circuit.parameters import with_parameters
from hydronet.linear.energy import compression_share, flow_share
from hydronet.linear.modal import HYDRAULIC, NAMES, modal_batch

CORNERS = ("FL", "FR", "RL", "RR")
MIRROR = {"FL": "FR", "FR": "FL", "RL": "RR", "RR": "RL"}


@st.composite
def networks(draw) -> str:
    """A circuit file: corner springs and dampers, 1-8 double-acting cylinders at random
    corners, their chambers in 1-4 circuits, each with an accumulator straight on the net, or
    behind a linear valve or a pipe."""
    lines = ['format_version = 1', '[suspension]', 'name = "random"', 'vehicle = "suv-7dof"',
             '[components.springs]', 'type = "spring"', 'corners = ["FL", "FR", "RL", "RR"]',
             f'rate = {draw(st.floats(2e4, 6e4)):.6g}', '[components.dampers]',
             'type = "damper"', 'corners = ["FL", "FR", "RL", "RR"]',
             f'coefficient = {draw(st.floats(1e3, 4e3)):.6g}']
    n_cyl = draw(st.integers(1, 8))
    circuits = draw(st.integers(1, 4))
    chambers = []
    for k in range(n_cyl):
        corner = draw(st.sampled_from(CORNERS))
        bore = draw(st.floats(0.02, 0.05))
        lines += [f'[components.cyl{k}]', 'type = "cylinder"', f'corner = "{corner}"',
                  f'bore = {bore:.6g}', f'rod = {bore * draw(st.floats(0.3, 0.7)):.6g}']
        chambers += [f"cyl{k}.top", f"cyl{k}.bottom"]
    labels = [draw(st.integers(0, circuits - 1)) for _ in chambers]
    used = sorted(set(labels))
    nets = []
    for c in used:
        ports = [f'"{ch}"' for ch, lab in zip(chambers, labels) if lab == c]
        lines += [f'[components.acc{c}]', 'type = "accumulator"',
                  f'volume = {draw(st.floats(1e-4, 5e-4)):.6g}', 'precharge = 1.0e6',
                  'working_pressure = 2.0e6', 'gamma = 1.4']
        link = draw(st.sampled_from(["direct", "valve", "pipe"]))
        if link == "direct":
            nets.append(f'n{c} = [{", ".join(ports)}, "acc{c}.port"]')
        elif link == "valve":
            lines += [f'[components.v{c}]', 'type = "valve"',
                      f'resistance = {draw(st.floats(1e8, 1e9)):.6g}']
            nets += [f'n{c} = [{", ".join(ports)}, "v{c}.a"]', f'g{c} = ["v{c}.b", "acc{c}.port"]']
        else:
            lines += [f'[components.p{c}]', 'type = "pipe"',
                      f'length = {draw(st.floats(0.5, 5.0)):.6g}', 'diameter = 0.01']
            nets += [f'n{c} = [{", ".join(ports)}, "p{c}.a"]', f'g{c} = ["p{c}.b", "acc{c}.port"]']
    lines += ['[fluid]', 'density = 870', 'viscosity = 0.03', 'bulk_modulus = 1.4e9', '[nets]']
    return "\n".join(lines + nets) + "\n"


def modal_stiffness_matrix(circuit) -> np.ndarray:
    """``Phi^T K_i Phi`` at the file's values (the certificate's matrix, numerically)."""
    from hydronet.statics.numeric import evaluate
    model = SuspensionModel(circuit)
    der = model.derivation
    return np.asarray(evaluate(der.modal(der.K_interconnection), der, model.values), float)


def load(text: str, where: str = "random.toml"):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return parse_circuit(text, where)
        except HydronetError:
            assume(False)


EXAMPLES = int(os.environ.get("HYDRONET_PROPERTY_EXAMPLES", "0")) or None
"""Topologies per test for a long run (random); the normal suite's counts are derandomized."""


def examples(normal: int) -> settings:
    """Hypothesis settings: ``normal`` derandomized examples, or the long run's count."""
    return settings(max_examples=EXAMPLES or normal, deadline=None, derandomize=EXAMPLES is None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


SETTINGS = examples(60)
DESIGNS = 32
"""Designs of each random topology in the comparison of the two forms (the file's own
values first)."""
RANGES = {("spring", "rate"): (2e4, 6e4), ("damper", "coefficient"): (1e3, 4e3),
          ("cylinder", "bore"): (0.02, 0.05), ("accumulator", "volume"): (1e-4, 5e-4),
          ("valve", "resistance"): (1e8, 1e9), ("pipe", "length"): (0.5, 5.0)}
"""The ranges of :func:`networks` (N/m, N s/m, m, m^3, Pa s/m^3, m), per component type."""


def random_designs(circuit, seed: int, count: int) -> dict[str, np.ndarray]:
    """``count`` designs of a circuit: design 0 its own values, the others uniform in
    :data:`RANGES` (a cylinder's rod 0.3-0.7 of its bore)."""
    rng = np.random.default_rng(seed)
    out = {}
    for name, comp in circuit.components.items():
        for (kind, param), (low, high) in RANGES.items():
            if comp.type_name == kind:
                out[f"{name}.{param}"] = np.r_[comp.values[param], rng.uniform(low, high, count - 1)]
        if comp.type_name == "cylinder":
            ratio = comp.values["rod"] / comp.values["bore"]
            out[f"{name}.rod"] = out[f"{name}.bore"] * np.r_[ratio, rng.uniform(0.3, 0.7, count - 1)]
    return out


@SETTINGS
@given(networks())
def test_modal_stiffness_is_symmetric_positive_semidefinite(text):
    k = modal_stiffness_matrix(load(text))
    scale = max(1.0, np.abs(k).max())
    np.testing.assert_allclose(k, k.T, atol=1e-9 * scale)
    assert np.linalg.eigvalsh(k).min() >= -1e-9 * scale


@SETTINGS
@given(networks())
def test_mirrored_circuit_flips_roll_and_warp(text):
    import re
    mirrored = re.sub(r'"(FL|FR|RL|RR)"', lambda m: f'"{MIRROR[m.group(1)]}"', text)
    k = modal_stiffness_matrix(load(text))
    k_m = modal_stiffness_matrix(load(mirrored))
    s = np.diag([1.0, -1.0, 1.0, -1.0])
    np.testing.assert_allclose(k_m, s @ k @ s, atol=1e-9 * max(1.0, np.abs(k).max()))


@examples(200)
@given(networks(), st.integers(0, 2 ** 31))
def test_coupled_system_is_stable_and_both_forms_agree(text, seed):
    """Each of DESIGNS designs: stable; the condensed (``auto``) and pressure-state forms have
    the same frequencies (rtol 1e-6), energy shares (atol 1e-9, each form's summing to 1
    within 1e-12) and mode names, numbers included.

    The whole batch is compared at once (:func:`modal_batch`); a design with two modes of
    equal frequency (within 1e-9, whose eigenvectors are any mix until
    :func:`modal_analysis` aligns them) and design 0 (the file's values, often symmetric)
    are compared through :func:`modal_analysis`, the names as printed."""
    circuit = load(text)
    model = SuspensionModel(with_parameters(circuit, random_designs(circuit, seed, DESIGNS)))
    auto = couple(model, hydraulics="auto", outputs=False)
    states = couple(model, hydraulics="states", outputs=False)
    lam = np.linalg.eigvals(states.A)
    assert np.all(lam.real.max(axis=-1) <= 1e-9 * np.abs(lam).max(axis=-1)), "unstable"
    a, b = modal_batch(auto), modal_batch(states)
    width = a["frequency_hz"].shape[-1]
    assert np.all(np.isnan(b["frequency_hz"][:, width:])), "a mode of one form only"
    b = {k: b[k][:, :width] for k in ("frequency_hz", "name_code", "energy")}
    np.testing.assert_allclose(a["frequency_hz"], b["frequency_hz"], rtol=1e-6)
    f = a["frequency_hz"]
    repeated = np.any(np.diff(f, axis=-1) <= 1e-9 * f[:, 1:], axis=-1)
    plain = ~repeated
    np.testing.assert_array_equal(a["name_code"][plain], b["name_code"][plain])
    for form in (a, b):
        ok = ~np.isnan(form["frequency_hz"])
        np.testing.assert_allclose(form["energy"][ok].sum(axis=-1), 1.0, atol=1e-12)
        hydraulic = form["name_code"][ok] == NAMES.index("hydraulic")
        shares = form["energy"][ok]
        np.testing.assert_array_equal((flow_share(shares) > HYDRAULIC)
                                      & (compression_share(shares) > HYDRAULIC), hydraulic)
    np.testing.assert_allclose(a["energy"][plain], b["energy"][plain], atol=1e-9)
    for k in {0, *np.flatnonzero(repeated)}:
        ma, mb = modal_analysis(auto.designs(k)), modal_analysis(states.designs(k))
        assert [m.name for m in ma.modes] == [m.name for m in mb.modes], (k, ma, mb)
        np.testing.assert_allclose([list(m.energy.values()) for m in ma.modes],
                                   [list(m.energy.values()) for m in mb.modes], atol=1e-9)


def energy_matrix(system) -> np.ndarray:
    """The stored energy ``x^T P x / 2`` of a coupled system: potential energy of the
    mechanical stiffness (from ``A``: ``K = -M A_vq``), kinetic energy, and the hydraulic
    compliances and inertances (the system's ``weights``)."""
    n = len(system.energy_weights)
    dofs = [i for i, s in enumerate(system.states) if s.endswith("_dot")]
    q = [system.states.index(system.states[i][:-4]) for i in dofs]
    m = np.diag(system.energy_weights[dofs])
    p = np.diag(system.energy_weights).astype(float)
    p[np.ix_(q, q)] = -m @ system.A[np.ix_(dofs, q)]
    assert np.allclose(p, p.T, atol=1e-6 * np.abs(p).max()), "stiffness not symmetric"
    return p + np.zeros((n, n))


@examples(25)
@given(networks(), st.integers(0, 2 ** 31))
def test_linear_model_is_passive_and_its_energy_balance_closes(text, seed):
    system = couple(SuspensionModel(load(text)), hydraulics="states")
    p = energy_matrix(system)
    loss = -(p @ system.A + system.A.T @ p) / 2           # dissipation, x^T loss x >= 0
    scale = np.abs(loss).max()
    assert np.linalg.eigvalsh(loss).min() >= -1e-8 * scale, "the model creates energy"
    # a random piecewise-constant road input, integrated exactly step by step
    rng = np.random.default_rng(seed)
    dt, steps = 2e-3, 200
    n, m = system.A.shape[0], system.B.shape[1]
    big = np.zeros((n + m, n + m))
    big[:n, :n], big[:n, n:] = system.A, system.B
    sub = 16  # the power integrals by Simpson's rule inside each step
    props = np.array([expm(big * t)[:n] for t in np.linspace(0, dt, sub + 1)])
    w = np.array([1] + [4, 2] * (sub // 2 - 1) + [4, 1]) * (dt / sub) / 3
    x = np.zeros(n)
    supplied = dissipated = 0.0
    for _ in range(steps):
        u = rng.normal(0, 0.01, m)
        xs = props @ np.concatenate([x, u])               # (sub + 1, n)
        supplied += w @ (xs @ (p @ system.B @ u))
        dissipated += w @ np.einsum("ki,ij,kj->k", xs, loss, xs)
        x = xs[-1]
    stored = x @ p @ x / 2
    assert abs(supplied - dissipated - stored) <= 1e-5 * max(abs(supplied), abs(stored), 1e-12)
