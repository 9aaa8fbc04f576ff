"""Exported FMUs: the C model equals hydronet's network equation for equation, every shipped
circuit exports and validates in FMI 2/3 CS/ME, rigs through the FMU equal hydronet's rigs,
the linear FMU's frequency response equals ``hydronet frf``, a co-simulated fishhook rolls as
``hydronet simulate``, and bad input is refused in one line with exit 2 and no file."""
from __future__ import annotations

import ctypes
import json
import os
import re
import shutil
import stat
import zipfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hydronet import SuspensionModel, load_circuit
from hydronet.circuit.components import CORNERS, REGISTRY
from hydronet.circuit.loader import parse_circuit
from hydronet.circuit.parameters import with_parameters, with_pipe_model
from hydronet.cli import main
from hydronet.errors import HydronetError
from hydronet.export import fmu as fmu_module
from hydronet.export.cmodel import network_source
from hydronet.export.fmu import C_FORMS, build_fmu
from hydronet.export.linear import linear_source, state_space
from hydronet.export.variables import net_state_name
from hydronet.timedomain.network import NonlinearNetwork
from hydronet.timedomain.rig import run_rig, strut_motion

from .conftest import CIRCUITS, SHIPPED
from .test_kernel import special_circuits

fmpy = pytest.importorskip("fmpy", reason="FMPy (the fmu extra) drives the FMUs")
if fmu_module.shutil.which("cc") is None and fmu_module.shutil.which("gcc") is None:
    pytest.skip("no C compiler: FMUs are compiled at export", allow_module_level=True)

from fmpy.validation import validate_fmu  # noqa: E402

from hydronet.export.drive import FmuRunner, fmu_rig  # noqa: E402

INPUTS = [f"{c}.displacement" for c in CORNERS] + [f"{c}.velocity" for c in CORNERS]


def models():
    """Every shipped circuit (its pipes lumped, so that the pipes' values are parameters),
    the special circuits of the kernel tests, and rhis-lines with segmented and with
    distributed pipes."""
    out = {name: SuspensionModel(with_pipe_model(load_circuit(CIRCUITS / f"{name}.toml"),
                                                 "lumped")) for name in SHIPPED}
    for name, text in special_circuits().items():
        out[name] = SuspensionModel(parse_circuit(text, f"{name}.toml", vehicle="suv-14dof",
                                                  folder=CIRCUITS))
    lines = load_circuit(CIRCUITS / "rhis-lines.toml")
    for pipes in ("segments", "distributed"):
        out[f"rhis-lines-{pipes}"] = SuspensionModel(with_pipe_model(lines, pipes))
    return out


MODELS = models()
SPECIAL = special_circuits()


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    """Export on demand, once per (circuit, fmi, kind, linear)."""
    folder = tmp_path_factory.mktemp("fmus")
    cache = {}

    def get(name, fmi=2, kind="me", linear=False):
        key = (name, fmi, kind, linear)
        if key not in cache:
            m = MODELS[name]
            source = linear_source(m) if linear else network_source(m)
            path = folder / f"{name}-{fmi}{kind}{'-linear' if linear else ''}.fmu"
            cache[key] = build_fmu(source, m.circuit.name, "test", path, fmi, kind).path
        return cache[key]

    return get


def assert_equations_agree(runner, net, rng, n: int = 25, rtol: float = 1e-12) -> None:
    """At ``n`` random states and strut motions: the FMU's derivatives, forces, pressures and
    gas volumes equal NonlinearNetwork's within ``rtol`` (rounding only)."""
    from hydronet.timedomain.rig import gas_volumes
    accs = [a for gases in net.gases for a, *_ in gases]
    circuit_nets = {n for i, n in enumerate(net.names) if i not in net.node_end}
    pressures = [net_state_name(n, circuit_nets) for n in net.names]
    nq = len(net.compliant) + len(net.pipes)
    for _ in range(n):
        s = net.initial_state() * (1 + rng.normal(0, 0.3, net.size))
        s[len(net.compliant):nq] = rng.normal(0, 1e-4, len(net.pipes))
        s[nq::2] = rng.normal(0, 1e-4, len(net.modes))        # the modes' flows (m^3/s)
        s[nq + 1::2] = rng.normal(0, 1e4, len(net.modes))     # and series pressures (Pa)
        xs, xd = rng.normal(0, 0.04, 4), rng.normal(0, 0.5, 4)
        runner.set_inputs(xs, xd)
        ds, f_hyd, p = net.rates(s, xd)
        np.testing.assert_allclose(runner.derivatives(0.0, s), ds, rtol=rtol,
                                   atol=rtol * np.abs(ds).max(initial=0))
        force = f_hyd + net.mechanical_force(xs, xd)
        scale = np.abs(force).max() + 1.0
        np.testing.assert_allclose(runner.get([f"{c}.force" for c in CORNERS]), force,
                                   rtol=rtol, atol=rtol * scale)
        np.testing.assert_allclose(runner.get([f"{c}.hydraulic_force" for c in CORNERS]),
                                   f_hyd, rtol=rtol, atol=rtol * scale)
        if net.names:
            np.testing.assert_allclose(runner.get(pressures), p, rtol=rtol)
        if accs:
            np.testing.assert_allclose(runner.get([f"{a}.gas_volume" for a in accs]),
                                       gas_volumes(net, p), rtol=rtol)


def test_every_component_type_has_a_c_form():
    assert set(C_FORMS) == set(REGISTRY)


@pytest.mark.parametrize("name", sorted(MODELS))
def test_fmu_equations_equal_the_network(name, exported):
    """Derivatives, forces, pressures and gas volumes at random states and strut motions:
    the FMU's C equals NonlinearNetwork to 1e-12 relative (rounding only)."""
    m = MODELS[name]
    net = NonlinearNetwork(m)
    runner = FmuRunner(exported(name, 2, "me"))
    runner.start()
    try:
        assert_equations_agree(runner, net, np.random.default_rng(7))
    finally:
        runner.close()


SCALED = ("bore", "rod", "volume", "precharge", "gamma", "rate", "coefficient", "resistance",
          "length", "diameter", "bulk_modulus", "density", "viscosity", "dead_volume")


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(name=st.sampled_from(["rpitis-half", "pipes", "orifice-between", "tables-stops"]),
       seed=st.integers(0, 2**31 - 1))
def test_fmu_parameters_follow_the_circuit(name, seed, exported):
    """Every exported parameter set in the FMU (within +-20 %) gives the network hydronet
    builds from the circuit with the same values (--set): the C expressions of the areas,
    resistances, inertances and oil compliances are the components' own relations."""
    base = MODELS[name]
    rng = np.random.default_rng(seed)
    src = network_source(base)
    params = [v for v in src.variables if v.kind == "parameter"
              and not v.name.startswith("nets.") and v.name.rsplit(".", 1)[1] in SCALED]
    values = {v.name: v.start * rng.uniform(0.8, 1.2) for v in params
              if not v.name.endswith(".rod") and not v.name.endswith(".gamma")}
    text = SPECIAL.get(name) or (CIRCUITS / f"{name}.toml").read_text()
    for key, v in values.items():   # the oil's properties: in the file's [fluid] table
        if key.startswith("fluid."):
            text = re.sub(rf"(?m)^{key[6:]}\s*=\s*[^#\n]*", f"{key[6:]} = {v!r} ", text)
    circuit = parse_circuit(text, f"{name}.toml", vehicle=base.circuit.vehicle.name,
                            folder=CIRCUITS)
    try:
        changed = SuspensionModel(with_parameters(circuit, {
            k: v for k, v in values.items() if not k.startswith("fluid.")}))
        net = NonlinearNetwork(changed)
    except HydronetError:   # values the loader refuses (rod >= bore, loads unbalanced)
        return
    statics = {f"nets.{n}.static_pressure": float(net.p_static[i])
               for i, n in enumerate(net.names)}
    runner = FmuRunner(exported(name, 2, "me"))
    runner.start({**values, **statics})
    try:   # the C forms an annulus as pi/4 bore^2 - pi/4 rod^2: cancellation, so 1e-11
        assert_equations_agree(runner, net, rng, n=3, rtol=1e-11)
    finally:
        runner.close()


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_circuit_exports_and_validates(name, exported):
    for fmi, kind in ((2, "cs"), (2, "me"), (3, "cs"), (3, "me")):
        path = exported(name, fmi, kind)
        assert validate_fmu(str(path)) == [], (name, fmi, kind)
        with zipfile.ZipFile(path) as zf:
            files = set(zf.namelist())
        assert {"modelDescription.xml", "sources/fmu.c", "sources/model.c"} <= files
        assert any(f.startswith("binaries/") for f in files)
    assert validate_fmu(str(exported(name, 2, "cs", linear=True))) == []


def test_the_description_names_units_causality_and_structure(exported):
    md = fmpy.read_model_description(str(exported("rpitis-half", 2, "me")))
    by = {v.name: v for v in md.modelVariables}
    assert by["FL.displacement"].causality == "input" and by["FL.displacement"].unit == "m"
    assert by["acc_A.precharge"].causality == "parameter" and by["acc_A.precharge"].unit == "Pa"
    assert "Table 5.1" in by["roll_FL.rod"].description    # the circuit file's comment
    assert by["FL.force"].unit == "N" and by["nets.A_gas.pressure"].unit == "Pa"
    assert "acc_A.working_pressure" not in by    # changes nothing in the equations
    states = [v.derivative.name for v in md.modelVariables if v.derivative is not None]
    assert states == ["nets.A_gas.pressure", "nets.B_gas.pressure", "nets.C_gas.pressure",
                      "nets.D_gas.pressure"]
    deps = {u.variable.name: {d.name for d in u.dependencies} for u in md.outputs}
    # the FL roll cylinder's top chamber hangs from net A through its ride valve, A from A_gas
    assert {"nets.A_gas.pressure", "FL.velocity"} <= deps["nets.roll_FL_top.pressure"]
    assert "RR.displacement" not in deps["FL.force"]


def _by_name(result, ref):
    idx = [result.nets.index(n) for n in ref.nets]
    return result.pressure[:, idx]


@pytest.mark.parametrize("name", ["rpitis-half", "zwhpis", "pipes"])
@pytest.mark.parametrize("mode", ["warp", "bounce", "roll"])
def test_rigs_through_the_fmu_equal_hydronets(name, mode, exported):
    """The rig's strut motion through FMPy: model exchange integrated by the same LSODA at
    the same tolerances agrees within 1e-6; co-simulation with its own integrator at 1 ms
    communication steps within 1e-3 (forces relative to their largest, pressures)."""
    motion = strut_motion(mode, 0.03, 1.0)
    ref = run_rig(MODELS[name], motion, 2.0, rtol=1e-10)
    span = np.abs(ref.force).max()
    for fmi, kind, tol in ((2, "me", 1e-6), (3, "me", 1e-6), (2, "cs", 1e-3), (3, "cs", 1e-3)):
        # FMI 3 co-simulation gets no input derivatives: its first step holds the inputs, which
        # delays the start of the motion by half a step; the piped circuit's lightly damped
        # line resonance (the ringing of its oil column) then needs 0.25 ms steps for 1e-3
        step = 2.5e-4 if (name, fmi, kind) == ("pipes", 3, "cs") else 1e-3
        r = fmu_rig(exported(name, fmi, kind), motion, 2.0, rtol=1e-10, step=step)
        assert np.abs(r.force - ref.force).max() <= tol * span, (fmi, kind)
        assert np.abs(r.hydraulic_force - ref.hydraulic_force).max() <= tol * span
        np.testing.assert_allclose(_by_name(r, ref), ref.pressure, rtol=tol)
        if ref.accumulators:
            np.testing.assert_allclose(r.gas_volume, ref.gas_volume, rtol=tol)


@pytest.mark.parametrize("name", ["rhis-lines-segments", "rhis-lines-distributed"])
def test_a_rig_through_the_fmu_of_realised_pipes_equals_hydronets(name, exported):
    """Roll at 1 Hz through the model-exchange FMU of rhis-lines with its pipes segmented or
    distributed, integrated by the same LSODA: within 1e-6 of hydronet's rig (forces relative
    to their largest, pressures); through the co-simulation FMU within 1e-4 (FMI 2) and 1e-3
    (FMI 3)."""
    m = MODELS[name]
    motion = strut_motion("roll", 0.03, 1.0)
    ref = run_rig(m, motion, 1.0, rtol=1e-10)
    span = np.abs(ref.force).max()
    for fmi in (2, 3):
        r = fmu_rig(exported(name, fmi, "me"), motion, 1.0, rtol=1e-10)
        assert np.abs(r.force - ref.force).max() <= 1e-6 * span, fmi
        assert set(r.nets) == set(m.circuit.network.nets)   # the pipes' nodes are states
        idx = [ref.nets.index(n) for n in r.nets]
        np.testing.assert_allclose(r.pressure, ref.pressure[:, idx], rtol=1e-6)
        np.testing.assert_allclose(r.gas_volume, ref.gas_volume, rtol=1e-6)
    # co-simulation: FMI 2 with the inputs' rates at 1 ms; FMI 3 holds its inputs over a
    # step, which rings the lines (docs/fmu.md), so 0.25 ms steps
    for fmi, step, tol in ((2, 1e-3, 1e-4), (3, 2.5e-4, 1e-3)):
        r = fmu_rig(exported(name, fmi, "cs"), motion, 1.0, rtol=1e-10, step=step)
        assert np.abs(r.force - ref.force).max() <= tol * span, fmi


def test_a_fault_names_the_accumulator_and_time(exported):
    """Roll driven past what the gas holds: hydronet's rig and the co-simulation FMU both stop
    where accumulator acc_B empties, naming it and the time, and keep the rows before."""
    motion = strut_motion("roll", 0.1, 0.5)
    ref = run_rig(MODELS["rhis"], motion, 2.0)
    assert ref.status.startswith("accumulator acc_B on net B is empty") and "t = 0.45" in ref.status
    for fmi in (2, 3):
        r = fmu_rig(exported("rhis", fmi, "cs"), motion, 2.0)
        assert "accumulator acc_B on net B is empty" in r.status and "t = 0.45" in r.status
        assert r.time[-1] == pytest.approx(ref.time[-1], abs=0.01)
        n = min(len(r.time), len(ref.time))
        np.testing.assert_allclose(r.force[:n], ref.force[:n], atol=1e-3 * np.abs(ref.force).max())


def coupled_frf(model, ss, body_name: str, inp: str, corner: str, f: np.ndarray):
    """``tyre_load_<corner>`` per unit road input ``inp`` with the network ``ss`` (the
    FMU's matrices) on hydronet's linear body model."""
    from hydronet.linear.bodies import body_model
    from hydronet.linear.coupler import _inputs, road_pattern
    body = body_model(body_name, model.circuit.vehicle)
    n, lk, minv = body.n, body.corner_kinematics, np.linalg.inv(body.mass)
    rows = [ss["outputs"].index(f"{c}.force") for c in CORNERS]
    cf, dx, dv = ss["C"][rows], ss["D"][rows][:, :4], ss["D"][rows][:, 4:]
    a_n, b_n = ss["A"], ss["B"]
    nx = a_n.shape[0]
    kt = np.zeros((n, n))
    for i, dof in enumerate(body.wheel_dofs):
        kt[dof, dof] += body.tyre_rate[i]
    a = np.zeros((2 * n + nx, 2 * n + nx))
    a[:n, n:2 * n] = np.eye(n)
    a[n:2 * n, :n] = -minv @ (kt + lk.T @ dx @ lk)
    a[n:2 * n, n:2 * n] = -minv @ (lk.T @ dv @ lk)
    a[n:2 * n, 2 * n:] = -minv @ lk.T @ cf
    a[2 * n:, :n] = b_n[:, :4] @ lk
    a[2 * n:, n:2 * n] = b_n[:, 4:] @ lk
    a[2 * n:, 2 * n:] = a_n
    names, force = _inputs(body)
    b = np.zeros(2 * n + nx)
    b[n:2 * n] = minv @ force[:, names.index(inp)]
    i = CORNERS.index(corner)
    c = np.zeros(2 * n + nx)
    c[body.wheel_dofs[i]] = -body.tyre_rate[i]
    d = body.tyre_rate[i] * road_pattern(inp)[i]
    eye = np.eye(a.shape[0])
    return np.array([c @ np.linalg.solve(2j * np.pi * fk * eye - a, b) + d for fk in f])


def probe_matrices(path) -> dict:
    """A, B, C, D of a linear ME FMU read back through FMPy (it is linear, so unit
    perturbations about the operating point give the matrices exactly)."""
    runner = FmuRunner(path)
    runner.start()
    try:
        x0 = runner.initial_states()
        outs = [v.name for v in runner.md.modelVariables if v.causality == "output"
                and v.derivative is None and v.name not in runner.states]
        runner.set_inputs(np.zeros(4), np.zeros(4))
        f0, y0 = runner.derivatives(0.0, x0), runner.get(outs)
        a, c = np.zeros((runner.n, runner.n)), np.zeros((len(outs), runner.n))
        for j in range(runner.n):
            dx = np.zeros(runner.n)
            dx[j] = 1.0
            a[:, j] = runner.derivatives(0.0, x0 + dx) - f0
            c[:, j] = runner.get(outs) - y0
        runner.derivatives(0.0, x0)
        b, d = np.zeros((runner.n, 8)), np.zeros((len(outs), 8))
        for j in range(8):
            u = np.zeros(8)
            u[j] = 1e-3
            runner.set_inputs(u[:4], u[4:])
            b[:, j] = (runner.derivatives(0.0, x0) - f0) / 1e-3
            d[:, j] = (runner.get(outs) - y0) / 1e-3
        return {"A": a, "B": b, "C": c, "D": d, "outputs": outs, "states": runner.states}
    finally:
        runner.close()


@pytest.mark.parametrize("name", ["rhis", "rpitis-half", "zwhpis", "pipes"])
@pytest.mark.parametrize("body", ["fixed-body", "7dof"])
def test_linear_fmu_frequency_response_equals_frf(name, body, exported, capsys, tmp_path):
    m = MODELS[name]
    read = probe_matrices(exported(name, 2, "me", linear=True))
    ss = state_space(m)
    assert read["states"] == ss.states
    f = np.logspace(np.log10(0.1), np.log10(50), 40)
    got = coupled_frf(m, read, body, "warp", "FL", f)
    if name in SHIPPED:
        assert main(["frf", name, "--body", body, "--input", "warp", "--output",
                     "tyre_load_FL", "--fmin", "0.1", "--fmax", "50", "--points", "40",
                     "--json"]) == 0
        out = json.loads(capsys.readouterr().out)["responses"][0]
        want = np.array(out["magnitude"]) * np.exp(1j * np.radians(out["phase_deg"]))
    else:
        from hydronet.linear.coupler import couple
        from hydronet.linear.response import frequency_response
        fr = frequency_response(couple(m, body), f)
        want = fr.response("tyre_load_FL", "warp")
    np.testing.assert_allclose(got, want, rtol=1e-6)
    # the JSON matrices are the same
    out_file = tmp_path / "ss.json"
    if name in SHIPPED:
        assert main(["export", name, "--linear", "--format", "json", "--out",
                     str(out_file)]) == 0
        capsys.readouterr()
        data = json.loads(out_file.read_text())
        np.testing.assert_allclose(data["A"], ss.a, rtol=1e-12)
        assert data["outputs"] == ss.outputs and data["inputs"] == INPUTS


def test_linear_matrices_as_mat(tmp_path, capsys):
    from scipy.io import loadmat
    path = tmp_path / "rhis.mat"
    assert main(["export", "rhis", "--linear", "--format", "mat", "--out", str(path)]) == 0
    data = loadmat(path)
    ss = state_space(MODELS["rhis"])
    np.testing.assert_allclose(data["A"], ss.a)
    np.testing.assert_allclose(data["D"], ss.d)
    assert [str(np.squeeze(s)).strip() for s in np.ravel(data["states"])] == ss.states


def test_cosimulated_fishhook_rolls_as_simulate(exported):
    """hydronet's 14-DOF body and tyres on one side, the FMU on the other, exchanging strut
    motion and force every 1 ms: peak roll within 1 % of hydronet simulate."""
    from hydronet.export.cosim import cosimulate
    from hydronet.timedomain.simulate import fishhook, simulate
    m = MODELS["rpitis-half"]
    ref = simulate(m, fishhook(), speed=60 / 3.6, duration=5.0)
    co = cosimulate(exported("rpitis-half", 3, "cs"), m, fishhook(), 60 / 3.6, 5.0)
    peak_ref = np.abs(ref.states[:, 8]).max()
    assert np.abs(co.roll).max() == pytest.approx(peak_ref, rel=0.01)


# ---- the command line


def test_export_command_writes_a_working_fmu(tmp_path, capsys):
    path = tmp_path / "rpitis.fmu"
    assert main(["export", "rpitis-half", "--fmu", str(path), "--fmi", "3", "--kind", "cs",
                 "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["states"] == 4 and summary["fmi"] == 3 and summary["seconds"] < 10
    assert validate_fmu(str(path)) == []
    assert [p.name for p in tmp_path.iterdir()] == ["rpitis.fmu"]   # nothing left beside it


def _no_file_left(folder: Path, before: set):
    assert {p.name for p in folder.iterdir()} == before


@pytest.mark.parametrize("argv, message", [
    (["export", "no-such-circuit", "--fmu", "{d}/x.fmu"], "no-such-circuit"),
    (["export", "rhis", "--fmu", "{d}/x.fmu", "--fmi", "4"], "--fmi 4: unsupported FMI version"),
    (["export", "rhis", "--fmu", "{d}/x.fmu", "--kind", "se"], "--kind se: unsupported"),
    (["export", "rhis", "--fmu", "{d}/missing/x.fmu"], "does not exist"),
    (["export", "rhis", "--fmu", "{d}/x.zip"], "ending in .fmu"),
    (["export", "rhis", "--format", "json", "--out", "{d}/x.json"], "add --linear"),
    (["export", "rhis", "--linear", "--format", "csv", "--out", "{d}/x.csv"], "use json or mat"),
    (["export", "rhis"], "give --fmu"),
    (["export", "rhis", "--fmu", "{d}/x.fmu", "--set", "acc_A.volume=-1"], "acc_A"),
])
def test_bad_export_input_is_one_line_exit_2(argv, message, tmp_path, capsys):
    before = {p.name for p in tmp_path.iterdir()}
    assert main([a.replace("{d}", str(tmp_path)) for a in argv]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    _no_file_left(tmp_path, before)


def test_unwritable_output_folder(tmp_path, capsys):
    if os.geteuid() == 0:
        pytest.skip("root writes anywhere")
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(stat.S_IREAD | stat.S_IEXEC)
    try:
        assert main(["export", "rhis", "--fmu", str(locked / "x.fmu")]) == 2
        assert "cannot be written" in capsys.readouterr().err
    finally:
        locked.chmod(stat.S_IRWXU)


def test_an_unwritable_folder_is_refused_even_for_root(tmp_path, capsys, monkeypatch):
    import hydronet.files
    monkeypatch.setattr(hydronet.files.os, "access", lambda path, mode: False)
    assert main(["export", "rhis", "--fmu", str(tmp_path / "x.fmu")]) == 2
    assert "cannot be written" in capsys.readouterr().err
    (tmp_path / "d.fmu").mkdir()
    monkeypatch.undo()
    assert main(["export", "rhis", "--fmu", str(tmp_path / "d.fmu")]) == 2
    assert "is a folder" in capsys.readouterr().err
    assert [p.name for p in tmp_path.iterdir()] == ["d.fmu"]


def _synthesized_pool():
    """Every class of 4 double-acting cylinders in at most 3 circuits, as circuit texts."""
    from hydronet.design.circuit_files import circuit_text
    from hydronet.design.synthesis import Spec, synthesize
    from hydronet.design.topology import ChamberSpace, CylinderSet
    space = ChamberSpace([CylinderSet.parse("double:FL,FR,RL,RR")])
    found = synthesize(space, 3, Spec.parse(""), limit=10 ** 6).found
    return [circuit_text(space, m, f"pool{k}") for k, m in enumerate(found)]


POOL = _synthesized_pool()


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(k=st.integers(0, len(POOL) - 1), seed=st.integers(0, 2 ** 16),
       bulk=st.sampled_from([None, 1.2e9]))
def test_any_synthesized_topology_exports_exactly(k, seed, bulk, tmp_path):
    """Any chamber-to-circuit assignment, with or without oil compliance: its FMU validates
    and its equations equal NonlinearNetwork's to 1e-12 at random states."""
    text = POOL[k]
    if bulk is not None:
        text = text.replace("[suspension]", f"[fluid]\nbulk_modulus = {bulk}\n\n[suspension]", 1)
    m = SuspensionModel(parse_circuit(text, f"pool{k}.toml", vehicle="suv-14dof"))
    path = build_fmu(network_source(m), m.circuit.name, "t", tmp_path / f"p{k}-{seed}.fmu",
                     2, "me").path
    assert validate_fmu(str(path)) == []
    net = NonlinearNetwork(m)
    runner = FmuRunner(path)
    runner.start()
    try:
        assert_equations_agree(runner, net, np.random.default_rng(seed), n=5)
    finally:
        runner.close()


def test_unexportable_element_is_refused_by_name(tmp_path, capsys, monkeypatch):
    monkeypatch.delitem(C_FORMS, "accumulator")
    assert main(["export", "rhis", "--fmu", str(tmp_path / "x.fmu")]) == 2
    err = capsys.readouterr().err
    assert "component acc_A" in err and "no C form" in err
    assert list(tmp_path.iterdir()) == []


def test_missing_compiler_says_how_to_install_one(tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setattr(fmu_module.shutil, "which", lambda name: None)
    assert main(["export", "rhis", "--fmu", str(tmp_path / "x.fmu")]) == 2
    err = capsys.readouterr().err
    assert "no C compiler" in err and "apt install gcc" in err
    assert list(tmp_path.iterdir()) == []


def test_a_failed_archive_leaves_no_partial_file(tmp_path, monkeypatch):
    """The archive is written beside the target and moved into place only when complete."""
    target = tmp_path / "x.fmu"
    target.write_bytes(b"old")

    def broken(*a, **k):
        raise OSError("disk full")
    monkeypatch.setattr(fmu_module.zipfile.ZipFile, "write", broken)
    with pytest.raises(OSError):
        build_fmu(network_source(MODELS["rhis"]), "RHIS", "t", target, 2, "cs")
    assert target.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["x.fmu"]


def test_sources_rebuild_elsewhere(exported, tmp_path):
    """The FMU's sources/ compile on their own into a library with the FMI functions."""
    with zipfile.ZipFile(exported("rhis", 2, "cs")) as zf:
        zf.extractall(tmp_path)
    cc = shutil.which("cc") or shutil.which("gcc")
    out = tmp_path / "again.so"
    import subprocess
    subprocess.run([cc, "-shared", "-fPIC", "-O2", "-o", str(out),
                    str(tmp_path / "sources" / "fmu.c"), "-lm"], check=True)
    lib = ctypes.CDLL(str(out))
    lib.fmi2GetVersion.restype = ctypes.c_char_p
    assert lib.fmi2GetVersion() == b"2.0"


def test_the_fmu_guide_runs(tmp_path, monkeypatch, capsys):
    """docs/fmu.md: its commands and its FMPy example run as written."""
    import shlex
    doc = (Path(__file__).resolve().parents[1] / "docs" / "fmu.md").read_text()
    monkeypatch.chdir(tmp_path)
    (tmp_path / "out").mkdir()
    (tmp_path / "circuits").symlink_to(CIRCUITS)
    blocks = re.findall(r"```(\w*)\n(.*?)```", doc, flags=re.S)
    lines = [ln.split(" # ")[0].strip() for lang, body in blocks if not lang
             for ln in body.splitlines() if ln.startswith("hydronet ")]
    assert len(lines) == 5
    for line in lines:
        assert main(shlex.split(line)[1:]) == 0, line
    code = [body for lang, body in blocks if lang == "python"]
    assert code
    for body in code:
        exec(compile(body, "docs/fmu.md", "exec"), {})
    assert "peak FL force change" in capsys.readouterr().out


def test_the_fmu_guards_its_boundary(exported):
    """Values are checked where they enter the FMU (the loader's physical ranges, the solver
    settings' ranges), calls out of order are refused, and an input the master stops setting
    is held, not ramped on."""
    runner = FmuRunner(exported("rhis", 2, "cs"))
    try:
        runner.start()
        with pytest.raises(Exception):   # a parameter after initialisation
            runner.set(["acc_A.precharge"], [2e6])
        runner.set_inputs([0.0] * 4, [0.0] * 4)
        runner.step(0.0, 1e-3)
        runner.set(["FL.displacement", "FL.velocity"], [1e-3, 0.5])
        runner.step(1e-3, 1e-3)
        for k in range(2, 8):   # the master sets nothing more: the inputs stay as set
            runner.step(k * 1e-3, 1e-3)
        assert runner.get(["FL.displacement", "FL.velocity"]).tolist() == [1e-3, 0.5]
        held = runner.get(["FL.force"])
        runner.step(8e-3, 1e-3)
        assert abs(runner.get(["FL.force"])[0] - held[0]) < 0.05 * abs(held[0]) + 1.0
    finally:
        runner.close()
    for name, value, words in (("acc_A.precharge", -1.0, "outside its range"),
                               ("cyl_FL.bore", 0.0, "outside its range"),
                               ("solver.relative_tolerance", -1.0, "outside its range"),
                               ("solver.input_extrapolation", 0.5, "0 or 1")):
        runner = FmuRunner(exported("rhis", 2, "cs"))
        runner.instantiate()
        try:
            with pytest.raises(Exception):
                runner.set([name], [value])
            assert words in runner.messages[-1], (name, runner.messages)
        finally:
            runner.fmu.freeInstance()
            shutil.rmtree(runner.folder, ignore_errors=True)
    runner = FmuRunner(exported("rhis", 3, "cs"))
    try:
        runner.start()
        runner.fmu.terminate()
        with pytest.raises(Exception):
            runner.step(0.0, 1e-3)
    finally:
        runner.fmu.freeInstance()
        shutil.rmtree(runner.folder, ignore_errors=True)


def test_an_fmu_refuses_the_interface_it_does_not_declare(exported):
    from fmpy.fmi2 import FMU2Model
    path = exported("rhis", 2, "cs")
    md = fmpy.read_model_description(str(path))
    folder = fmpy.extract(str(path))
    try:
        fmu = FMU2Model(guid=md.guid, unzipDirectory=folder,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName="x")
        with pytest.raises(Exception):
            fmu.instantiate()
    finally:
        shutil.rmtree(folder, ignore_errors=True)


@settings(max_examples=12, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(name=st.sampled_from(SHIPPED), seed=st.integers(0, 2 ** 32 - 1),
       edits=st.integers(1, 3))
def test_mutated_circuits_export_cleanly_or_refuse(name, seed, edits, tmp_path):
    """A mutated shipped circuit is refused with hydronet's own error, or it exports an FMU
    whose modelDescription validates and whose outputs at the static state are finite and
    zero-force (the static state is an equilibrium of the network)."""
    import random
    import warnings

    from .mutate import mutate
    text = mutate((CIRCUITS / f"{name}.toml").read_text(), random.Random(seed), edits)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            m = SuspensionModel(parse_circuit(text, f"{name}-mutated.toml", folder=CIRCUITS))
            source = network_source(m)
        except HydronetError:
            return
    path = build_fmu(source, m.circuit.name, "t", tmp_path / "m.fmu", 2, "me").path
    assert validate_fmu(str(path)) == []
    runner = FmuRunner(path)
    runner.start()
    try:
        runner.set_inputs(np.zeros(4), np.zeros(4))
        x0 = runner.initial_states()
        assert np.all(np.isfinite(runner.derivatives(0.0, x0)))
        force = runner.get([f"{c}.force" for c in CORNERS])
        assert np.all(np.isfinite(force)) and np.abs(force).max() <= 1e-6
    finally:
        runner.close()


@pytest.mark.parametrize("pipes", ["segments", "distributed"])
def test_linear_export_keeps_segmented_and_distributed_pipes(pipes, tmp_path, capsys):
    """The linear FMU of rhis-lines with its pipes segmented or distributed is the coupler's
    state space (the time domain's realisation) to rounding, and within the modal form's
    stated 2.5 % of the exact frequency response (docs/physics.md) up to 50 Hz."""
    from hydronet.linear.coupler import couple
    from hydronet.linear.response import frequency_response
    m = SuspensionModel(with_pipe_model(load_circuit(CIRCUITS / "rhis-lines.toml"), pipes))
    ss = state_space(m)
    nodes = [s for s in ss.states if ".node" in s]
    series = [s for s in ss.states if s.endswith(".series_pressure")]
    assert bool(nodes) == (pipes == "segments") and bool(series) == (pipes == "distributed")
    assert len(set(ss.states)) == len(ss.states)
    # the nonlinear FMU's states, in its order
    assert ss.states == [v.name for v in network_source(m).variables if v.kind == "state"]
    for s in nodes:   # an internal node starts at its pipe's static pressure
        assert ss.operating_point[s] == pytest.approx(
            ss.operating_point["nets.A.pressure" if "_A_" in s else "nets.B.pressure"])
    path = build_fmu(linear_source(m), m.circuit.name, "test", tmp_path / "lines.fmu", 2,
                     "me").path
    assert validate_fmu(str(path)) == []
    read = probe_matrices(path)
    assert read["states"] == ss.states
    np.testing.assert_allclose(read["A"], ss.a, rtol=1e-6, atol=1e-6 * np.abs(ss.a).max())
    f = np.geomspace(0.1, 50.0, 30)
    system = couple(m, "7dof")
    got = coupled_frf(m, read, "7dof", "warp", "FL", f)
    i, j = system.outputs.index("tyre_load_FL"), system.inputs.index("warp")
    eye = np.eye(system.A.shape[0])
    modal = np.array([system.C[i] @ np.linalg.solve(2j * np.pi * fk * eye - system.A,
                                                    system.B[:, j]) + system.D[i, j]
                      for fk in f])
    np.testing.assert_allclose(got, modal, rtol=1e-6)
    exact = frequency_response(system, f).response("tyre_load_FL", "warp")
    assert np.max(np.abs(got / exact - 1)) < 0.025
    # the CLI writes it from the circuit file's own (distributed) pipes
    out = tmp_path / "ss.json"
    assert main(["export", "rhis-lines", "--pipes", pipes, "--linear", "--format", "json",
                 "--out", str(out)]) == 0
    capsys.readouterr()
    data = json.loads(out.read_text())
    assert data["states"] == ss.states
    np.testing.assert_allclose(data["A"], ss.a, rtol=1e-12)
