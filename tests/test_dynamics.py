"""Coupled linear dynamics: exact physics, invariants, and the thesis's modal tables as data.

Tolerances are stated per assertion. Where our numbers differ from the thesis by more than a
few percent, docs/validation.md explains why and the tests assert our physics.
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from hydronet import SuspensionModel, load_circuit, parse_circuit
from hydronet.circuit.parameters import grid, with_parameters
from hydronet.linear.coupler import couple
from hydronet.linear.modal import NAMES, modal_analysis, modal_batch
from hydronet.linear.response import frequency_response, step_response

from .conftest import CIRCUITS, DATA, SHIPPED
from .test_invariants import mirrored

THESIS = json.loads((DATA / "thesis_modal.json").read_text())


def modes(name, lin="polytropic", body="7dof", hydraulics="auto"):
    m = SuspensionModel(load_circuit(CIRCUITS / f"{name}.toml"), lin)
    return modal_analysis(couple(m, body, hydraulics))


def freqs(result):
    return np.array(sorted(m.frequency_hz for m in result.modes))


# -- exact physics -----------------------------------------------------------------------
def test_zwhpis_warp_is_the_bare_wheel_on_its_tyre():
    """Zero suspension warp stiffness: warp at sqrt(k_t/m_u)/2pi = 12.28 Hz (thesis eq 6.28)."""
    warp = modes("zwhpis").by_name()["warp"]
    assert warp.frequency_hz == pytest.approx(np.sqrt(250e3 / 42) / (2 * np.pi), rel=1e-3)


def test_fixed_body_wheel_hop_closed_form():
    """Fixed body, SD: each wheel is a mass on spring + tyre: sqrt((k + k_t)/m_u)/2pi (1e-9)."""
    f = freqs(modes("sd", body="fixed-body"))
    expected = np.sqrt((np.array([40e3, 40e3, 44e3, 44e3]) + 250e3) / 42) / (2 * np.pi)
    np.testing.assert_allclose(np.sort(f), np.sort(expected), rtol=1e-9)


@pytest.mark.parametrize("name", ["rhis", "phis", "rpitis", "x-struts", "zwhpis",
                                  "rpitis-half"])
def test_pressure_states_and_condensed_forms_give_the_same_modes(name):
    """Same frequencies (rtol 1e-9), names and energy shares (atol 1e-12; each mode's sum 1
    within 1e-12) in both forms."""
    a, b = modes(name, hydraulics="auto"), modes(name, hydraulics="states")
    np.testing.assert_allclose(freqs(a), freqs(b), rtol=1e-9)
    assert [m.name for m in a.modes] == [m.name for m in b.modes]
    shares = np.array([[list(m.energy.values()) for m in r.modes] for r in (a, b)])
    np.testing.assert_allclose(shares.sum(axis=-1), 1.0, atol=1e-12)
    np.testing.assert_allclose(shares[0], shares[1], atol=1e-12)


def pipe_circuit(hydraulics):
    """The coupled tests/data/pipe_pitch_142hz.toml (its stiff accumulator warns, on
    purpose)."""
    import warnings

    from hydronet.errors import PlausibilityWarning
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PlausibilityWarning)
        circuit = load_circuit(DATA / "pipe_pitch_142hz.toml")
    return couple(SuspensionModel(circuit), hydraulics=hydraulics)


def test_pipe_circuit_142_hz_mode_is_hydraulic_in_both_forms():
    """The case of issue 22: a 142.1 Hz mode named "wheel pitch 2" with circuit B condensed
    and "hydraulic" with B a pressure state. Both forms now give every mode the same name
    and the same energy shares (atol 1e-12), B's compression counted in both (with B
    condensed, from its pressure ``G L q / c``). The 142 Hz mode is the oil's own: 60 % of
    its kinetic energy is pipe oil, 99.7 % of its potential energy oil and gas. The 33 Hz
    mode has 90 % of its potential energy in the gas but 60 % of its kinetic energy in the
    wheels: wheel pitch, a wheel mode on a gas spring."""
    auto, states = pipe_circuit("auto"), pipe_circuit("states")
    assert "p_B" in states.states and "p_B" not in auto.states  # B condensed in auto
    assert auto.condensed_pressure.shape == (1, 7)  # Pa per coordinate, rebuilt from q
    a, b = modal_analysis(auto), modal_analysis(states)
    names = ["body roll", "body bounce", "body pitch", "wheel bounce", "wheel roll", "warp",
             "wheel pitch", "hydraulic"]
    for r in (a, b):
        assert [m.name for m in r.modes] == names
        top = r.modes[-1]
        assert top.frequency_hz == pytest.approx(142.14, abs=0.01)
        assert top.flow_share == pytest.approx(0.601, abs=1e-3)
        assert top.compression_share == pytest.approx(0.997, abs=1e-3)
        pitch = r.by_name()["wheel pitch"]
        assert pitch.frequency_hz == pytest.approx(33.34, abs=0.01)
        assert pitch.flow_share == pytest.approx(0.359, abs=1e-3)
        assert pitch.compression_share == pytest.approx(0.902, abs=1e-3)
        # no valve: the amplitude energies are half kinetic, half potential (to 1e-9)
        for m in r.modes:
            kinetic = m.energy["body"] + m.energy["wheels"] + m.energy["flow"]
            assert kinetic == pytest.approx(0.5, abs=1e-9), m.name
    shares = np.array([[list(m.energy.values()) for m in r.modes] for r in (a, b)])
    np.testing.assert_allclose(shares[0], shares[1], atol=1e-12)


def test_without_pipes_no_mode_is_hydraulic():
    """ZWHPIS (no coil springs: the body rides on gas) keeps 38-45 % of its body modes'
    energy (75-90 % of their potential energy) in the gas, yet no oil moves in a pipe: every
    mode's pipe-flow share is 0 and none is hydraulic, in both forms."""
    for hydraulics in ("auto", "states"):
        r = modes("zwhpis", hydraulics=hydraulics)
        assert all(m.flow_share == 0 and m.name != "hydraulic" for m in r.modes)
        body = [m.hydraulic_share for m in r.modes if m.name.startswith("body")]
        assert 0.35 < min(body) and max(body) < 0.5
        assert min(m.compression_share for m in r.modes if m.name.startswith("body")) > 0.7


def test_rhis_changes_only_roll():
    """RHIS leaves bounce, pitch and warp within 1 % of SD and raises roll (thesis 3.3.4)."""
    sd, rhis = modes("sd").by_name(), modes("rhis").by_name()
    for mode in ("body bounce", "body pitch", "warp"):
        assert rhis[mode].frequency_hz == pytest.approx(sd[mode].frequency_hz, rel=0.01), mode
    assert rhis["body roll"].frequency_hz > 1.3 * sd["body roll"].frequency_hz


def test_arb_raises_warp_and_roll():
    sd, arb = modes("sd").by_name(), modes("arb").by_name()
    assert arb["warp"].frequency_hz > sd["warp"].frequency_hz * 1.05
    assert arb["body roll"].frequency_hz > sd["body roll"].frequency_hz * 1.15
    assert arb["body bounce"].frequency_hz == pytest.approx(sd["body bounce"].frequency_hz,
                                                            rel=1e-9)


def test_body_roll_is_springs_and_tyres_in_series():
    """SD body roll: sqrt(k/I_xx)/2pi with each axle's suspension and tyre roll stiffness in
    series, within 2 % (the wheels' own inertia is the difference)."""
    w = 1.15
    front = 1 / (1 / (40e3 * w**2 / 2) + 1 / (250e3 * w**2 / 2))
    rear = 1 / (1 / (44e3 * w**2 / 2) + 1 / (250e3 * w**2 / 2))
    expected = np.sqrt((front + rear) / 870) / (2 * np.pi)
    assert modes("sd").by_name()["body roll"].frequency_hz == pytest.approx(expected, rel=0.02)


def test_pitch_plane_pair_against_two_dof_closed_form():
    """Body bounce/pitch of SD against the 2-DOF heave-pitch model with tyres in series
    (wheel masses neglected): frequencies within 2 %, pitch/heave ratio of the lower mode
    within 3 %."""
    kf, kr = (2 / (1 / k + 1 / 250e3) for k in (40e3, 44e3))
    lf, lr, m, i = 1.37, 1.48, 1800.0, 3700.0
    k = np.array([[kf + kr, -kf * lf + kr * lr], [-kf * lf + kr * lr, kf * lf**2 + kr * lr**2]])
    lam, vec = np.linalg.eig(np.linalg.solve(np.diag([m, i]), k))
    order = np.argsort(lam)
    expected = np.sqrt(lam[order]) / (2 * np.pi)
    res = modes("sd")
    pair = sorted((mm for mm in res.modes if mm.name in ("body bounce", "body pitch")),
                  key=lambda mm: mm.frequency_hz)
    np.testing.assert_allclose([p.frequency_hz for p in pair], expected, rtol=0.02)
    low = vec[:, order[0]]
    assert pair[0].shape["theta"] / pair[0].shape["z_0"] == pytest.approx(low[1] / low[0],
                                                                         rel=0.03)


def test_every_shipped_circuit_is_stable():
    for name in SHIPPED:
        system = couple(SuspensionModel(load_circuit(CIRCUITS / f"{name}.toml")))
        lam = np.linalg.eigvals(system.A)
        assert lam.real.max() < 1e-6 * np.abs(lam).max(), name


@pytest.mark.parametrize("name", ["arb", "rhis", "zwhpis"])
def test_mirror_symmetric_modes(name):
    text = (CIRCUITS / f"{name}.toml").read_text()
    a = modal_analysis(couple(SuspensionModel(parse_circuit(text, "a.toml", folder=CIRCUITS))))
    b = modal_analysis(couple(SuspensionModel(parse_circuit(mirrored(text), "b.toml",
                                                            folder=CIRCUITS))))
    np.testing.assert_allclose(freqs(a), freqs(b), rtol=1e-9)


def test_static_gain_of_pitch_moment_step():
    """The step response settles at the static deflection (DC gain -C A^-1 B + D, 1e-3)."""
    system = couple(SuspensionModel(load_circuit(CIRCUITS / "sd.toml")))
    res = step_response(system, "pitch_moment", 1000.0, duration=8.0, dt=2e-3,
                        outputs=["pitch"])
    sub = system.select(["pitch_moment"], ["pitch"])
    dc = (-sub.C @ np.linalg.solve(sub.A, sub.B) + sub.D)[0, 0] * 1000.0
    assert res.output("pitch")[-1] == pytest.approx(dc, rel=1e-3)
    kf, kr = (2 / (1 / k + 1 / 250e3) for k in (40e3, 44e3))
    lf, lr = 1.37, 1.48
    kzz, kzt, ktt = kf + kr, -kf * lf + kr * lr, kf * lf**2 + kr * lr**2
    assert dc == pytest.approx(1000.0 * kzz / (kzz * ktt - kzt**2), rel=1e-9)


def test_phis_limits_pitch_under_braking():
    """Thesis figure 3.11: PHIS pitches less than SD under a pitch moment step."""
    sd = step_response(couple(SuspensionModel(load_circuit(CIRCUITS / "sd.toml"))),
                       "pitch_moment", 1000.0)
    phis = step_response(couple(SuspensionModel(load_circuit(CIRCUITS / "phis.toml"))),
                         "pitch_moment", 1000.0)
    assert np.abs(phis.output("pitch")).max() < 0.85 * np.abs(sd.output("pitch")).max()


# -- frequency responses -------------------------------------------------------------------
F = np.logspace(-2, 2, 400)


def warp_tyre(name, corner):
    system = couple(SuspensionModel(load_circuit(CIRCUITS / f"{name}.toml")))
    return frequency_response(system, F, ["warp"], [f"tyre_load_{corner}"]).magnitude_db(
        f"tyre_load_{corner}", "warp")


def test_warp_tyre_load_trends():
    """Figures 3.8 and 6.4: ARB above SD at low frequency (thesis: about +3 dB front, +5 dB
    rear; we assert 3 dB within 1.5 dB), ZWHPIS falling towards zero as the frequency goes to
    0, all the same above 10 Hz (within 1 dB at 30 Hz and above). Quasi-statically a warp
    loads all four tyres equally (force and moment balance), so the front and rear ARB gains
    must be equal there (0.1 dB): the thesis's 3 vs 5 dB is read off a plot, not statics."""
    sd_f, arb_f, z_f = (warp_tyre(n, "FL") for n in ("sd", "arb", "zwhpis"))
    sd_r, arb_r = (warp_tyre(n, "RR") for n in ("sd", "arb"))
    assert arb_f[0] - sd_f[0] == pytest.approx(3.0, abs=1.5)
    assert arb_r[0] - sd_r[0] == pytest.approx(arb_f[0] - sd_f[0], abs=0.1)
    assert z_f[0] < sd_f[0] - 40  # two decades lower at 0.01 Hz
    assert np.all(np.diff(z_f[F < 0.5]) > 0)  # rising with frequency: no static stiffness
    high = F >= 30
    for curve in (arb_f, z_f):
        assert np.max(np.abs(curve[high] - sd_f[high])) < 1.0


def test_frf_modal_evaluation_equals_direct_solve():
    system = couple(SuspensionModel(load_circuit(CIRCUITS / "rpitis-half.toml")))
    f = np.array([0.05, 0.7, 1.5, 13.0, 60.0])
    h = frequency_response(system, f).H
    w = 2j * np.pi * f
    direct = np.stack([system.C @ np.linalg.solve(wk * np.eye(system.A.shape[0]) - system.A,
                                                  system.B) + system.D for wk in w])
    np.testing.assert_allclose(h, direct, rtol=1e-8, atol=1e-8 * np.abs(direct).max())


def test_scipy_export(tmp_path):
    system = couple(SuspensionModel(load_circuit(CIRCUITS / "rhis.toml")))
    ss = system.to_scipy()
    np.testing.assert_array_equal(ss.A, system.A)
    assert len(system.states) == ss.A.shape[0] and len(system.inputs) == ss.B.shape[1]
    assert "warp" in system.inputs and "tyre_load_RR" in system.outputs


# -- batch ---------------------------------------------------------------------------------
def test_batch_modal_equals_one_by_one():
    circuit = load_circuit(CIRCUITS / "rhis.toml")
    axes = grid(**{"acc_A.volume": [2e-4, 3.2e-4, 5e-4], "cyl_FL.bore": [0.028, 0.032]})
    batch = modal_batch(couple(SuspensionModel(with_parameters(circuit, axes))))
    for k in range(6):
        one = with_parameters(circuit, {n: v[k] for n, v in axes.items()})
        single = modal_analysis(couple(SuspensionModel(one)))
        np.testing.assert_allclose(batch["frequency_hz"][k], freqs(single), rtol=1e-9)
        assert [NAMES[c] for c in batch["name_code"][k]] == [m.name for m in single.modes]


def test_override_errors_name_the_parameter():
    from hydronet import CircuitFileError
    circuit = load_circuit(CIRCUITS / "rhis.toml")
    with pytest.raises(CircuitFileError, match="did you mean 'acc_A'"):
        with_parameters(circuit, {"acc_a.volume": 1e-4})
    with pytest.raises(CircuitFileError, match="must be smaller than bore"):
        with_parameters(circuit, {"cyl_FL.rod": np.array([0.01, 0.04])})


# -- the thesis's modal tables as data -------------------------------------------------------
WHEEL = ("wheel bounce", "wheel roll", "wheel pitch", "warp")
def physical(mine, name):
    """Our mode with the physical content of the thesis's wheel mode ``name``."""
    return mine.get(THESIS["aliases"]["wheel"].get(name)) or mine[name]


@pytest.mark.parametrize("table,name", [("table_3_4", "sd"), ("table_3_4", "arb"),
                                        ("table_3_4", "rhis"), ("table_3_6", "phis"),
                                        ("table_6_2", "sd"), ("table_6_2", "zwhpis")])
def test_wheel_modes_close_to_thesis(table, name):
    """Wheel-dominated modes within 4 % of the thesis (they hang on the tyres)."""
    ours = modes(name).by_name()
    for mode in WHEEL:
        assert physical(ours, mode).frequency_hz == pytest.approx(THESIS[table][name][mode],
                                                                  rel=0.04), mode


@pytest.mark.parametrize("name", ["sd", "arb", "rhis"])
def test_body_pitch_plane_pair_close_to_thesis_by_frequency(name):
    """The body bounce/pitch pair within 2 % of Table 3.4 when paired by frequency (the
    names of the pair differ, see docs/validation.md)."""
    ours = sorted(m.frequency_hz for m in modes(name).modes
                  if m.name in ("body bounce", "body pitch"))
    theirs = sorted(THESIS["table_3_4"][name][m] for m in ("body bounce", "body pitch"))
    np.testing.assert_allclose(ours, theirs, rtol=0.02)


def test_phis_pitch_plane_pair_against_table_3_6():
    """PHIS: bounce within 2 % of Table 3.6; pitch 5.7 % above it (1.712 against 1.62 Hz),
    a difference recorded in docs/validation.md, asserted as it stands (5-7 %)."""
    ours = modes("phis").by_name()
    t36 = THESIS["table_3_6"]["phis"]
    assert ours["body bounce"].frequency_hz == pytest.approx(t36["body bounce"], rel=0.02)
    assert 1.05 < ours["body pitch"].frequency_hz / t36["body pitch"] < 1.07


def test_rhis_roll_matches_thesis():
    assert modes("rhis").by_name()["body roll"].frequency_hz == pytest.approx(
        THESIS["table_3_4"]["rhis"]["body roll"], rel=0.01)


def test_pitch_plane_pair_against_table_3_3_by_physical_content():
    """Table 3.3's 1.38 Hz mode moves the front axle (front wheels 0.31, rear 0.03), as our
    1.386 Hz mode does; frequencies within 1 %. Its pitch column is nose-up (eqs 3.8, 3.36):
    pitch/heave -0.648 nose-down against our -0.731 (within 15 %). The node is near the rear
    axle: the thesis's shape puts it just outside the wheelbase (bounce), ours just inside
    (pitch); the 2-DOF closed form above confirms ours."""
    sd = modes("sd").by_name()
    front_mode, rear_mode = sd["body pitch"], sd["body bounce"]
    t33 = THESIS["table_3_3"]
    assert front_mode.frequency_hz == pytest.approx(t33["frequency_hz"]["body bounce"], rel=0.01)
    assert rear_mode.frequency_hz == pytest.approx(t33["frequency_hz"]["body pitch"], rel=0.01)
    assert abs(front_mode.shape["z_FL"]) > 10 * abs(front_mode.shape["z_RL"])
    ratio = front_mode.shape["theta"] / front_mode.shape["z_0"]
    assert ratio == pytest.approx(-t33["pitch_over_heave"]["body bounce"], rel=0.15)
    assert -1.48 < front_mode.centre < -1.3  # inside the wheelbase, near the rear axle


@pytest.mark.parametrize("name", ["zwhpis", "rpitis-half"])
def test_eliminated_nets_equal_nets_with_a_tiny_oil_compliance(name):
    """Nets without compliance are eliminated algebraically; giving them a tiny oil
    compliance instead (every net a pressure state) must give the same mechanical modes
    (rtol 1e-4): an independent check of the elimination."""
    import re
    text = (CIRCUITS / f"{name}.toml").read_text()
    text = re.sub(r"^(bore = .*)$", r"\1\ndead_volume = 1e-8", text, flags=re.M)
    if "[fluid]" not in text:
        text += "\n[fluid]\nbulk_modulus = 1.4e9\n"
    stiff = modal_analysis(couple(SuspensionModel(parse_circuit(text, "x.toml",
                                                                folder=CIRCUITS)), hydraulics="states"))
    base = modes(name)
    mech = [m for m in stiff.modes if m.name != "hydraulic"]
    np.testing.assert_allclose(sorted(m.frequency_hz for m in mech)[:7], freqs(base), rtol=1e-4)


def test_chunked_sweep_equals_one_batch():
    """modal_sweep shares one derivation across chunks; its values come from each chunk."""
    from hydronet.linear.modal import modal_sweep
    circuit = load_circuit(CIRCUITS / "rhis.toml")
    axes = grid(**{"acc_A.volume": np.linspace(1e-4, 5e-4, 7),
                   "cyl_FL.bore": np.linspace(0.025, 0.04, 5)})
    whole = modal_batch(couple(SuspensionModel(with_parameters(circuit, axes)), outputs=False))
    swept = modal_sweep(circuit, axes, chunk=8)
    np.testing.assert_allclose(swept["frequency_hz"], whole["frequency_hz"], rtol=1e-12)
    np.testing.assert_array_equal(swept["name_code"], whole["name_code"])
