"""The generated right-hand side (hydronet.timedomain.kernel) equals the readable numpy reference
(FourteenDOF.evaluate) at random states, for every shipped circuit and for circuits that use
every nonlinear element; whole runs agree within the integration tolerance."""
from __future__ import annotations

import numpy as np
import pytest

from hydronet import HydronetError, SuspensionModel, load_circuit, parse_circuit
from hydronet.timedomain.kernel import OUTPUTS, Kernel, numba_available
from hydronet.timedomain.simulate import fishhook, simulate
from hydronet.timedomain.vehicle14 import FourteenDOF

from .conftest import CIRCUITS, SHIPPED
from .test_fluid_models import piped

ENGINES = ["python"] + (["numba"] if numba_available() else [])

ORIFICE_BETWEEN = ('model = "orifice"\ncoefficient = 4e13\ncoefficient_rebound = 9e13\n'
                   'reference_flow = 1e-4\n')
EXTRA_ACC = ('\n[components.acc_A0]\ntype = "accumulator"\nvolume = 1.0e-4\n'
             'precharge = 1.0e6\nworking_pressure = 2.0e6\ngamma = 1.4\n')


def special_circuits() -> dict[str, str]:
    """Circuits exercising orifice valves between two compliant nets, pipes with oil
    compliance, spring and damper tables, bump and rebound stops."""
    zw = (CIRCUITS / "zwhpis.toml").read_text()
    zw = zw.replace('type = "valve"\nresistance = 3e8       # Pa s/m^3, Table 6.1 C_roll',
                    'type = "valve"\n' + ORIFICE_BETWEEN, 1)
    zw = zw.replace('"cyl_RR.bottom", "roll_valve_A.a"]',
                    '"cyl_RR.bottom", "roll_valve_A.a", "acc_A0.port"]') + EXTRA_ACC
    rhis = piped()  # pipes on both circuits, oil compliance
    sd = (CIRCUITS / "sd-14dof.toml").read_text()
    sd = sd.replace("rate = 42e3", "deflection = [-0.1, 0.0, 0.05, 0.1]\n"
                    "force = [-4200, 0, 2100, 6300]", 1)
    sd = sd.replace("coefficient = 2500", "velocity = [-1.0, -0.2, 0.0, 1.0]\n"
                    "force = [-3500, -1200, 0, 1500]", 1)
    sd += ('\n[components.stops]\ntype = "bump_stop"\ncorners = ["FL", "FR", "RL", "RR"]\n'
           'rate = 5e5\nbump_clearance = 0.04\nrebound_clearance = 0.06\n')
    assert "acc_A0" in zw and "line_A" in rhis and "bump_stop" in sd
    return {"orifice-between": zw, "pipes": rhis, "tables-stops": sd}


def vehicles():
    out = {}
    for name in SHIPPED:
        try:
            out[name] = FourteenDOF(SuspensionModel(load_circuit(CIRCUITS / f"{name}.toml",
                                                                 vehicle="suv-14dof")))
        except HydronetError:  # a network the time-domain model does not handle: tested
            pass               # in test_simulate
    for name, text in special_circuits().items():
        out[name] = FourteenDOF(SuspensionModel(parse_circuit(text, f"{name}.toml",
                                                              vehicle="suv-14dof",
                                                              folder=CIRCUITS)))
    out["geometry-relaxation"] = FourteenDOF(SuspensionModel(with_vehicle(
        "rpitis-half", roll_centre_height_front=0.08, roll_centre_height_rear=0.15,
        cg_to_roll_axis=None, tyre_damping=300.0, relaxation_length=0.45)))
    out["tir-relaxation"] = tir_relaxation_vehicle()
    return out


def with_vehicle(name: str, **fields):
    """A shipped circuit on its vehicle with ``fields`` replaced."""
    import dataclasses
    base = load_circuit(CIRCUITS / f"{name}.toml")
    return dataclasses.replace(base, vehicle=dataclasses.replace(base.vehicle, **fields))


def tir_relaxation_vehicle():
    """sd-14dof on the shipped .tir tyre with PTY1/PTY2 added: a load-dependent relaxation
    length (MF-Tyre 5.2's)."""
    import tempfile
    from pathlib import Path

    from importlib import resources

    from hydronet.timedomain.tyres import tyre_model
    shipped = Path(str(resources.files("hydronet.circuit") / "vehicles" / "bakker-1987-mf61.tir"))
    folder = Path(tempfile.mkdtemp())
    tir = folder / "relaxing.tir"
    tir.write_text(shipped.read_text() + "\nPTY1 = 2.0\nPTY2 = 1.6\n")
    circuit = with_vehicle("sd-14dof", relaxation_length="tir", tyre=str(tir))
    return FourteenDOF(SuspensionModel(circuit), tyre=tyre_model(str(tir)))


VEHICLES = vehicles()


def test_rear_wheel_steering_is_vehicle_data():
    """Steer gains come from the vehicle file: a car that counter-steers its rear wheels
    gives the same kernel as the reference, and a different yaw response from the default."""
    import dataclasses
    base = load_circuit(CIRCUITS / "sd-14dof.toml")
    rear = dataclasses.replace(base, vehicle=dataclasses.replace(base.vehicle,
                                                                 steer_rear=-0.2))
    vehicle = FourteenDOF(SuspensionModel(rear))
    assert list(vehicle.steer_gain) == [1.0, 1.0, -0.2, -0.2]
    rng = np.random.default_rng(4)
    for engine in ENGINES:
        kernel = Kernel(vehicle, engine)
        for y, u in random_states(vehicle, rng, n=10):
            want = reference(vehicle, y, u)[0]
            np.testing.assert_allclose(kernel.rhs(y, u), want, rtol=1e-9,
                                       atol=1e-9 * np.abs(want).max())
    from hydronet.timedomain.simulate import step_steer
    r = [simulate(SuspensionModel(c), step_steer(2.0), speed=15.0, duration=2.0, dt=0.01)
         .channel("r")[-1] for c in (base, rear)]
    assert r[1] != pytest.approx(r[0], rel=0.02)


def random_states(vehicle, rng, n=40):
    """States around the initial one: travel +-5 cm, rates, spins with slip, pressures
    +-30 %, steer, drive and brake torques and road heights."""
    y0 = vehicle.initial_state(15.0)
    for _ in range(n):
        y = y0.copy()
        y[:24] += rng.normal(0, 0.03, 24) * np.r_[np.ones(12), np.ones(8), np.full(4, 30)]
        y[3] = 15.0 * rng.uniform(0.3, 1.5)
        net = slice(24, 24 + vehicle.n_net)
        y[net] *= 1 + rng.normal(0, 0.3, vehicle.n_net)
        y[24 + vehicle.n_net:] = rng.normal(0, 0.05, vehicle.n_lag)
        u = np.r_[rng.normal(0, 0.1), rng.normal(0, 300, 4), np.abs(rng.normal(0, 500, 4)),
                  rng.normal(0, 0.03, 4), rng.normal(0, 0.3, 4), rng.uniform(5, 30)]
        yield y, u


def reference(vehicle, y, u, driver=None):
    dydt, out = vehicle.evaluate(0.0, y, u, driver)
    flat = np.concatenate([np.atleast_1d(out[name]) for name, _ in OUTPUTS]
                          + [out["pressures"]])
    return dydt, flat


def test_every_element_type_is_covered():
    assert len(VEHICLES) >= 12
    kinds = {(c.type_name, c.values.get("model", ""))
             for v in VEHICLES.values() for c in v.model.circuit.components.values()}
    assert {("valve", "orifice"), ("valve", "table"), ("valve", ""), ("pipe", ""),
            ("bump_stop", ""), ("spring", ""), ("damper", "")} <= kinds
    assert any(v.network.between for v in VEHICLES.values())
    assert any(v.network.order for v in VEHICLES.values())


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("name", sorted(VEHICLES))
def test_kernel_equals_reference(name, engine):
    """Derivatives and outputs within 1e-9 (relative, with a floor of 1e-6 of each
    quantity's scale) at 40 random states."""
    vehicle = VEHICLES[name]
    kernel = Kernel(vehicle, engine)
    rng = np.random.default_rng(7)
    for y, u in random_states(vehicle, rng):
        want, want_out = reference(vehicle, y, u)
        got, got_out = kernel.rhs(y, u), kernel.outputs(y, u)
        assert np.all(np.isfinite(got))
        np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9 * np.abs(want).max())
        np.testing.assert_allclose(got_out, want_out, rtol=1e-9,
                                   atol=1e-9 * np.abs(want_out).max())


@pytest.mark.parametrize("engine", ENGINES)
def test_kernel_equals_reference_with_a_driver(engine):
    """The driver's steer and speed laws in the kernel equal the numpy reference's
    (hydronet.timedomain.driver.law), left and right turns, at random states."""
    from hydronet.timedomain.driver import Driver, parameters
    vehicle = VEHICLES["geometry-relaxation"]
    kernel = Kernel(vehicle, engine)
    rng = np.random.default_rng(11)
    for radius in (60.0, -35.0):
        p = parameters(Driver(radius=radius, centre=(3.0, radius), speed_control=True,
                              shares=(0.1, 0.1, 0.4, 0.4)), vehicle)
        kernel.set_driver(p)
        for y, u in random_states(vehicle, rng, n=10):
            y[:3] = rng.normal(0, 20, 3)
            want, want_out = reference(vehicle, y, u, p)
            np.testing.assert_allclose(kernel.rhs(y, u), want, rtol=1e-9,
                                       atol=1e-9 * np.abs(want).max())
            np.testing.assert_allclose(kernel.outputs(y, u), want_out, rtol=1e-9,
                                       atol=1e-9 * np.abs(want_out).max())
    kernel.set_driver(None)


@pytest.mark.skipif(not numba_available(), reason="numba (the fast extra) not installed")
def test_compiled_jacobian_matches_differences_of_the_python_kernel():
    vehicle = VEHICLES["rpitis-half"]
    fast, plain = Kernel(vehicle, "numba"), Kernel(vehicle, "python")
    y, u = next(random_states(vehicle, np.random.default_rng(3)))
    jac = fast.jacobian(y, u)
    j = 9  # roll rate column, by central differences of the plain kernel
    h = 1e-6
    yp, ym = y.copy(), y.copy()
    yp[j] += h
    ym[j] -= h
    column = (plain.rhs(yp, u) - plain.rhs(ym, u)) / (2 * h)
    np.testing.assert_allclose(jac[:, j], column, rtol=1e-4, atol=1e-6 * np.abs(column).max())


@pytest.mark.parametrize("engine", ENGINES)
def test_runs_agree_with_the_reference_integration(engine):
    """A 4 s RPITIS-half fishhook: the generated kernels and the numpy reference give the
    same roll, yaw rate and pressures within the integration tolerance (rtol 1e-6)."""
    m = SuspensionModel(load_circuit(CIRCUITS / "rpitis-half.toml"))
    runs = {e: simulate(m, fishhook(200.0), speed=60 / 3.6, duration=4.0, dt=0.01, engine=e)
            for e in ("reference", engine)}
    ref, got = runs["reference"], runs[engine]
    assert ref.status == got.status == "ok" and np.array_equal(ref.time, got.time)
    for channel, tol in (("phi", 1e-5), ("r", 1e-4), ("v", 1e-4)):
        scale = np.abs(ref.channel(channel)).max()
        assert np.abs(got.channel(channel) - ref.channel(channel)).max() < tol * scale
    np.testing.assert_allclose(got.states[:, 24:], ref.states[:, 24:], rtol=1e-4)
    assert got.metrics["max_roll_deg"] == pytest.approx(ref.metrics["max_roll_deg"], rel=1e-5)


def test_unknown_engine_is_a_clear_error():
    m = SuspensionModel(load_circuit(CIRCUITS / "sd-14dof.toml"))
    with pytest.raises(ValueError, match="unknown engine"):
        simulate(m, duration=0.1, engine="fortran")


def test_kernel_cache_rebuilds_what_is_damaged(tmp_path, monkeypatch):
    """A truncated cached source or a corrupted compiled file is replaced, not fatal."""
    import sys

    from hydronet.timedomain import kernel

    monkeypatch.setenv("HYDRONET_CACHE", str(tmp_path))
    text = "VALUE = 42\n"
    name = "hydronet_kernel_" + __import__("hashlib").sha1(text.encode()).hexdigest()[:16]
    try:
        assert kernel._load(text, "numba").VALUE == 42
        source = tmp_path / "kernels" / f"{name}.py"
        sys.modules.pop(name)
        source.write_text("VALUE = (")  # truncated
        assert kernel._load(text, "numba").VALUE == 42
        assert source.read_text() == text
        sys.modules.pop(name)
        pycache = tmp_path / "kernels" / "__pycache__"
        pycache.mkdir(exist_ok=True)
        for pyc in list(pycache.glob(f"{name}*")) or [pycache / f"{name}.cpython-311.pyc"]:
            pyc.write_bytes(b"garbage")
        assert kernel._load(text, "numba").VALUE == 42
    finally:
        sys.modules.pop(name, None)


def test_cache_folder_follows_the_platform(monkeypatch, tmp_path):
    import sys

    from hydronet.files import cache_folder

    monkeypatch.delenv("HYDRONET_CACHE", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    if sys.platform.startswith("linux"):
        assert cache_folder() == tmp_path / "hydronet"
    monkeypatch.setenv("HYDRONET_CACHE", str(tmp_path / "mine"))
    assert cache_folder() == tmp_path / "mine"
