"""A circuit's pipe as lumped, segmented or distributed (issue 27): the realisations against
the four-pole matrix, the exact frequency response, convergence of segments, equality at low
frequency for every shipped circuit, energy balance of the time-domain network, the lumped
model's warning and the command line."""
from __future__ import annotations

import numpy as np
import pytest

from hydronet import SuspensionModel, load_circuit
from hydronet.circuit.components.pipe import Pipe
from hydronet.circuit.fluid import Fluid
from hydronet.circuit.loader import parse_circuit
from hydronet.circuit.parameters import with_parameters, with_pipe_model
from hydronet.cli.main import main
from hydronet.errors import CircuitFileError, HydronetError
from hydronet.linear.coupler import couple
from hydronet.linear.lines import Line, admittance, line_matrix, segments_matrix
from hydronet.linear.pipemodels import (
    SEGMENT_LIMIT,
    lumped_error,
    lumped_limit_frequency,
    mode_count,
    pipe_advice,
    profile_branches,
    realise,
    segment_count,
)
from hydronet.linear.response import frequency_response
from hydronet.timedomain.network import NonlinearNetwork

from .conftest import CIRCUITS, SHIPPED

OIL = Fluid(density=870.0, bulk_modulus=1.5e9, viscosity=0.0261)
MODELS = ("lumped", "segments", "distributed")


def pipe(model="distributed", **values) -> Pipe:
    return Pipe("line", {"length": 3.0, "diameter": 0.008, "model": model, **values})


def relative(a, b):
    return np.linalg.norm(a - b, axis=(-1, -2)) / np.linalg.norm(b, axis=(-1, -2))


ONE_LINE = """
[suspension]
name = "one line"
vehicle = "suv-7dof"
[components.springs]
type = "spring"
corners = ["FL", "FR", "RL", "RR"]
rate = 40e3
[components.dampers]
type = "damper"
corners = ["FL", "FR", "RL", "RR"]
coefficient = 2500
[components.strut_FL]
type = "strut"
corner = "FL"
bore = 0.03
[components.line]
type = "pipe"
length = {length}
diameter = 0.008
model = "{model}"
max_frequency = {fmax}
{extra}
[components.acc]
type = "accumulator"
volume = 3.2e-4
precharge = 1.0e6
working_pressure = 2.0e6
gamma = 1.4
[fluid]
density = 870
bulk_modulus = 1.5e9
viscosity = 0.0261
[nets]
S = ["strut_FL.chamber", "line.a"]
T = ["line.b", "acc.port"]
"""


def one_line(model="distributed", length=10.0, fmax=50.0, extra=""):
    return SuspensionModel(parse_circuit(ONE_LINE.format(model=model, length=length, fmax=fmax,
                                                         extra=extra)))


# --- the parts of each model against the four-pole matrix ---------------------------------

def test_profile_branches_are_the_laminar_column_and_keep_its_limits():
    """The Bessel-zero branches sum to A N(s) / (rho L s): exactly at DC (Hagen-Poiseuille)
    and at high frequency (plug flow), and within 1e-3 up to the frequency of interest."""
    line = Line.from_pipe(pipe(), OIL)
    branches = profile_branches(line, 200.0, 1.0, 0, 1, "column")
    assert len(branches) > 3
    conductance = sum(1 / b.resistance for b in branches)
    assert conductance == pytest.approx(1 / line.resistance, rel=1e-12)
    assert sum(1 / b.inertance for b in branches) == pytest.approx(1 / line.inertance, rel=1e-12)
    s = 2j * np.pi * np.geomspace(0.01, 200.0, 60)
    bank = sum(1 / (b.resistance + s * b.inertance) for b in branches)
    exact = 1 / (line.series_impedance(s) * line.length)
    assert np.max(np.abs(bank / exact - 1)) < 1e-3


@pytest.mark.parametrize("count", [1, 3, 8])
def test_segments_without_profile_branches_are_the_pi_chain(count):
    """The nodal elimination of a segmented pipe equals the four-pole chain of pi-sections
    (lines.segments_matrix) when the oil is so viscous that no profile branch is kept."""
    fluid = Fluid(density=870.0, bulk_modulus=1.5e9, viscosity=50.0)
    parts = realise(pipe("segments", segments=float(count)), fluid)
    assert len(parts.branches) == count  # one branch per segment: the steady column
    s = 2j * np.pi * np.geomspace(0.1, 2000.0, 40)
    chain = admittance(segments_matrix(parts.line, s, count))
    assert np.max(relative(parts.end_admittance(s), chain)) < 1e-9


@pytest.mark.parametrize("model", MODELS)
def test_every_model_is_passive_reciprocal_and_holds_the_line_s_oil(model):
    """Symmetric admittance with a positive semi-definite real part at every frequency, and
    the whole compliance V / K_e at low frequency, wall included (1e-9)."""
    p = pipe(model, wall_thickness=0.001, wall_modulus=2.1e11)
    parts = realise(p, OIL)
    s = 2j * np.pi * np.geomspace(0.01, 5000.0, 80)
    y = parts.end_admittance(s)
    assert np.max(np.abs(y - np.swapaxes(y, -1, -2))) <= 1e-12 * np.max(np.abs(y))
    real = np.linalg.eigvalsh((y + np.conj(np.swapaxes(y, -1, -2))).real / 2)
    assert np.all(real >= -1e-12 * np.max(np.abs(y), axis=(-1, -2))[:, None])
    s0 = np.array([2j * np.pi * 1e-6])
    held = (parts.end_admittance(s0).sum(axis=(-1, -2)) / s0).real[0]
    assert held == pytest.approx(p.compliance(OIL), rel=1e-9)
    assert p.compliance(OIL) == pytest.approx(
        p.volume * (1 / 1.5e9 + 0.008 / (2.1e11 * 0.001)), rel=1e-12)


@pytest.mark.parametrize("length", [0.5, 3.0, 10.0])
def test_modes_meet_their_tolerance_and_converge_to_the_line(length):
    """The distributed pipe's time-domain form is within 2.5 % of the four-pole matrix up to
    its frequency of interest (4 % for a 10 m line, whose resonances lie inside it: friction
    taken at each mode's own frequency limits the modes there), and approaches it at 20-50 Hz
    as that frequency (and so the modes kept) rises."""
    s = 2j * np.pi * np.array([20.0, 50.0])
    errors = []
    for fmax in (50.0, 200.0, 800.0, 3200.0):
        parts = realise(pipe(length=length, max_frequency=fmax), OIL)
        grid = 2j * np.pi * np.linspace(fmax / 20, fmax, 20)
        own = relative(parts.end_admittance(grid), admittance(line_matrix(parts.line, grid)))
        assert np.max(own) < (0.025 if length < 5 else 0.04), (fmax, np.max(own))
        errors.append(np.max(relative(parts.end_admittance(s), admittance(
            line_matrix(parts.line, s)))))
    if length < 5:
        assert errors[-1] < 2e-3 and errors[-1] < errors[0] / 5, errors
    else:   # 50 Hz near the first resonance (66 Hz): the plateau of the frozen friction
        assert max(errors) < 0.04 and errors[-1] <= errors[0], errors


def test_counts_follow_the_frequency_of_interest():
    line = Line.from_pipe(pipe(), OIL)
    assert lumped_error(SEGMENT_LIMIT) == pytest.approx(0.01, rel=1e-6)
    theta = 2 * np.pi * 400.0 * line.length / line.wave_speed
    assert segment_count(line, 400.0) == int(np.ceil(theta / SEGMENT_LIMIT))
    assert segment_count(line, 1e-3) == 1
    first = line.wave_speed / (2 * line.length)
    assert mode_count(line, 1.0) == 0    # the column alone, far below the first resonance
    assert mode_count(line, 5 * first) == 10


def test_segment_count_keeps_resonances_and_admittance_close_on_the_lossless_line():
    """With the automatic count, the chain's admittance is within 2 % of the exact lossless
    line below its first resonance, and its first resonances within 0.25 %."""
    fluid = Fluid(density=870.0, bulk_modulus=1.5e9, viscosity=1e-9)  # nearly lossless
    for fmax in (50.0, 200.0, 400.0):
        parts = realise(pipe("segments", max_frequency=fmax), fluid)
        first = parts.line.wave_speed / (2 * parts.line.length)
        s = 2j * np.pi * np.linspace(1.0, min(fmax, 0.95 * first), 50)
        err = relative(parts.end_admittance(s), admittance(line_matrix(parts.line, s)))
        assert np.max(err) < 0.02, (fmax, np.max(err))
        n = len(parts.branches)
        for k in range(1, int(fmax / first) + 1):   # the chain's k-th resonance
            chain = 2 * n * np.sin(k * np.pi / (2 * n)) / (k * np.pi)
            assert abs(chain - 1) < 0.0025


# --- the circuit: exact frequency response, convergence, low frequency ---------------------

def test_distributed_frequency_response_is_the_four_pole_line():
    """With a distributed line, the strut's response equals an independent nodal solution
    of the line between the strut's and the accumulator's nets, at every frequency (1e-8)."""
    model = one_line()
    system = couple(model, "fixed-body")
    f = np.geomspace(0.5, 400.0, 120)
    h = frequency_response(system, f, ["road_FL"], ["tyre_load_FL"]).H[:, 0, 0]
    # independent: wheel mass on tyre, spring, damper and the strut's hydraulic force from
    # the exact admittance of the line and the accumulator's compliance
    circuit = model.circuit
    acc_c = next(v for v in model.states.values()).gases[0]
    c_acc = acc_c.volume / (acc_c.gamma * next(v for v in model.states.values()).pressure)
    area = circuit.components["strut_FL"].area
    line = Line.from_pipe(circuit.components["line"], circuit.network.fluid)
    veh = circuit.vehicle
    s = 2j * np.pi * f
    y = admittance(line_matrix(line, s))
    # nets S (strut) and T (accumulator): outflow into the line plus compliance
    y_nodes = y.copy()
    y_nodes[:, 1, 1] += s * c_acc
    # the strut pushes A X' into net S: its pressure is A s X (Y^-1)_SS, its force A p_S
    k_hyd = area ** 2 * s * np.linalg.inv(y_nodes)[:, 0, 0]   # N/m
    m_u, k_t = veh.unsprung_mass_front, veh.tyre_rate
    k_s = 40e3 + 2500 * s + k_hyd
    x = k_t / (m_u * s ** 2 + k_s + k_t)   # wheel height per road height
    tyre = k_t * (1 - x)  # tyre load change per road height (N/m)
    assert np.max(np.abs(h / tyre - 1)) < 1e-8


def test_segments_converge_to_the_distributed_response_at_second_order():
    """Segments with N = 1, 2, 4, ... 64 approach the exact response up to 50 Hz, the error
    falling by about 4 for each doubling (the pi-section's N^-2) until it is below 1e-4."""
    f = np.linspace(1.0, 50.0, 50)
    exact = frequency_response(couple(one_line(fmax=400.0), "fixed-body"), f, ["road_FL"],
                               ["tyre_load_FL"]).H[:, 0, 0]
    errors = []
    for n in (1, 2, 4, 8, 16, 32, 64):
        system = couple(one_line("segments", fmax=400.0, extra=f"segments = {n}"), "fixed-body")
        h = frequency_response(system, f, ["road_FL"], ["tyre_load_FL"]).H[:, 0, 0]
        errors.append(np.max(np.abs(h - exact)) / np.max(np.abs(exact)))
    errors = np.array(errors)
    ratios = errors[1:] / errors[:-1]
    assert errors[0] > 0.05          # one segment is far off: 10 m of line at 50 Hz
    assert errors[-1] < 1e-3, errors
    steady = ratios[2:][errors[3:] > 1e-4]
    assert np.all((steady > 0.2) & (steady < 0.3)), (errors, ratios)


@pytest.mark.parametrize("name", SHIPPED)
def test_pipe_models_agree_below_one_hertz_for_every_shipped_circuit(name):
    """Every shipped circuit with each pipe model: the same mode stiffness as its file (1e-12)
    and the same quasi-static compliance of the coupled model (1e-6 at 1e-3 Hz)."""
    circuit = load_circuit(CIRCUITS / f"{name}.toml")
    base = SuspensionModel(circuit)
    from hydronet.statics.stiffness import mode_stiffness
    reference = mode_stiffness(base).stiffness
    f = np.array([1e-3])
    inputs = ["roll_moment", "pitch_moment", "bounce", "warp"]
    outputs = ["heave", "roll", "pitch", "deflection_FL", "deflection_RR"]
    h0 = frequency_response(couple(base), f, inputs, outputs).H
    for model in MODELS:
        m = SuspensionModel(with_pipe_model(circuit, model))
        for mode, value in mode_stiffness(m).stiffness.items():
            assert value == pytest.approx(reference[mode], rel=1e-12, abs=1e-9)
        h = frequency_response(couple(m), f, inputs, outputs).H
        assert np.max(np.abs(h - h0)) <= 1e-6 * np.max(np.abs(h0)), model


def test_the_shipped_lines_change_the_roll_response_above_a_few_hertz():
    """RHIS with its lines: the three models agree below 0.1 Hz (1e-4) and the lumped one
    departs from the exact response near the roll resonance (more than 0.5 %)."""
    circuit = load_circuit(CIRCUITS / "rhis-lines.toml")
    f = np.array([0.05, 0.1, 1.5, 2.0, 3.0])
    h = {m: frequency_response(couple(SuspensionModel(with_pipe_model(circuit, m))), f,
                               ["roll_moment"], ["roll"]).H[:, 0, 0] for m in MODELS}
    for m in MODELS:
        assert np.max(np.abs(h[m][:2] / h["distributed"][:2] - 1)) < 1e-4
    assert np.max(np.abs(h["lumped"] / h["distributed"] - 1)) > 5e-3
    assert np.max(np.abs(h["segments"] / h["distributed"] - 1)) < 1e-3


# --- the time domain ----------------------------------------------------------------------

@pytest.mark.parametrize("model", MODELS)
def test_time_domain_network_balances_energy(model):
    """At random states of RHIS with its lines: the rate of stored energy (oil and gas,
    flows, series compliances) equals the chambers' power less the branches' dissipation
    (1e-9 of the chambers' power)."""
    circuit = with_pipe_model(load_circuit(CIRCUITS / "rhis-lines.toml"), model)
    net = NonlinearNetwork(SuspensionModel(circuit))
    rng = np.random.default_rng(27)
    nc, npipe = len(net.compliant), len(net.pipes)
    for _ in range(5):
        state = net.initial_state()
        state[:nc] *= 1 + 0.05 * rng.standard_normal(nc)
        state[nc:] = 1e-5 * rng.standard_normal(state.size - nc)
        state[nc + npipe + 1::2] = 1e4 * rng.standard_normal(len(net.modes))
        xdot = 0.2 * rng.standard_normal(4)
        rates, force, p = net.rates(state, xdot)
        dp = p - net.p_static
        stored = sum(dp[i] * net.compliance(i, p[i], 0.0) * rates[k]
                     for k, i in enumerate(net.compliant))
        dissipated = 0.0
        for j, (_, _, _, r, inert) in enumerate(net.pipes):
            q = state[nc + j]
            stored += inert * q * rates[nc + j]
            dissipated += r * q ** 2
        for m, (_, _, _, _, r, inert, c) in enumerate(net.modes):
            k = nc + npipe + 2 * m
            q, pc = state[k], state[k + 1]
            stored += inert * q * rates[k] + c * pc * rates[k + 1]
            dissipated += r * q ** 2
        power = force @ xdot   # hydraulic force (from static) times strut rate
        assert stored == pytest.approx(power - dissipated, abs=1e-9 * abs(power))


def test_time_domain_states_follow_the_model():
    circuit = load_circuit(CIRCUITS / "rhis-lines.toml")
    sizes = {m: NonlinearNetwork(SuspensionModel(with_pipe_model(circuit, m))).size
             for m in MODELS}
    assert sizes["lumped"] == 10 + 8            # 10 nets with oil, 8 pipe flows
    assert sizes["distributed"] > sizes["lumped"]
    wide = with_parameters(circuit, {f"{c.name}.max_frequency": 400.0
                                     for c in circuit.components.values() if c.type_name == "pipe"})
    net = NonlinearNetwork(SuspensionModel(wide))
    assert {m[3] for m in net.modes} == {-1, 1}   # odd and even modes
    # the tolerances' scales follow the state layout: each mode's second state is a pressure
    kinds = net.pressure_states()
    assert kinds.sum() == len(net.compliant) + len(net.modes) and kinds.size == net.size
    assert np.all(kinds[len(net.compliant) + len(net.pipes) + 1::2])


def test_fishhook_with_distributed_lines_is_within_one_percent_of_fine_segments():
    """The modal time-domain model against segments with N = 4 per pipe (each with the
    laminar profile; N = 8 in benchmarks/bench_lines.py): roll, yaw rate and lateral
    acceleration within 1 % of their peaks (measured: 0.001 %)."""
    from hydronet.timedomain.kernel import numba_available
    from hydronet.timedomain.simulate import fishhook, simulate
    if not numba_available():
        pytest.skip("the compiled engine (fast extra) keeps this run short")
    circuit = load_circuit(CIRCUITS / "rhis-lines.toml")
    fine = with_pipe_model(circuit, "segments")
    fine = with_parameters(fine, {f"{c.name}.segments": 4.0 for c in fine.components.values()
                                  if c.type_name == "pipe"})
    runs = [simulate(SuspensionModel(c), fishhook(), duration=6.0, dt=0.01, engine="numba")
            for c in (circuit, fine)]
    assert all(r.status == "ok" for r in runs)
    for key in ("phi", "r", "lateral_acc"):
        a, b = runs[0].channel(key), runs[1].channel(key)
        assert np.max(np.abs(a - b)) < 0.01 * np.max(np.abs(b)), key


# --- advice, input checks, command line ------------------------------------------------

def test_lumped_limit_is_where_the_error_reaches_five_percent():
    p = pipe("lumped")
    f5 = lumped_limit_frequency(p, OIL)
    lumped = realise(p, OIL)
    s = 2j * np.pi * np.array([0.98 * f5, f5, 1.02 * f5])
    err = relative(lumped.end_admittance(s), admittance(line_matrix(lumped.line, s)))
    assert err[0] < 0.05 < err[2]
    assert err[1] == pytest.approx(0.05, rel=1e-4)
    # the velocity profile's error does not depend on length; a thicker line reaches it sooner
    assert lumped_limit_frequency(pipe("lumped", length=0.5), OIL) == pytest.approx(f5, rel=1e-3)
    assert lumped_limit_frequency(pipe("lumped", diameter=0.016), OIL) < f5


def test_check_warns_of_a_lumped_pipe_beyond_its_limit(capsys):
    assert main(["check", "rhis-lines", "--pipes", "lumped"]) == 0
    err = capsys.readouterr().err
    warned = [line for line in err.splitlines() if "the lumped model is more than 5 % off" in line]
    assert len(warned) == 8 and all('set model = "distributed"' in w for w in warned)
    assert "pipe line_A_FL" in err and "pipe line_B_RL" in err
    assert main(["check", "rhis-lines"]) == 0
    assert "5 % off" not in capsys.readouterr().err
    advice = pipe_advice(load_circuit(CIRCUITS / "rhis-lines.toml"))
    assert len(advice) == 8 and not any(a.warns for a in advice)


@pytest.mark.parametrize("args, message", [
    (["--pipes", "waves"], "invalid choice: 'waves'"),
    (["--pipes", "segments", "--set", "line_A_FL.segments=0"], "line_A_FL.segments: 0"),
    (["--set", "line_A_FL.segments=4"], "segments is the number of lumped segments"),
    (["--set", "line_A_FL.wall_thickness=0"], "line_A_FL.wall_thickness: 0"),
])
def test_bad_pipe_flags_are_one_line_errors(args, message, capsys):
    assert main(["check", "rhis-lines", *args]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_a_wave_speed_above_the_oil_s_is_refused_after_a_set(tmp_path):
    text = ONE_LINE.format(model="distributed", length=2.0, fmax=50.0, extra="wave_speed = 1200")
    circuit = parse_circuit(text)
    with pytest.raises(CircuitFileError, match="wave_speed 1200 m/s is above the oil's own"):
        with_parameters(circuit, {"fluid.bulk_modulus": 1.0e9})
    with pytest.raises(CircuitFileError, match="unknown pipe model"):
        with_pipe_model(circuit, "waves")


def test_the_example_draws_the_three_models(tmp_path):
    """examples/pipe_models.py (the picture of docs/physics.md) runs and says what it shows:
    lumped pipes percent-level off at the roll resonance, the other two far closer."""
    import subprocess
    import sys

    from .conftest import ROOT
    run = subprocess.run([sys.executable, "pipe_models.py", "--quick", "--out", str(tmp_path)],
                         cwd=ROOT / "examples", capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "pipe-models.png").stat().st_size > 10_000
    figures = {line.split(":")[0]: float(line.split("difference from the exact response ")[1]
                                         .split(" %")[0])
               for line in run.stdout.splitlines() if "largest difference" in line}
    assert figures["lumped"] > 1.0
    assert figures["segments"] < 0.1 and figures["distributed, time-domain modes"] < 0.1


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(max_examples=20, deadline=None)
@given(length=st.floats(0.05, 20.0), diameter=st.floats(0.003, 0.03),
       viscosity=st.floats(1e-3, 0.2), wall=st.sampled_from(["rigid", "steel", "hose", "wave"]),
       model=st.sampled_from(MODELS), fmax=st.floats(5.0, 500.0))
def test_any_pipe_in_any_model_is_passive_and_holds_its_oil(length, diameter, viscosity, wall,
                                                           model, fmax):
    """Property: for random lines, oils, walls and frequencies of interest, every model's
    admittance is symmetric with a positive semi-definite real part, holds the line's
    compliance at low frequency (1e-9) and agrees with the exact line below a tenth of the
    lumped model's 5 % frequency (1 %)."""
    walls = {"rigid": {}, "steel": {"wall_thickness": 0.001, "wall_modulus": 2.1e11},
             "hose": {"expansion": 2e-9}, "wave": {"wave_speed": 900.0}}
    fluid = Fluid(density=870.0, bulk_modulus=1.5e9, viscosity=viscosity)
    p = Pipe("line", {"length": length, "diameter": diameter, "model": model,
                      "max_frequency": fmax, **walls[wall]})
    assert p.check() == [] and p.fluid_problems(fluid) == []
    try:
        parts = realise(p, fluid)
    except HydronetError as exc:   # a long line at a high frequency: too many branches
        assert "branches, more than 2,000" in str(exc)
        return
    s = 2j * np.pi * np.geomspace(1e-3, 10 * fmax, 40)
    y = parts.end_admittance(s)
    scale = np.max(np.abs(y), axis=(-1, -2))
    assert np.all(np.abs(y - np.swapaxes(y, -1, -2)).max(axis=(-1, -2)) <= 1e-9 * scale)
    real = np.linalg.eigvalsh((y + np.conj(np.swapaxes(y, -1, -2))).real / 2)
    assert np.all(real >= -1e-9 * scale[:, None])
    s0 = np.array([2j * np.pi * 1e-7])
    held = (parts.end_admittance(s0).sum(axis=(-1, -2)) / s0).real[0]
    assert held == pytest.approx(p.compliance(fluid), rel=1e-6)
    low = lumped_limit_frequency(p, fluid) / 10
    grid = 2j * np.pi * np.geomspace(low / 1e3, low, 10)
    exact = admittance(line_matrix(parts.line, grid))
    assert np.max(relative(parts.end_admittance(grid), exact)) < 0.01


def test_the_report_lists_every_pipe_with_its_verdict(tmp_path):
    from hydronet.pictures.report import _pipes
    circuit = load_circuit(CIRCUITS / "rhis-lines.toml")
    lumped = "\n".join(_pipes([SuspensionModel(with_pipe_model(circuit, "lumped"))]))
    assert lumped.count("lumped beyond its 5 % frequency: use distributed") == 8
    assert lumped.count("class='bad'") == 8 and "line_B_RL" in lumped
    exact = "\n".join(_pipes([SuspensionModel(circuit)]))
    assert exact.count("accurate to max_frequency") == 8 and "class='bad'" not in exact
    assert _pipes([SuspensionModel(load_circuit(CIRCUITS / "rhis.toml"))]) == []


def test_the_fmu_of_realised_pipes_keeps_only_the_parameters_that_act(tmp_path, capsys):
    """With distributed pipes the pipes' and the oil's values are numbers in the C (their
    branches follow by Bessel series and modal sums): they are not parameters of the FMU,
    while the accumulators' and cylinders' are; with lumped pipes they all are."""
    from hydronet.export.cmodel import network_source
    circuit = load_circuit(CIRCUITS / "rhis-lines.toml")
    params = {}
    for pipes in ("lumped", "distributed"):
        source = network_source(SuspensionModel(with_pipe_model(circuit, pipes)))
        params[pipes] = {v.name for v in source.variables if v.kind == "parameter"}
    frozen = {"line_A_FL.length", "line_A_FL.diameter", "fluid.bulk_modulus", "fluid.density",
              "fluid.viscosity"}
    assert frozen <= params["lumped"] and not frozen & params["distributed"]
    assert {"acc_A.volume", "acc_A.precharge", "cyl_FL.bore"} <= params["distributed"]
    assert main(["export", "rhis-lines", "--fmu", str(tmp_path / "x.fmu")]) == 0
    out = capsys.readouterr().out
    assert "90 states" in out and (tmp_path / "x.fmu").exists()


@pytest.mark.parametrize("args, message", [
    (["sensitivity", "rhis-lines"], "takes one design of real values"),
    (["modal", "rhis-lines", "--pipes", "segments", "--set", "line_A_FL.segments=4096"],
     "branches, more than 2,000"),
    (["check", "rhis-lines", "--set", "line_A_FL.max_frequency=1e6"], "physical range"),
])
def test_what_a_pipe_model_cannot_do_is_refused_in_one_line(args, message, tmp_path, capsys):
    assert main([a.replace("{tmp}", str(tmp_path)) for a in args]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert not list(tmp_path.iterdir())


def test_a_batch_of_a_distributed_pipe_is_refused_naming_it():
    circuit = load_circuit(CIRCUITS / "rhis-lines.toml")
    with pytest.raises(CircuitFileError, match="a distributed pipe takes one design"):
        with_parameters(circuit, {"line_A_FL.length": np.array([1.0, 2.0])})
    seg = with_pipe_model(circuit, "segments")
    with pytest.raises(CircuitFileError, match="segments sets how the pipe is modelled"):
        with_parameters(seg, {"line_A_FL.segments": np.array([2.0, 5.0])})
    # the rest of the circuit may still be a batch: the lines' correction broadcasts
    batch = with_parameters(circuit, {"acc_A.volume": np.array([2.5e-4, 3.2e-4])})
    h = frequency_response(couple(SuspensionModel(batch)), np.array([1.0, 20.0]),
                           ["roll_moment"], ["roll"]).H
    one = frequency_response(couple(SuspensionModel(with_parameters(
        circuit, {"acc_A.volume": 2.5e-4}))), np.array([1.0, 20.0]), ["roll_moment"],
        ["roll"]).H
    assert np.allclose(h[0], one, rtol=1e-10)


def test_extreme_lines_are_finite_without_warnings():
    """The slowest wave speed and the highest frequency of interest the ranges allow: no
    overflow (the admittance uses e^-G), a model within its branch limit or refused."""
    import warnings
    oil = (OIL.bulk_modulus / OIL.density) ** 0.5
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for values in ({"wave_speed": 10.0, "max_frequency": 50.0},
                       {"wave_speed": oil, "max_frequency": 50.0},
                       {"length": 0.05, "max_frequency": 1e4}):
            p = pipe("distributed", **values)
            assert p.fluid_problems(OIL) == []
            parts = realise(p, OIL)
            y = parts.end_admittance(2j * np.pi * np.geomspace(0.01, 1e4, 30))
            assert np.all(np.isfinite(y))
            assert np.all(np.isfinite(lumped_limit_frequency(p, OIL)))


def test_frf_names_the_pipe_models_it_used(capsys):
    assert main(["frf", "rhis-lines", "--pipes", "segments", "--input", "roll_moment",
                 "--output", "roll"]) == 0
    out = capsys.readouterr().out
    assert "pipes of RHIS-lines: 8 segments" in out and "exact here" not in out
    assert main(["frf", "rhis-lines", "--input", "roll_moment", "--output", "roll"]) == 0
    assert "8 distributed; distributed ones exact here" in capsys.readouterr().out


def test_sweep_takes_the_pipes_model(tmp_path, capsys):
    """``sweep --pipes`` models every pipe so in every worker: its designs equal the one-design
    evaluation of the same model, and a pipe's own values sweep once it is lumped."""
    from hydronet.design.quantities import evaluate_designs
    from hydronet.design.sweep import run_sweep
    path = CIRCUITS / "rhis-lines.toml"
    circuit = load_circuit(path)
    volumes = [2e-4, 4e-4]
    metrics = ["heave_frf_peak", "roll_frequency"]
    got = {}
    for pipes in ("lumped", "distributed"):
        result = run_sweep(path, {"acc_A.volume": volumes}, metrics, pipes=pipes, chunk=1)
        got[pipes] = result.values
        for k, v in enumerate(volumes):
            one = SuspensionModel(with_parameters(with_pipe_model(circuit, pipes),
                                                  {"acc_A.volume": v}))
            want = evaluate_designs(one, metrics)
            for m in metrics:
                assert got[pipes][m][k] == pytest.approx(float(np.ravel(want[m])[0]),
                                                         rel=1e-9), (pipes, m)
    # the model is applied, not ignored: the lumped lines' heave peak differs
    assert not np.allclose(got["lumped"]["heave_frf_peak"], got["distributed"]["heave_frf_peak"],
                           rtol=1e-4)
    args = ["sweep", "rhis-lines", "--param", "line_A_FL.length=2:3:2", "--metric",
            "roll_frequency"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "line_A_FL" in err and "--pipes lumped" in err and "Traceback" not in err
    assert main(args + ["--pipes", "lumped", "--json"]) == 0
    assert '"designs": 2' in capsys.readouterr().out
