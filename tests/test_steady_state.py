"""Steady states of the 14-DOF vehicle against closed forms: the whole-vehicle bicycle model
at small steer, ISO 4138's understeer gradient, the lateral load transfer with roll centres,
FMVSS 126's lateral displacement, and the tyre's lateral relaxation."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from hydronet import SuspensionModel, load_circuit
from hydronet.timedomain.inputs import constant_radius, sine_with_dwell, step_steer
from hydronet.timedomain.simulate import lateral_displacement, simulate
from hydronet.timedomain.tyres import tyre_model
from hydronet.timedomain.vehicle14 import N_INPUTS, FourteenDOF

from .conftest import CIRCUITS

G = 9.81


def circuit(name="sd-14dof", **fields):
    base = load_circuit(CIRCUITS / f"{name}.toml")
    return dataclasses.replace(base, vehicle=dataclasses.replace(base.vehicle, **fields))


def bicycle_gradient(v, tyre) -> float:
    """The linear bicycle model's understeer gradient (rad per m/s^2), written here apart
    from hydronet.timedomain.bicycle: the whole-vehicle CG (unsprung masses at their axles),
    each axle's cornering stiffness at its static wheel load."""
    m_s, m_f, m_r = v.sprung_mass, 2 * v.unsprung_mass_front, 2 * v.unsprung_mass_rear
    m, wheelbase = m_s + m_f + m_r, v.wheelbase
    b = (m_s * v.cg_to_rear_axle + m_f * wheelbase) / m   # whole CG to the rear axle
    a = wheelbase - b
    load_f = (m_s * v.cg_to_rear_axle / wheelbase + m_f) * v.gravity / 2
    load_r = (m_s * v.cg_to_front_axle / wheelbase + m_r) * v.gravity / 2
    c_f, c_r = (2 * float(tyre.cornering_stiffness(f)) for f in (load_f, load_r))
    return m * (b * c_r - a * c_f) / (wheelbase * c_f * c_r)


VEHICLES = {
    "suv-14dof": {},
    "heavy unsprung": {"unsprung_mass_front": 160.0, "unsprung_mass_rear": 60.0},
    "rear-heavy wheels": {"unsprung_mass_front": 30.0, "unsprung_mass_rear": 140.0},
    "tir tyre": {"tyre": "bakker-1987-mf61.tir"},
}


@pytest.mark.parametrize("name", sorted(VEHICLES))
def test_small_steer_steady_state_is_the_whole_vehicle_bicycle_model(name):
    """At 0.1 deg of steer (0.03 g: load transfer negligible) the 14-DOF's steer beyond the
    kinematic angle per lateral acceleration equals the bicycle model's gradient within 1 %,
    also with heavy unsprung masses (the moments about the whole-vehicle CG balance)."""
    fields = dict(VEHICLES[name])
    tyre = None
    if "tyre" in fields:
        from importlib import resources
        tyre = tyre_model(str(resources.files("hydronet.circuit") / "vehicles"
                              / fields.pop("tyre")))
    c = circuit(**fields)
    model = SuspensionModel(c)
    run = simulate(model, step_steer(0.1, 1.0, 0.2), speed=60 / 3.6, duration=8.0, tyre=tyre)
    late = run.time > 7.0
    v = c.vehicle
    ay = run.outputs["lateral_acc"][late].mean()
    r, u = run.channel("r")[late].mean(), run.channel("u")[late].mean()
    got = (np.radians(0.1) * v.steer_front - v.wheelbase * r / u) / ay
    want = bicycle_gradient(v, FourteenDOF(model, tyre=tyre).tyre)
    assert got == pytest.approx(want, rel=0.01)


def test_iso4138_tends_to_the_bicycle_model_and_its_drop_is_load_transfer():
    """ISO 4138 constant speed (80 km/h) fitted up to 0.1 g: the bicycle model's gradient
    within 3 % and the quasi-static model below fitted over the same range within 2 %;
    constant radius (100 m) and constant speed (80 km/h) fitted up to 0.4 g:
    lower, and both equal to a quasi-static model with
    the roll-stiffness split of the lateral load transfer and the tyre's load sensitivity
    (written here) within 5 %."""
    from hydronet.timedomain.iso4138 import understeer
    c = circuit()
    model = SuspensionModel(c)
    tyre = FourteenDOF(model).tyre
    bicycle = np.degrees(bicycle_gradient(c.vehicle, tyre) * G)
    small = understeer(model, "constant-speed", fit_max_g=0.1)
    assert small.gradient_deg_g == pytest.approx(bicycle, rel=0.03)
    assert small.gradient_deg_g == pytest.approx(
        quasi_static_gradient(c, tyre, 0.1, lowest=0.05), rel=0.02)
    quasi_static = quasi_static_gradient(c, tyre, 0.4)
    assert understeer(model, "constant-speed").gradient_deg_g == pytest.approx(quasi_static,
                                                                               rel=0.03)
    full = understeer(model, "constant-radius")
    assert full.fit_range_g[1] == pytest.approx(0.4, abs=0.01)
    assert full.gradient_deg_g < 0.9 * bicycle
    assert full.gradient_deg_g == pytest.approx(quasi_static_gradient(c, tyre, 0.4),
                                                rel=0.05)
    assert full.residual_deg < 0.02 and full.limit_lateral_g > 0.5
    assert all(abs(s["min_speed_kmh"] / s["target_speed_kmh"] - 1) < 0.01
               for s in full.steps if s["held"])


def spring_rates(c) -> dict:
    """Each axle's corner spring rate (N/m) of a circuit whose only stiffness is its corner
    springs (no bars, no hydraulics), read from its spring components."""
    kinds = {comp.type_name for comp in c.components.values()}
    assert kinds <= {"spring", "damper"}, kinds
    rates = {}
    for comp in c.components.values():
        if comp.type_name == "spring":
            for corner in comp.values["corners"]:
                axle = "front" if corner[0] == "F" else "rear"
                rates[axle] = rates.get(axle, 0.0) + comp.values["rate"] / 2
    return rates


def quasi_static_gradient(c, tyre, top_g: float, lowest: float = 0.02) -> float:
    """deg/g fitted over lowest..top_g of a quasi-static model: the sprung roll moment split
    by the axles' roll stiffness (springs in series with the tyres), each axle's side force
    m a_y b'/L shared by its two tyres at their transferred loads (pure slip)."""
    from scipy.optimize import brentq
    v = c.vehicle
    k = spring_rates(c)
    t = {"front": v.track_front, "rear": v.track_rear}
    m_s, m_f, m_r = v.sprung_mass, 2 * v.unsprung_mass_front, 2 * v.unsprung_mass_rear
    m, wheelbase = m_s + m_f + m_r, v.wheelbase
    b = (m_s * v.cg_to_rear_axle + m_f * wheelbase) / m
    share = {"front": b / wheelbase, "rear": 1 - b / wheelbase}
    static = {"front": (m_s * v.cg_to_rear_axle / wheelbase + m_f) * G / 2,
              "rear": (m_s * v.cg_to_front_axle / wheelbase + m_r) * G / 2}
    roll = {a: 1 / (1 / (k[a] * t[a] ** 2 / 2) + 1 / (v.tyre_rate * t[a] ** 2 / 2)) for a in k}
    hs = v.cg_to_roll_axis
    levels = np.linspace(lowest, top_g, 20)
    beyond = []
    for level in levels:
        ay = level * G
        phi = m_s * hs * ay / (sum(roll.values()) - m_s * G * hs)
        slip = {}
        for axle in k:
            transfer = roll[axle] * phi / t[axle]
            need = m * ay * share[axle]
            slip[axle] = brentq(lambda a: float(tyre.pure_fy(a, static[axle] + transfer)
                                                + tyre.pure_fy(a, static[axle] - transfer))
                                - need, 0.0, 0.2)
        beyond.append(slip["front"] - slip["rear"])
    return float(np.degrees(np.polyfit(levels, beyond, 1)[0]))


@pytest.mark.parametrize("heights", [{"front": 0.08, "rear": 0.15}, None],
                         ids=["roll centres", "none"])
def test_roll_centres_give_the_closed_form_lateral_load_transfer(heights):
    """Steady cornering with roll centres: each axle's load transfer (F_out - F_in) / 2 is the
    closed form of the springs, tyres, jacking through the links and the wheels' own
    overturning, within 1 %; without them (the thesis's model) the same closed form with no
    geometric part."""
    c = circuit() if heights is None else circuit(
        roll_centre_height_front=heights["front"], roll_centre_height_rear=heights["rear"],
        cg_to_roll_axis=None)
    v = c.vehicle
    run = simulate(SuspensionModel(c), constant_radius(40.0), speed=45 / 3.6, duration=14.0)
    late = run.time > 12.0
    ay = run.outputs["lateral_acc"][late].mean()
    fz, fy = run.outputs["tyre_load"][late].mean(axis=0), run.outputs["fy"][late].mean(axis=0)
    k, kt, hs = spring_rates(c), v.tyre_rate, v.roll_axis_arm
    t = {"front": v.track_front, "rear": v.track_rear}
    m_u = {"front": v.unsprung_mass_front, "rear": v.unsprung_mass_rear}
    side = {"front": fy[0] + fy[1], "rear": fy[2] + fy[3]}
    geometric = {a: 0.0 if heights is None else side[a] * heights[a] / t[a]
                 + 2 * m_u[a] * ay * (v.wheel_radius - heights[a]) / t[a] for a in k}
    # wheel: k_t t phi_u / 2 = k t (phi - phi_u) / 2 + G; body: sum k t^2 (phi - phi_u) / 2
    # = m_s h_s (g phi + a_y)
    coefficient = {a: k[a] / (kt + k[a]) for a in k}
    offset = {a: 2 * geometric[a] / t[a] / (kt + k[a]) for a in k}
    lhs = sum(k[a] * t[a] ** 2 / 2 * (1 - coefficient[a]) for a in k) - v.sprung_mass * G * hs
    rhs = v.sprung_mass * hs * ay + sum(k[a] * t[a] ** 2 / 2 * offset[a] for a in k)
    phi = rhs / lhs
    for axle, (inner, outer) in (("front", (0, 1)), ("rear", (2, 3))):
        phi_u = coefficient[axle] * phi + offset[axle]
        want = kt * t[axle] * phi_u / 2
        got = (fz[outer] - fz[inner]) / 2
        assert got == pytest.approx(want, rel=0.01)
        if heights is not None:
            assert geometric[axle] / want > 0.1      # the links carry a real share
    assert np.degrees(run.channel("phi")[late].mean()) == pytest.approx(np.degrees(phi),
                                                                        rel=0.01)


def test_fmvss126_lateral_displacement_is_the_double_integral_of_lateral_acceleration():
    """S7.11: the double integral of the CG's lateral acceleration from the beginning of steer
    (the handwheel reaching 5 degrees), 1.07 s after it; checked against an independent
    integration (solve_ivp of the sampled acceleration from a beginning of steer found by
    root-finding on the manoeuvre's own steer function)."""
    from scipy.optimize import brentq

    from hydronet.timedomain.inputs import sine_with_dwell as swd
    model = SuspensionModel(load_circuit(CIRCUITS / "sd-14dof.toml"))
    manoeuvre = swd().for_vehicle(FourteenDOF(model))
    run = simulate(model, manoeuvre, speed=80 / 3.6, duration=6.0, dt=0.002)
    start = manoeuvre.marks["begin_steer"]
    bos = brentq(lambda s: abs(manoeuvre.steer(s)) * 18.0 - np.radians(5.0), start,
                 start + 0.2)
    assert 0.001 < bos - start < 0.05          # 5 degrees on a sine of about 270
    t, ay = run.time, run.outputs["lateral_acc"]
    sol = solve_ivp(lambda s, y: [np.interp(s, t, ay), y[0]], (bos, bos + 1.07), [0, 0],
                    rtol=1e-10, atol=1e-12, max_step=1e-3)
    assert run.metrics["lateral_displacement_m"] == pytest.approx(abs(sol.y[1, -1]), rel=2e-3)
    # not the earth-frame distance travelled sideways, nor from the commanded start
    y = run.channel("Y")
    assert run.metrics["lateral_displacement_m"] != pytest.approx(
        abs(np.interp(bos + 1.07, t, y) - np.interp(bos, t, y)), rel=0.005)


@pytest.mark.parametrize("engine", ["reference", "kernel"])
def test_relaxation_is_a_first_order_lag_over_the_relaxation_length(engine):
    """With the body moving at a fixed state (u, v, r), each tyre's lagged slip follows
    tan(alpha) (1 - exp(-|V_x| t / sigma)) from zero: its step response in closed form."""
    from hydronet.timedomain.kernel import Kernel
    sigma = 0.6
    vehicle = FourteenDOF(SuspensionModel(circuit(relaxation_length=sigma)))
    y0 = vehicle.initial_state(20.0)
    y0[4], y0[5] = 0.8, 0.05     # lateral velocity (m/s) and yaw rate (rad/s)
    u = np.zeros(N_INPUTS)
    u[0] = 0.02
    lag = slice(24 + vehicle.n_net, vehicle.size)
    kernel = Kernel(vehicle, "python") if engine == "kernel" else None

    def rates(t, z):
        y = y0.copy()
        y[lag] = z
        return (vehicle.evaluate(t, y, u)[0] if kernel is None else kernel.rhs(y, u))[lag]
    out = vehicle.evaluate(0.0, y0, u)[1]
    vxw = (y0[3] - vehicle.y * y0[5]) * np.cos(vehicle.steer_gain * u[0]) + (
        y0[4] + vehicle.x * y0[5]) * np.sin(vehicle.steer_gain * u[0])
    times = np.linspace(0, 0.2, 21)
    sol = solve_ivp(rates, (0, 0.2), np.zeros(4), t_eval=times, rtol=1e-10, atol=1e-12)
    want = np.tan(out["alpha"])[:, None] * (1 - np.exp(-np.abs(vxw)[:, None] * times / sigma))
    np.testing.assert_allclose(sol.y, want, rtol=1e-6, atol=1e-9)


def test_relaxation_delays_the_yaw_response_by_about_sigma_over_speed():
    """A step steer with a 0.5 m relaxation length: the yaw rate reaches half its steady
    value later than without, by 0.3-3 times sigma / u, and settles to the same value."""
    model = SuspensionModel(circuit())
    lagging = SuspensionModel(circuit(relaxation_length=0.5))
    runs = [simulate(m, step_steer(1.0, 0.5, 0.0), speed=20.0, duration=4.0, dt=0.001)
            for m in (model, lagging)]
    halves = []
    for run in runs:
        r = run.channel("r")
        halves.append(run.time[np.argmax(r >= r[-1] / 2)])
    delay = halves[1] - halves[0]
    assert 0.3 * 0.5 / 20 < delay < 3 * 0.5 / 20
    assert runs[1].channel("r")[-1] == pytest.approx(runs[0].channel("r")[-1], rel=1e-3)


BASE = load_circuit(CIRCUITS / "sd-14dof.toml")


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.floats(5.0, 300.0), st.floats(5.0, 300.0), st.floats(0.5, 2.5), st.floats(0.5, 2.5),
       st.floats(0.0, 0.6), st.floats(0.3, 1.2), st.floats(-300.0, 300.0))
def test_mass_matrix_is_the_kinetic_energys_hessian(m_f, m_r, a, b, h_s, h_g, i_xz):
    """For any vehicle the body's mass matrix is symmetric positive definite, and equals the
    Hessian of the kinetic energy of the sprung body and the four wheels (computed here from
    their velocities, each mass where it is)."""
    v = dataclasses.replace(BASE.vehicle, unsprung_mass_front=m_f, unsprung_mass_rear=m_r,
                            cg_to_front_axle=a, cg_to_rear_axle=b, cg_height=h_g,
                            cg_to_roll_axis=min(h_s, h_g), roll_yaw_product=i_xz)
    vehicle = FourteenDOF(SuspensionModel(dataclasses.replace(BASE, vehicle=v)))
    mm = vehicle.mass_matrix
    np.testing.assert_allclose(mm, mm.T)
    assert np.linalg.eigvalsh(mm).min() > 0
    # kinetic energy, quadratic in q' = (u, v, r, phi', theta'): sprung CG velocity
    # (u + h_g theta', v - h_s phi'), body rotation (phi', theta', r), wheels (u - y r, v + x r)
    hs = vehicle.h_s
    ms = v.sprung_mass
    hessian = np.zeros((5, 5))
    rows = [np.array([1, 0, 0, 0, v.cg_height]), np.array([0, 1, 0, -hs, 0])]
    for row in rows:
        hessian += ms * np.outer(row, row)
    inertia = np.zeros((5, 5))
    inertia[np.ix_([3, 4, 2], [3, 4, 2])] = [[v.roll_inertia, 0, -i_xz],
                                             [0, v.pitch_inertia, 0],
                                             [-i_xz, 0, v.yaw_inertia]]
    hessian += inertia
    for m_u, x, y in zip(vehicle.m_u, vehicle.x, vehicle.y):
        for row in (np.array([1, 0, -y, 0, 0]), np.array([0, 1, x, 0, 0])):
            hessian += m_u * np.outer(row, row)
    np.testing.assert_allclose(mm, hessian, rtol=1e-12, atol=1e-9)


def test_an_oversteering_car_has_a_negative_gradient_by_both_methods():
    """The CG moved rearwards (1.9 m behind the front axle, 0.95 m ahead of the rear):
    ISO 4138's gradient is negative, and fitted up to 0.1 g within 5 % of the bicycle
    model's (below the critical speed)."""
    from hydronet.timedomain.iso4138 import understeer
    c = circuit(cg_to_front_axle=1.9, cg_to_rear_axle=0.95)
    model = SuspensionModel(c)
    bicycle = np.degrees(bicycle_gradient(c.vehicle, FourteenDOF(model).tyre) * G)
    assert bicycle < -1.0
    speed = understeer(model, "constant-speed", speed=40 / 3.6, fit_max_g=0.1)
    assert speed.gradient_deg_g == pytest.approx(bicycle, rel=0.05)
    radius = understeer(model, "constant-radius", fit_max_g=0.1)
    assert radius.gradient_deg_g == pytest.approx(bicycle, rel=0.05)


def test_a_spin_out_beyond_the_limit_keeps_the_steps_before_it():
    """On a low-friction road (mu 0.4) the car spins out once the speed steps pass its limit:
    the steps before stay held, and the gradient is fitted from them."""
    from hydronet.timedomain.iso4138 import understeer
    result = understeer(SuspensionModel(circuit()), "constant-radius", mu=0.4)
    assert "spun out" in result.outcome
    held = [s for s in result.steps if s["held"]]
    assert len(held) >= 4 and not result.steps[-1]["held"]
    assert np.isfinite(result.gradient_deg_g) and 0.2 < result.limit_lateral_g < 0.4
