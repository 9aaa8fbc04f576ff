"""Calibration (``hydronet calibrate``): measurement files, exact Jacobians against central
differences, known-truth fits with their standard errors against a Monte-Carlo repeat,
identifiability, the fitted circuit file and the command's contract."""
from __future__ import annotations

import json
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hydronet.calibration.data import read_measurement
from hydronet.calibration.fit import calibrate, residuals
from hydronet.calibration.predict import predict, quasi_static_pressure
from hydronet.calibration.synthetic import frf_rig, measure, save, static_rig
from hydronet.circuit.library import resolve
from hydronet.circuit.loader import load_circuit
from hydronet.circuit.parameters import with_parameters
from hydronet.cli import main
from hydronet.errors import CircuitFileError
from hydronet.statics.model import SuspensionModel
from hydronet.statics.sensitivity import parameter_names, parameter_value

from .conftest import CIRCUITS, DATA

CAL = DATA / "calibration"
FORCES = ["FL.force", "FR.force", "RL.force", "RR.force"]
TRUTH = {"acc_A.volume": 2.4e-4, "acc_A.gamma": 1.3, "acc_B.volume": 4.0e-4,
         "damper_all.coefficient": 3000.0}
"""The RHIS parameters the known-truth tests recover (SI)."""
START = {"acc_A.volume": 3.36e-4, "acc_A.gamma": 1.62, "acc_B.volume": 2.4e-4,
         "damper_all.coefficient": 1800.0}
"""Starting values 25-50 % away from the truth (gamma by its range)."""
JACOBIAN_TOL = 1e-5
"""The exact Jacobian against a central difference (relative, per parameter)."""


def load(name: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_circuit(resolve(name))


@pytest.fixture(scope="module")
def rhis():
    return load("rhis")


def rhis_data(seed: int = 1, noise: float = 0.02):
    """Static roll and bounce rigs and a roll frequency response of RHIS at :data:`TRUTH`."""
    truth = SuspensionModel(with_parameters(load("rhis"), TRUTH))
    roll = static_rig(FORCES + ["A.pressure", "B.pressure"], 0.02, 21, name="roll")
    bounce = static_rig(FORCES, 0.02, 21, (1, 1, 1, 1), name="bounce")
    frf = frf_rig("roll", "roll_moment", "rad/N m", "7dof", np.geomspace(0.3, 30, 30))
    return [measure(truth, m, noise, np.radians(1.0) if m.rig == "frf" else None,
                    seed=seed + k) for k, m in enumerate((roll, bounce, frf))]


def rig_record(mode: str = "roll", duration: float = 0.4, dt: float = 0.005):
    from hydronet.calibration.data import Measurement
    from hydronet.timedomain.rig import strut_motion
    t = np.arange(0.0, duration + 1e-12, dt)
    motion = strut_motion(mode, 0.02, 2.0)
    return Measurement("rig.csv", "rig", "time", {"time": t,
                                                  "displacement": motion.displacement(t),
                                                  "velocity": motion.velocity(t)}, {}, {})


def richardson(f, circuit, name: str, rel: float = 1e-3):
    """Central difference of ``f(circuit)`` in ``name`` with one Richardson step."""
    v = parameter_value(circuit, name)

    def central(h):
        up = f(with_parameters(circuit, {name: v + h}))
        down = f(with_parameters(circuit, {name: v - h}))
        return {k: (up[k] - down[k]) / (2 * h) for k in up}

    coarse, fine = central(rel * abs(v)), central(0.5 * rel * abs(v))
    return {k: (4 * fine[k] - coarse[k]) / 3 for k in fine}


def assert_jacobian(circuit, meas, names):
    """Each parameter's column within :data:`JACOBIAN_TOL` of its largest entry; a channel
    that a parameter hardly moves (normalised sensitivity ``d ln q / d ln p`` below 1e-4) is
    compared against that floor instead, where the difference quotient is all rounding."""
    model = SuspensionModel(circuit)
    exact = predict(model, meas, names)
    refused = []
    for k, name in enumerate(names):
        try:
            fd = richardson(lambda c: predict(SuspensionModel(c), meas, [], False).values,
                            circuit, name)
        except CircuitFileError:  # no valid circuit beside this one (one strut's bore of a
            refused.append(name)  # pair that shares a pressure): no difference quotient
            continue
        p = abs(parameter_value(circuit, name))
        for ch in exact.values:
            floor = 1e-4 * np.max(np.abs(exact.values[ch])) / p
            scale = max(np.max(np.abs(fd[ch])), np.max(np.abs(exact.derivatives[ch][k])),
                        floor)
            err = np.max(np.abs(fd[ch] - exact.derivatives[ch][k])) / scale
            assert err < JACOBIAN_TOL, (name, ch, err)
    assert len(refused) <= len(names) // 3, refused


# ---------------------------------------------------------------- measurement files

def test_a_saved_measurement_reads_back_in_si_units(tmp_path):
    meas = rhis_data()[0]
    save(meas, tmp_path / "roll.csv")
    back = read_measurement(tmp_path / "roll.csv")
    assert back.rig == "static" and back.name == "roll"
    assert np.allclose(back.inputs["displacement"], meas.inputs["displacement"], rtol=1e-10,
                       atol=1e-15)
    for ch, data in meas.channels.items():
        assert np.allclose(back.channels[ch], data, rtol=1e-10)
        assert back.noise[ch] == pytest.approx(meas.noise[ch], rel=1e-5)


def test_units_convert_to_si(tmp_path):
    path = tmp_path / "kn.csv"
    path.write_text("# rig: static\n# noise: FL.force=0.02 kN; A.pressure=0.1 bar\n"
                    "FL.displacement [cm],FR.displacement [m],RL.displacement [mm],"
                    "RR.displacement [mm],FL.force [kN],A.pressure [MPa]\n"
                    "1,0,0,0,1.5,2\n2,0,0,0,3,2.1\n3,0,0,0,4.5,2.2\n")
    m = read_measurement(path)
    assert np.allclose(m.inputs["displacement"][:, 0], [0.01, 0.02, 0.03])
    assert np.allclose(m.channels["FL.force"], [1500, 3000, 4500])
    assert np.allclose(m.channels["A.pressure"], [2e6, 2.1e6, 2.2e6])
    assert m.noise == {"FL.force": pytest.approx(20.0), "A.pressure": pytest.approx(1e4)}


def test_relative_noise_is_a_share_of_each_channels_rms(tmp_path):
    path = tmp_path / "rel.csv"
    path.write_text("# rig: static\n# noise: 2 %\nFL.displacement [m],FR.displacement [m],"
                    "RL.displacement [m],RR.displacement [m],FL.force [N]\n"
                    "0,0,0,0,-100\n0.01,0,0,0,0\n0.02,0,0,0,100\n")
    m = read_measurement(path)
    assert m.noise["FL.force"] == pytest.approx(0.02 * np.sqrt(2 / 3) * 100)


BAD_FILES = {
    "bad_missing_column.csv": "missing column 'RR.displacement",
    "bad_unit.csv": "unit [psi] is not a force",
    "bad_nan_row.csv": "bad_nan_row.csv:8: FL.force: nan is not a finite number",
    "bad_time_order.csv": "time must increase from row to row",
    "bad_no_rig.csv": "say which rig produced the data",
    "bad_no_noise.csv": "state the measurement noise",
    "bad_unknown_net.csv": "has no net C",
    "bad_unknown_output.csv": "has no such output",
    "bad_frf_unit.csv": "is not the unit of roll per roll_moment",
}


@pytest.mark.parametrize("name, expected", BAD_FILES.items(), ids=list(BAD_FILES))
def test_a_bad_measurement_file_is_one_line_naming_file_and_fix(name, expected, capsys):
    status = main(["calibrate", "rhis", "--data", str(CAL / name), "--fit", "acc_A.volume"])
    err = capsys.readouterr().err
    assert status == 2 and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1 and name in err and expected in err, err


def test_a_rig_the_circuit_cannot_run_is_refused_naming_the_file(tmp_path, capsys):
    text = (CAL / "rhis_roll_static.csv").read_text().replace("A.pressure", "Z.pressure")
    (tmp_path / "z.csv").write_text(text)
    status = main(["calibrate", "arb", "--data", str(tmp_path / "z.csv"), "--fit",
                   "spring_F.rate"])
    err = capsys.readouterr().err
    assert status == 2 and "z.csv" in err and "no net Z" in err


MUTATIONS = st.lists(st.tuples(st.integers(0, 40), st.sampled_from(
    ["", "nan", "1e400", "-1", "x", ",", "# rig: frf", "# noise: -2 %", "# body: 3dof",
     "time [s]", "FL.force [N],FL.force [N]", "\x00", "0,0"])), max_size=4)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(MUTATIONS)
def test_mutated_measurement_files_are_read_or_refused_cleanly(mutations):
    import tempfile
    lines = (CAL / "rhis_roll_static.csv").read_text().splitlines()
    for where, text in mutations:
        k = where % len(lines)
        lines[k] = text if k % 2 else lines[k] + text
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "m.csv"
        path.write_text("\n".join(lines) + "\n")
        try:
            meas = read_measurement(path)
        except CircuitFileError as exc:
            assert str(path) in str(exc) and "\n" not in str(exc).strip()
            return
        for data in meas.channels.values():
            assert np.all(np.isfinite(data))
        assert all(np.isfinite(v) and v > 0 for v in meas.noise.values())


# ---------------------------------------------------------------- exact Jacobians

# vehicle fields that move the static state; ZWHPIS's struts carry the load at one pressure
# per axle, so a relative change of 1e-3 in its mass leaves a load unbalanced (the loader
# refuses it) and no central difference exists there
VEHICLE = {"rhis": ["vehicle.sprung_mass", "vehicle.track_front"],
           "rpitis-half": ["vehicle.sprung_mass", "vehicle.cg_to_front_axle"],
           "zwhpis": ["vehicle.roll_inertia", "vehicle.tyre_rate"]}


@pytest.mark.parametrize("circuit", ["rhis", "zwhpis", "rpitis-half"])
def test_static_jacobian_equals_central_differences(circuit):
    c = load(circuit)
    nets = list(c.network.nets)
    meas = static_rig(FORCES + [f"{nets[0]}.pressure", f"{nets[-1]}.pressure"], 0.015, 9,
                      (1.0, -0.7, 0.4, 0.2))
    names = [n for n in parameter_names(c) if not n.startswith("vehicle.")] + VEHICLE[circuit]
    assert_jacobian(c, meas, names)


@pytest.mark.parametrize("circuit, body, output, input, unit", [
    ("rhis", "7dof", "roll", "roll_moment", "rad/N m"),
    ("zwhpis", "7dof", "pitch", "pitch_moment", "rad/N m"),
    ("rpitis-half", "fixed-body", "tyre_load_FL", "road_FL", "N/m"),
])
def test_frf_jacobian_equals_central_differences(circuit, body, output, input, unit):
    c = load(circuit)
    meas = frf_rig(output, input, unit, body, np.geomspace(0.3, 25, 12))
    names = [n for n in parameter_names(c) if not n.startswith("vehicle.")] + \
        VEHICLE[circuit] + ["vehicle.roll_inertia", "vehicle.pitch_inertia"]
    assert_jacobian(c, meas, names)


@pytest.mark.parametrize("circuit, body, output, input, units, amplitude", [
    ("rhis", "7dof", "roll", "roll_moment", ("rad", "N m"), 1000.0),
    ("zwhpis", "fixed-body", "deflection_FL", "road_FL", ("m", "m"), 0.01),
])
def test_step_response_and_its_jacobian(circuit, body, output, input, units, amplitude):
    """The step rig equals ``hydronet step`` (the same exact discretisation) and its
    Jacobian (the augmented matrix exponential) equals central differences."""
    from hydronet.calibration.synthetic import step_rig
    from hydronet.linear.coupler import couple
    from hydronet.linear.response import step_response
    c = load(circuit)
    meas = step_rig(output, input, amplitude, *units, body, 2.0, 0.01)
    got = predict(SuspensionModel(c), meas, [], False).values["response"]
    ref = step_response(couple(SuspensionModel(c), body), input, amplitude, 2.0, 0.01,
                        [output]).output(output)
    assert np.max(np.abs(got - ref)) < 1e-12 * np.max(np.abs(ref))
    names = [n for n in parameter_names(c) if not n.startswith("vehicle.")] + \
        VEHICLE[circuit] + ["vehicle.roll_inertia"]
    assert_jacobian(c, meas, names)


@pytest.mark.parametrize("circuit, mode", [("rhis", "roll"), ("zwhpis", "bounce")])
def test_rig_record_jacobian_equals_central_differences_of_the_same_integration(circuit,
                                                                              mode):
    c = load(circuit)
    meas = rig_record(mode)
    meas.channels = {"FL.force": None, "RR.force": None,
                     f"{list(c.network.nets)[0]}.pressure": None}
    names = [n for n in parameter_names(c) if not n.startswith("vehicle.")] + VEHICLE[circuit]
    assert_jacobian(c, meas, names)


def test_rig_record_follows_the_reference_rig():
    """The calibration's fixed-step integration against hydronet's LSODA rig (rtol 1e-10)."""
    from hydronet.timedomain.rig import run_rig, strut_motion
    c = load("zwhpis")
    meas = rig_record("roll", 1.0)
    meas.channels = {"FL.force": None, "A.pressure": None}
    got = predict(SuspensionModel(c), meas, [], False).values
    ref = run_rig(SuspensionModel(c), strut_motion("roll", 0.02, 2.0), 1.0, 0.005)
    force = ref.force[:, 0]
    assert np.max(np.abs(got["FL.force"] - force)) < 1e-3 * np.max(np.abs(force))


def test_a_rig_record_with_distributed_pipes_follows_the_reference_rig():
    """Calibration's rig with rhis-lines' distributed pipes (modes with series pressures, each
    scaled as a pressure) against hydronet's LSODA rig, with a derivative by a non-pipe
    parameter as the complex step carries it. The motion starts with a jump in velocity,
    which rings the lines (130-530 Hz, damping ratio about 0.03); BDF2 at the record's 5 ms
    step damps that ringing (L-stable, docs/calibration.md), so the forces are compared once
    it has decayed, after 0.3 s (measured: 3e-4 of the largest force there, 1.4 % at 15 ms)."""
    from hydronet.calibration.rig import rig_prediction
    from hydronet.timedomain.rig import run_rig, strut_motion
    model = SuspensionModel(load_circuit(CIRCUITS / "rhis-lines.toml"))
    meas = rig_record("roll", 0.6)
    meas.channels = {"FL.force": None, "A.pressure": None}
    values, derivs = rig_prediction(model, meas, ["acc_A.volume"])
    ref = run_rig(model, strut_motion("roll", 0.02, 2.0), 0.6, 0.005, rtol=1e-9)
    force, late = ref.force[:, 0], ref.time > 0.3
    off = np.abs(values["FL.force"] - force)[late]
    assert np.max(off) < 1e-3 * np.max(np.abs(force))
    assert np.all(np.isfinite(derivs["FL.force"])) and np.abs(derivs["FL.force"]).max() > 0


def test_quasi_static_pressure_is_the_polytropic_law(rhis):
    """One accumulator, no oil compliance: ``p = p0 (V / (V - dV))^gamma`` exactly."""
    model = SuspensionModel(rhis)
    state = next(iter(model.states.values()))
    gas = state.gases[0]
    dv = np.linspace(-0.5, 0.5, 11)[None, :] * gas.volume
    p = quasi_static_pressure(state, dv)
    assert np.allclose(p, state.pressure * (gas.volume / (gas.volume - dv)) ** gas.gamma,
                       rtol=1e-12)


# ---------------------------------------------------------------- known truth

def test_known_truth_is_recovered_within_two_standard_errors(rhis):
    """With four parameters about one noise seed in five puts one of them beyond two
    standard errors (seed 1 does: acc_A.volume at 2.2); the Monte-Carlo test below checks
    that the spread is what the standard errors say."""
    fit = calibrate(with_parameters(rhis, START), rhis_data(seed=11), list(TRUTH),
                    {"acc_A.gamma": (1.0, 1.67)})
    assert fit.converged
    for i, name in enumerate(fit.names):
        assert fit.statistics.identifiable[i]
        assert abs(fit.value[name] - TRUTH[name]) < 2 * fit.statistics.standard_error[i], name
    assert 0.7 < fit.statistics.reduced_chi_square < 1.3
    for ds in fit.statistics.data_sets:
        assert 0.7 < ds["rms"] < 1.3


def test_standard_errors_agree_with_a_monte_carlo_repeat(rhis):
    """50 noisy data sets: the spread of the fitted values against the Jacobian's standard
    errors, within 30 %."""
    values, errors = [], []
    for seed in range(50):
        fit = calibrate(with_parameters(rhis, TRUTH), rhis_data(seed=100 + 3 * seed),
                        list(TRUTH), {"acc_A.gamma": (1.0, 1.67)})
        values.append([fit.value[n] for n in fit.names])
        errors.append(fit.statistics.standard_error)
    spread = np.std(values, axis=0, ddof=1)
    ratio = spread / np.mean(errors, axis=0)
    assert np.all(np.abs(ratio - 1) < 0.3), dict(zip(TRUTH, ratio))


def test_a_time_record_fit_recovers_the_truth(rhis):
    truth = SuspensionModel(with_parameters(rhis, TRUTH))
    meas = rig_record("roll", 1.5)
    meas.channels = {c: None for c in FORCES + ["A.pressure", "B.pressure"]}
    data = measure(truth, meas, 0.02, seed=7)
    names = ["acc_A.volume", "acc_B.volume", "damper_all.coefficient"]
    start = with_parameters(rhis, {**TRUTH, **{n: START[n] for n in names}})
    fit = calibrate(start, [data], names)
    for i, name in enumerate(names):
        assert abs(fit.value[name] - TRUTH[name]) < 2 * fit.statistics.standard_error[i]


def test_profile_likelihood_matches_the_wald_interval_of_a_near_linear_parameter(rhis):
    fit = calibrate(with_parameters(rhis, TRUTH), rhis_data(), ["damper_all.coefficient",
                                                                "acc_A.volume"],
                    profile=["damper_all.coefficient"])
    prof = fit.profiles["damper_all.coefficient"]
    lo, hi = fit.statistics.interval[0]
    assert not prof.lower_open and not prof.upper_open
    width = hi - lo
    assert abs(prof.lower - lo) < 0.05 * width and abs(prof.upper - hi) < 0.05 * width


def test_several_starts_find_the_same_fit(rhis):
    fit = calibrate(rhis, rhis_data(), ["acc_A.volume", "acc_B.volume"], starts=4)
    assert len(fit.starts) == 4
    best = [s for s in fit.starts if s["cost"] <= fit.cost * (1 + 1e-6)]
    assert len(best) >= 3


# ---------------------------------------------------------------- identifiability

def test_precharge_and_volume_seen_through_the_gas_law_are_unidentifiable(rhis):
    """Quasi-static data see an accumulator only through its gas volume at the working
    pressure, ``V_pre (p_pre / p0)^(1 / gamma)``: precharge and volume cannot be told
    apart, and the determined product is ``V p_pre^(1 / gamma)``."""
    data = rhis_data()[:2]
    fit = calibrate(rhis, data, ["acc_A.volume", "acc_A.precharge", "acc_B.volume"])
    ident = dict(zip(fit.names, fit.statistics.identifiable))
    assert not ident["acc_A.volume"] and not ident["acc_A.precharge"] and ident["acc_B.volume"]
    combo = fit.statistics.combinations[0]
    exponents = dict(zip(combo["names"], combo["exponents"]))
    gamma = parameter_value(rhis, "acc_A.gamma")
    assert exponents["acc_A.volume"] == pytest.approx(1.0)
    assert exponents["acc_A.precharge"] == pytest.approx(1 / gamma, rel=1e-3)
    assert np.isinf(fit.statistics.standard_error[fit.names.index("acc_A.volume")])
    text = fit.report()
    assert "UNIDENTIFIABLE" in text and "determine only acc_A.volume * acc_A.precharge^" in text


def series_valves(tmp_path) -> Path:
    """ZWHPIS with a second roll valve in series with roll_valve_A, through a net without
    compliance: the two are seen only through their total resistance."""
    text = (Path(resolve("zwhpis"))).read_text()
    text = text.replace('A_gas = ["roll_valve_A.b", "acc_A.port"]',
                        'A_mid = ["roll_valve_A.b", "roll_valve_A2.a"]\n'
                        'A_gas = ["roll_valve_A2.b", "acc_A.port"]')
    text = text.replace("[components.acc_A]", "[components.roll_valve_A2]\ntype = \"valve\"\n"
                        "resistance = 2e8\n\n[components.acc_A]")
    path = tmp_path / "series.toml"
    path.write_text(text)
    return path


def test_two_valves_in_series_are_reported_unidentifiable(tmp_path):
    c = load(str(series_valves(tmp_path)))
    truth = SuspensionModel(c)
    data = [measure(truth, frf_rig("roll", "roll_moment", "rad/N m", "7dof"), 0.02, seed=5)]
    fit = calibrate(with_parameters(c, {"roll_valve_A.resistance": 4e8}), data,
                    ["roll_valve_A.resistance", "roll_valve_A2.resistance"])
    assert fit.statistics.identifiable == [False, False]
    combo = fit.statistics.combinations[0]
    r1, r2 = fit.value["roll_valve_A.resistance"], fit.value["roll_valve_A2.resistance"]
    lead = max(r1, r2)
    # d ln(r1 + r2) = (r1 d ln r1 + r2 d ln r2) / (r1 + r2): the total is what is determined
    assert combo["exponents"] == pytest.approx([r1 / lead, r2 / lead], rel=1e-3)
    assert r1 + r2 == pytest.approx(5e8, rel=0.05)


# ---------------------------------------------------------------- the command

def test_the_command_writes_a_fitted_circuit_that_differs_only_in_the_fitted_values(
        tmp_path, capsys, rhis):
    out = tmp_path / "fitted.toml"
    status = main(["calibrate", "rhis", "--data", str(CAL / "rhis_roll_static.csv"),
                   "--data", str(CAL / "rhis_roll_frf.csv"), "--fit",
                   "acc_A.volume,acc_A.gamma,acc_B.volume,damper_all.coefficient",
                   "--bounds", "acc_A.gamma=1.0:1.67", "--out", str(out), "--plot",
                   str(tmp_path / "pics"), "--json"])
    assert status == 0
    result = json.loads(capsys.readouterr().out)
    fitted = load_circuit(out)
    values = {p["name"]: p["value"] for p in result["parameters"]}
    for name in parameter_names(rhis):
        expected = values.get(name, parameter_value(rhis, name))
        assert parameter_value(fitted, name) == expected, name
    assert sorted(p.name for p in (tmp_path / "pics").iterdir()) == \
        ["correlation.png", "rhis_roll_frf.png", "rhis_roll_static.png"]
    for p in result["parameters"]:
        assert abs(p["value"] - TRUTH[p["name"]]) < 2.5 * p["standard_error"]


def test_the_text_names_what_each_line_states(capsys):
    status = main(["calibrate", "rhis", "--data", str(CAL / "rhis_roll_static.csv"),
                   "--fit", "acc_A.volume", "--profile", "acc_A.volume"])
    out = capsys.readouterr().out
    assert status == 0
    for words in ("standard error", "95 %", "identifiable", "profile likelihood 95 % interval",
                  "RMS of residual / stated noise", "correlation matrix",
                  "singular values of the Jacobian per unit ln(parameter)", "m^3"):
        assert words in out, words


def test_a_report_includes_a_calibration(tmp_path, capsys):
    saved = tmp_path / "fit.json"
    assert main(["calibrate", "rhis", "--data", str(CAL / "rhis_roll_static.csv"),
                 "--fit", "acc_A.volume,acc_B.volume", "--json"]) == 0
    saved.write_text(capsys.readouterr().out)
    page = tmp_path / "r.html"
    assert main(["report", "rhis", "--html", str(page), "--no-time-domain",
                 "--calibration", str(saved)]) == 0
    html = page.read_text()
    assert "Calibration" in html and "acc_B.volume" in html and "data:image/png" in html


def test_residuals_at_the_truth_are_the_noise_drawn(rhis):
    """At the truth each residual is minus the standard normal draw that made the datum:
    with noise of 1e-9 any inconsistency between prediction and data above 1e-8 shows."""
    truth = SuspensionModel(with_parameters(rhis, TRUTH))
    data = rhis_data(noise=1e-9)
    got = residuals(truth, data, [], derivatives=False)
    assert np.max(np.abs(got.r)) < 6 and 0.8 < np.sqrt(np.mean(got.r ** 2)) < 1.2


def test_the_guides_commands_run_as_written(tmp_path, monkeypatch, capsys):
    """docs/calibration.md: its command lines run from a checkout, and the five-parameter
    fit puts the truth of examples/calibration.py inside every 95 % interval."""
    import re
    import shlex

    root = Path(__file__).resolve().parents[1]
    doc = (root / "docs" / "calibration.md").read_text()
    lines = [ln for body in re.findall(r"```\n(.*?)```", doc, flags=re.S)
             for ln in body.splitlines() if ln.startswith("hydronet ")]
    assert len(lines) == 2
    monkeypatch.chdir(tmp_path)
    (tmp_path / "out").mkdir()
    for name in ("circuits", "examples"):
        (tmp_path / name).symlink_to(root / name)
    truth = {"acc_A.volume": 2.4e-4, "acc_A.gamma": 1.1, "acc_B.volume": 4.6e-4,
             "acc_B.gamma": 1.2, "damper_all.coefficient": 3600.0}
    for line in lines:
        assert main(shlex.split(line)[1:] + ["--json"]) == 0, line
        result = json.loads(capsys.readouterr().out)
        for p in result["parameters"]:
            if p["identifiable"] and p["name"] in truth:
                lo, hi = p["interval_95"]
                assert lo <= truth[p["name"]] <= hi, p
    assert (tmp_path / "out" / "rhis-fitted.toml").exists()
    assert [p["identifiable"] for p in result["parameters"]] == [False, False]


JSON_MUTATIONS = st.lists(st.tuples(
    st.sampled_from([("parameters",), ("correlation",), ("series",), ("data_sets",),
                     ("unidentifiable",), ("circuit",), ("reduced_chi_square",),
                     ("parameters", 0, "value"), ("parameters", 0, "interval_95"),
                     ("parameters", 1, "identifiable"), ("correlation", 0),
                     ("series", 0, "x"), ("series", 0, "channels"), ("series", 1, "transfer"),
                     ("series", 0, "x", "values"), ("data_sets", 0, "rms"),
                     ("unidentifiable", 0, "exponents"), ("series", 0, "displacement")]),
    st.sampled_from([None, "x", -1, 1e309, [], {}, [1, 2], [{"name": 3}], True, [None]])),
    min_size=1, max_size=3)


@pytest.fixture(scope="module")
def saved_result():
    fit = calibrate(load("rhis"), [read_measurement(CAL / "rhis_roll_static.csv"),
                                   read_measurement(CAL / "rhis_roll_frf.csv")],
                    ["acc_A.volume", "acc_A.precharge"])
    return fit.to_dict()


@settings(max_examples=40, deadline=None, suppress_health_check=[
    HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(JSON_MUTATIONS)
def test_a_damaged_calibration_result_is_refused_cleanly(saved_result, mutations):
    """``report --calibration`` reads a result file: any damage is one error naming it."""
    import copy
    import tempfile

    from hydronet.calibration.statistics import read_result
    data = copy.deepcopy(saved_result)
    for where, value in mutations:
        target = data
        try:
            for key in where[:-1]:
                target = target[key]
            target[where[-1]] = value
        except (KeyError, IndexError, TypeError):  # an earlier mutation removed the place
            continue
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "fit.json"
        path.write_text(json.dumps(data).replace("Infinity", "1e999"))
        try:
            read_result(path)
        except CircuitFileError as exc:
            assert str(path) in str(exc)


def test_an_undamaged_result_reads_back_and_draws(saved_result, tmp_path):
    from hydronet.calibration.statistics import read_result
    from hydronet.pictures.calibration import calibration_figures
    path = tmp_path / "fit.json"
    path.write_text(json.dumps(saved_result))
    back = read_result(path)
    assert back["parameters"] == saved_result["parameters"]
    assert len(calibration_figures(back)) == 3


def test_a_valve_between_two_compliant_nets_carries_its_tangent(tmp_path):
    """ZWHPIS with an accumulator on net A too: roll_valve_A joins two compliant nets, its
    flow follows its law at the pressure difference (the time domain's ``between`` valves)."""
    text = Path(resolve("zwhpis")).read_text()
    text = text.replace('A = ["cyl_FL.top", "cyl_RL.top", "cyl_FR.bottom", "cyl_RR.bottom", '
                        '"roll_valve_A.a"]', 'A = ["cyl_FL.top", "cyl_RL.top", "cyl_FR.bottom", '
                        '"cyl_RR.bottom", "roll_valve_A.a", "acc_A2.port"]')
    text = text.replace("[components.acc_B]", "[components.acc_A2]\ntype = \"accumulator\"\n"
                        "volume = 1e-4\nprecharge = 1.0e6\nworking_pressure = 2.0e6\n"
                        "gamma = 1.3\n\n[components.acc_B]")
    path = tmp_path / "between.toml"
    path.write_text(text)
    c = load(str(path))
    from hydronet.timedomain.network import NonlinearNetwork
    assert [v.name for v, _, _ in NonlinearNetwork(SuspensionModel(c)).between] == \
        ["roll_valve_A"]
    meas = rig_record("roll")
    meas.channels = {"FL.force": None, "A.pressure": None}
    assert_jacobian(c, meas, ["roll_valve_A.resistance", "acc_A2.volume", "acc_A.volume"])


def record_text(rows: list[str]) -> str:
    head = ("# rig: time\n# noise: FL.force=10 N\ntime [s],FL.displacement [mm],"
            "FR.displacement [mm],RL.displacement [mm],RR.displacement [mm],FL.force [N]\n")
    return head + "\n".join(rows) + "\n"


@pytest.mark.parametrize("text, expected", [
    (record_text(["0,10,0,0,0,0", "0.01,11,0,0,0,5", "0.02,12,0,0,0,9"]),
     "starts 10 mm from the static position"),
    (record_text(["0,0,0,0,0,0", "0.01,1,0,0,0,5", "0.05,2,0,0,0,9", "0.06,1,0,0,0,3"]),
     "differ by more than a factor 2"),
    (record_text(["0,0,0,0,0,0", "1e-300,1,0,0,0,5", "0.01,2,0,0,0,9"]),
     "differ by more than a factor 2"),
    (record_text(["0,0,0,0,0,0", "1e300,1,0,0,0,5", "2e300,2,0,0,0,9"]),
     "give at most 3600 s"),
    ("# rig: static\n# noise: 2 %; FL.forc=5 %\nFL.displacement [m],FR.displacement [m],"
     "RL.displacement [m],RR.displacement [m],FL.force [N]\n0,0,0,0,1\n1,0,0,0,2\n2,0,0,0,4\n",
     "FL.forc: no such measured channel"),
    ("# rig: frf\n# output: roll\n# input: roll_moment\n# body: 7dof\n# noise: magnitude=2 %; "
     "phase=2 %\nfrequency [Hz],magnitude [rad/N m],phase [deg]\n1,1,0\n2,1,0\n3,1,0\n",
     "a phase noise is an angle"),
    ("# rig: frf\n# output: roll\n# input: roll_moment\n# noise: 2 %\nfrequency [Hz],"
     "magnitude [rad/N m],phase [deg],FL.force [N]\n1,1,0,1\n2,1,0,1\n3,1,0,1\n",
     "one transfer per file"),
    ("# rig: step\n# output: roll\n# input: roll_moment\n# noise: 2 %\ntime [s],"
     "response [deg]\n0,0\n0.1,1\n0.2,2\n", "says its step size with the input's unit"),
    ("# rig: step\n# output: roll\n# input: roll_moment\n# amplitude: 1000 N m\n# noise: "
     "response=1 N\ntime [s],response [deg]\n0,0\n0.1,1\n0.2,2\n",
     "give the response's noise in its own unit"),
], ids=["not at rest", "uneven steps", "tiny step", "too long", "noise of no channel",
        "phase in per cent", "frf with more columns", "step without amplitude",
        "step noise in another unit"])
def test_records_and_noise_that_cannot_be_used_are_refused(text, expected, tmp_path):
    path = tmp_path / "m.csv"
    path.write_text(text)
    with pytest.raises(CircuitFileError, match=expected):
        read_measurement(path)


def test_a_parameter_no_data_see_is_refused_before_fitting(capsys):
    status = main(["calibrate", "rhis", "--data", str(CAL / "rhis_roll_static.csv"),
                   "--fit", "acc_A.volume,damper_all.coefficient"])
    err = capsys.readouterr().err
    assert status == 2 and "--fit damper_all.coefficient: none of the data depend on it" in err


def test_statistics_keep_signs_and_zeros_and_find_spread_null_directions():
    from hydronet.calibration.statistics import statistics

    rng = np.random.default_rng(0)
    a = rng.standard_normal((200, 1))
    b = rng.standard_normal((200, 1))
    # p1 = 1 and p2 = -1 seen through p1 + 0.5 p2 and p1 - p2: correlated, signs matter
    jac = np.hstack([a + b, 0.5 * a - b]) * 10
    theta = np.array([1.0, -1.0])
    st_ = statistics(["p1", "p2"], theta, jac, np.zeros(200), [])
    cov = np.linalg.inv(jac.T @ jac)
    assert st_.correlation[0, 1] == pytest.approx(cov[0, 1] / np.sqrt(cov[0, 0] * cov[1, 1]),
                                                  rel=1e-6)
    assert st_.standard_error == pytest.approx(np.sqrt(np.diag(cov)), rel=1e-6)
    # a parameter fitted to zero is still judged on its own scale
    st0 = statistics(["p1", "p2"], np.array([0.0, 2.0]), jac, np.zeros(200), [],
                     fallback=np.array([1.0, 1.0]))
    assert all(st0.identifiable)
    # an exact null direction (1, -1, 0.2) leaves all three undetermined, even the one
    # with a small share of it
    null = np.array([1.0, -1.0, 0.2])
    basis = np.linalg.svd(null[None, :])[2][1:]  # the two directions orthogonal to it
    jac3 = rng.standard_normal((100, 2)) @ basis * 50
    st3 = statistics(["a", "b", "c"], np.ones(3), jac3, np.zeros(100), [])
    assert st3.identifiable == [False, False, False]
    assert np.all(np.isinf(st3.standard_error))


def test_a_pipe_carries_its_tangent_through_the_rig_record():
    """The pipe test circuit (a 2.55 m line to accumulator A, inertance and oil compliance;
    its tiny accumulator B empties beyond 0.2 s of this motion): pipe flows are states."""
    c = load(str(DATA / "pipe_pitch_142hz.toml"))
    meas = rig_record("pitch", 0.15, 0.002)
    meas.inputs["displacement"] *= 0.02
    meas.inputs["velocity"] *= 0.02
    meas.channels = {"FL.force": None, "A.pressure": None, "A_gas.pressure": None}
    names = [n for n in parameter_names(c) if n.startswith(("pipe_A.", "acc_", "cyl_FL."))]
    assert any(n.startswith("pipe_A.") for n in names)
    assert_jacobian(c, meas, names)


def test_a_step_response_in_the_wrong_unit_is_refused(tmp_path, capsys):
    path = tmp_path / "step.csv"
    path.write_text("# rig: step\n# output: roll\n# input: roll_moment\n# body: 7dof\n"
                    "# amplitude: 1 kN\n# noise: 2 %\ntime [s],response [deg]\n0,0\n0.1,0.2\n"
                    "0.2,0.5\n")
    assert main(["calibrate", "rhis", "--data", str(path), "--fit", "acc_A.volume"]) == 2
    assert "unit [kN] is not the unit of roll_moment, [N m]" in capsys.readouterr().err


@pytest.mark.parametrize("circuit", ["rhis", "zwhpis", "rpitis-half"])
def test_a_steady_road_test_is_the_linear_model_at_rest(circuit):
    """Steady roll and pitch: the 7dof model's response to the roll and pitch moments as the
    frequency goes to zero (1e-5 Hz here), ``H``, with the sprung weight's moment as the body
    rolls and pitches, ``E = diag(m_s g h_roll, m_s g h_cg)``: ``q = (I - H E)^-1 H f``
    (Woodbury); and its exact Jacobian."""
    from hydronet.calibration.synthetic import steady_rig
    from hydronet.linear.coupler import couple
    c = load(circuit)
    ay, ax = np.linspace(-6, 6, 7), np.linspace(-4, 3, 7)
    meas = steady_rig(ay, ax)
    got = predict(SuspensionModel(c), meas, [], False).values
    system = couple(SuspensionModel(c), "7dof")
    w = 2j * np.pi * 1e-5
    h = (system.C @ np.linalg.solve(w * np.eye(system.A.shape[0]) - system.A, system.B)
         + system.D).real
    rows = [system.outputs.index("roll"), system.outputs.index("pitch")]
    cols = [system.inputs.index("roll_moment"), system.inputs.index("pitch_moment")]
    gain = h[np.ix_(rows, cols)]
    v = c.vehicle
    e = np.diag([v.sprung_mass * v.gravity * v.roll_axis_arm,
                 v.sprung_mass * v.gravity * v.cg_height])
    moments = np.stack([v.sprung_mass * v.roll_axis_arm * ay, -v.sprung_mass * v.cg_height * ax])
    ref = np.linalg.solve(np.eye(2) - gain @ e, gain @ moments)
    for k, ch in enumerate(("roll", "pitch")):
        assert np.max(np.abs(got[ch] - ref[k])) < 1e-6 * np.max(np.abs(ref[k])), ch
    assert np.all(np.sign(got["pitch"][ax < 0]) > 0)  # braking: nose down, positive pitch
    names = [n for n in parameter_names(c) if not n.startswith("vehicle.")] + \
        VEHICLE[circuit] + ["vehicle.cg_to_roll_axis", "vehicle.cg_height", "vehicle.tyre_rate",
                            "vehicle.gravity"]
    assert_jacobian(c, meas, names)


def test_a_roll_gradient_sees_only_the_total_roll_stiffness(rhis):
    """Roll against lateral acceleration (linear) determines the roll stiffness, a symmetric
    function of the two roll circuits' gas volumes: they come out unidentifiable, their
    product determined."""
    from hydronet.calibration.synthetic import steady_rig
    truth = SuspensionModel(with_parameters(rhis, TRUTH))
    data = measure(truth, steady_rig(np.linspace(-7, 7, 15), channels=("roll",)), 0.02,
                   seed=4)
    fit = calibrate(rhis, [data], ["acc_A.volume", "acc_B.volume"])
    assert fit.statistics.identifiable == [False, False]
    assert fit.statistics.combinations[0]["exponents"] == pytest.approx([1.0, 1.0], rel=1e-2)


def test_a_road_test_needs_the_7dof_body(tmp_path):
    path = tmp_path / "road.csv"
    path.write_text("# rig: steady\n# body: fixed-body\n# noise: 2 %\n"
                    "lateral_acceleration [g],roll [deg]\n-0.5,-2\n0,0\n0.5,2\n")
    with pytest.raises(CircuitFileError, match="a road test's roll and pitch are the 7dof"):
        read_measurement(path)


@pytest.mark.parametrize("text, expected", [
    ("# rig: static\n# noise: 2 %\n# noise: 3 %\n", "given twice"),
    ("# rig: static\n# amplitude: 1 m\n# noise: 2 %\n", "a static measurement has no amplitude"),
    ("# rig: steady\n# output: roll\n# noise: 2 %\n", "a steady measurement has no output"),
], ids=["key twice", "amplitude on a static rig", "output on a road test"])
def test_header_keys_that_do_not_belong_are_refused(text, expected, tmp_path):
    path = tmp_path / "h.csv"
    path.write_text(text + "FL.displacement [m],FR.displacement [m],RL.displacement [m],"
                    "RR.displacement [m],FL.force [N]\n0,0,0,0,1\n1,0,0,0,2\n2,0,0,0,4\n")
    with pytest.raises(CircuitFileError, match=expected):
        read_measurement(path)


def test_an_output_of_the_other_body_model_says_so(tmp_path, capsys):
    path = tmp_path / "frf.csv"
    path.write_text((CAL / "rhis_roll_frf.csv").read_text().replace("# body: 7dof\n", ""))
    assert main(["calibrate", "rhis", "--data", str(path), "--fit", "acc_A.volume"]) == 2
    assert "give '# body: 7dof'" in capsys.readouterr().err


def test_a_mixed_road_test_draws_each_angle_against_its_own_acceleration(rhis):
    from hydronet.calibration.synthetic import steady_rig
    from hydronet.calibration.statistics import series
    meas = steady_rig(np.r_[np.linspace(-5, 5, 5), np.zeros(4)],
                      np.r_[np.zeros(5), np.linspace(-6, 3, 4)])
    data = measure(SuspensionModel(rhis), meas, 0.02, seed=1)
    pred = predict(SuspensionModel(rhis), data, [], False)
    parts = series(data, pred, pred)
    assert [p["x"]["name"] for p in parts] == ["lateral acceleration",
                                               "longitudinal acceleration"]
    assert [list(p["channels"]) for p in parts] == [["roll"], ["pitch"]]


def test_the_oil_is_a_parameter_too(tmp_path, capsys):
    """fluid.bulk_modulus, density and viscosity: named like the others, their exact
    derivatives through the pipe's compliance, inertance and resistance, and written back
    into the [fluid] table."""
    c = load(str(DATA / "pipe_pitch_142hz.toml"))
    fluid = [n for n in parameter_names(c) if n.startswith("fluid.")]
    assert fluid == ["fluid.density", "fluid.bulk_modulus", "fluid.viscosity"]
    meas = rig_record("pitch", 0.15, 0.002)
    meas.inputs["displacement"] *= 0.02
    meas.inputs["velocity"] *= 0.02
    meas.channels = {"FL.force": None, "A.pressure": None}
    assert_jacobian(c, meas, fluid)
    assert_jacobian(c, frf_rig("pitch", "pitch_moment", "rad/N m", "7dof",
                               np.geomspace(1, 200, 15)), fluid)
    truth = SuspensionModel(with_parameters(c, {"fluid.bulk_modulus": 1.2e9}))
    path = tmp_path / "frf.csv"
    save(measure(truth, frf_rig("pitch", "pitch_moment", "rad/N m", "7dof",
                                np.geomspace(1, 100, 40)), 0.02, seed=3), path)
    source = tmp_path / "pipe.toml"
    source.write_text((DATA / "pipe_pitch_142hz.toml").read_text())
    out = tmp_path / "fitted.toml"
    assert main(["calibrate", str(source), "--data", str(path), "--fit", "fluid.bulk_modulus",
                 "--out", str(out), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    p = result["parameters"][0]
    assert p["unit"] == "Pa" and abs(p["value"] - 1.2e9) < 2.5 * p["standard_error"]
    assert parameter_value(load(str(out)), "fluid.bulk_modulus") == p["value"]
    with pytest.raises(CircuitFileError, match="fluid property values take one number"):
        with_parameters(c, {"fluid.bulk_modulus": np.array([1e9, 2e9])})


def test_the_reference_rig_reports_a_fault_where_scipy_cannot_locate_its_event():
    """On the pipe test circuit at 20 mm, accumulator B empties at 0.021 s exactly where
    LSODA's dense output grazes the event's level, and scipy's event search raised; the rig
    now names the fault and keeps the samples before it."""
    from hydronet.timedomain.rig import run_rig, strut_motion
    c = load(str(DATA / "pipe_pitch_142hz.toml"))
    result = run_rig(SuspensionModel(c), strut_motion("pitch", 0.02, 2.0), 0.4, 0.002)
    assert result.status != "ok" and "net B" in result.status and "t = 0.022 s" in result.status
    assert result.time.size == result.force.shape[0] and 0.018 <= result.time[-1] < 0.022
