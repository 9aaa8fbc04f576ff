"""The compiled integrator (the fast extra): for every shipped circuit that drives the 14-DOF
vehicle and every manoeuvre, its run at rtol 1e-6 equals LSODA's (the generated kernel
under odeint, itself equal to the numpy reference to 1e-9 per call; run a hundred times
tighter) within the integration tolerance:
peak roll within 1e-4 deg, every metric within 1e-4 relative (or 1e-4 of its scale); its
events end a run where LSODA's do; its input table is exact for piecewise-linear inputs;
and a batch equals its runs one at a time."""
from __future__ import annotations

import numpy as np

import pytest

from hydronet import SuspensionModel, load_circuit, parse_circuit
from hydronet.ride.roads import bump, iso8608
from hydronet.timedomain.inputs import (
    braking,
    constant_radius,
    fishhook,
    profile,
    sine_with_dwell,
    straight,
    warp_sine,
)
from hydronet.timedomain.kernel import numba_available
from hydronet.timedomain.simulate import simulate
from hydronet.timedomain.vehicle14 import N_INPUTS

from .conftest import CIRCUITS

pytestmark = pytest.mark.skipif(not numba_available(),
                                reason="numba (the fast extra) not installed")

DRIVEN = ("arb-14dof", "arb-half", "rpitis-half", "rpitis-half-equal", "rpitis", "sd-14dof",
          "sd-half")
"""The shipped circuits whose vehicle has the handling fields."""

MANOEUVRES = {
    "fishhook": lambda: (fishhook(), None, 60 / 3.6, 8.0),
    "braking": lambda: (braking(), None, 60 / 3.6, 4.0),
    "sine with dwell": lambda: (sine_with_dwell(), None, 80 / 3.6, 5.0),
    "constant radius": lambda: (constant_radius(), None, 10.0, 4.0),
    "bump": lambda: (straight(), profile(bump(0.08, 0.5, start=5.0, side="left")), 10.0, 2.5),
    "iso8608": lambda: (straight(), profile(iso8608("C", length=150.0, dx=0.05, seed=1,
                                                    waves=400)), 60 / 3.6, 5.0),
    "warp sine at standstill": lambda: (straight(), warp_sine(0.5, 0.03), 0.0, 3.0),
}


def model(name: str) -> SuspensionModel:
    return SuspensionModel(load_circuit(CIRCUITS / f"{name}.toml"))


def run(m, engine, manoeuvre, road, speed, duration, rtol_reference=None, **kw):
    """A run at rtol 1e-6 (the reference LSODA run at ``rtol_reference`` when given: a
    hundred times tighter, so that the comparison measures the compiled run's own error,
    not the sum of two errors of one size, which on a rough road is about 1e-4)."""
    return simulate(m, manoeuvre, road, speed=speed, duration=duration, dt=0.01,
                    rtol=rtol_reference or 1e-6, engine=engine, **kw)


def assert_same_run(fast, slow, what):
    assert fast.status == slow.status, what
    assert fast.outcome.split(" at t = ")[0] == slow.outcome.split(" at t = ")[0], what
    assert len(fast.time) == len(slow.time), what
    # 1e-4 deg; 3e-4 deg where a wheel leaves the road (the tyre load's clamp at zero is a
    # kink of the right-hand side that no step ends on: RPITIS-half-equal over the bump,
    # whose front-left wheel lifts four times, is 2.1e-4 deg off at rtol 1e-6 and converges
    # to the reference at 1e-8)
    lifted = fast.outcome.startswith("wheel lift-off")
    assert abs(fast.metrics["max_roll_deg"] - slow.metrics["max_roll_deg"]) < (
        3e-4 if lifted else 1e-4), what
    for key, value in slow.metrics.items():
        other = fast.metrics[key]
        if isinstance(value, (bool, str)) or value is None:
            assert other == value, (what, key)
            continue
        # 1e-4 relative (2e-4 with lift-off); a metric that is zero up to rounding (the lateral acceleration of a
        # straight run) within 1e-6 of its unit (0.01 N for forces)
        floor = 1e-2 if "tyre_load" in key else 1e-6
        rel = 2e-4 if lifted else 1e-4
        if lifted and key.endswith("_m"):
            floor = 1e-5   # 10 um of drift after the wheel's impacts
        assert abs(other - value) <= rel * abs(value) + floor, (what, key, other, value)


@pytest.mark.parametrize("name", DRIVEN)
@pytest.mark.parametrize("case", list(MANOEUVRES))
def test_compiled_run_equals_lsoda(name, case):
    manoeuvre, road, speed, duration = MANOEUVRES[case]()
    m = model(name)
    fast = run(m, "numba", manoeuvre, road, speed, duration)
    slow = run(m, "python", manoeuvre, road, speed, duration, rtol_reference=1e-8)
    assert fast.work["integrator"].startswith("compiled")
    assert_same_run(fast, slow, f"{name}, {case}")


@pytest.mark.parametrize("road", ["bump", "iso8608"])
def test_tyre_damping_and_relaxation_agree_across_engines(road):
    """A vehicle with tyre damping (road rates as inputs: the compiled loop's span slopes,
    LSODA's central differences), relaxation and roll centres over a bump and a rough road:
    the compiled run equals the LSODA run, and the damping lowers the tyre-load variation."""
    import dataclasses
    base = load_circuit(CIRCUITS / "sd-14dof.toml")
    fields = dict(tyre_damping=800.0, relaxation_length=0.4, roll_centre_height_front=0.08,
                  roll_centre_height_rear=0.12, cg_to_roll_axis=None)
    m = SuspensionModel(dataclasses.replace(base, vehicle=dataclasses.replace(base.vehicle,
                                                                              **fields)))
    manoeuvre, profile_road, speed, duration = MANOEUVRES[road]()
    fast = run(m, "numba", manoeuvre, profile_road, speed, duration)
    slow = run(m, "python", manoeuvre, profile_road, speed, duration, rtol_reference=1e-8)
    assert_same_run(fast, slow, f"damped tyres, {road}")
    undamped = run(model("sd-14dof"), "numba", manoeuvre, profile_road, speed, duration)
    assert (fast.metrics["max_tyre_load_variation"]
            < undamped.metrics["max_tyre_load_variation"])


def test_compiled_run_equals_the_numpy_reference():
    """Once against the readable numpy reference itself (slow: 4x real time)."""
    m = model("rpitis-half")
    fast = run(m, "numba", fishhook(), None, 60 / 3.6, 6.0)
    ref = run(m, "reference", fishhook(), None, 60 / 3.6, 6.0)
    assert_same_run(fast, ref, "rpitis-half fishhook against the reference")
    assert np.abs(np.degrees(fast.channel("phi") - ref.channel("phi"))).max() < 1e-4


def test_the_stiff_method_alone_equals_lsoda():
    """ROS34PW2 throughout (the method the run hands over to when it turns stiff)."""
    from hydronet.timedomain import integrator
    from hydronet.timedomain.kernel import Kernel
    from hydronet.timedomain.vehicle14 import FourteenDOF
    m = model("rpitis-half")
    slow = run(m, "python", fishhook(), None, 60 / 3.6, 6.0)
    vehicle = FourteenDOF(m)
    kernel = Kernel(vehicle, "numba")
    manoeuvre = fishhook().for_vehicle(vehicle)
    steer = manoeuvre.steer

    def inputs(t):
        u = np.zeros(N_INPUTS)
        u[0] = steer(t)
        return u
    from hydronet.timedomain.inputs import flat
    tu, table, kinks = integrator.input_table(inputs, manoeuvre, flat(), 60 / 3.6, 2.8, 6.0)
    atol = np.full(vehicle.size, 1e-9)
    atol[24:] = 1.0
    time, states, code, work = integrator.run(kernel, vehicle, vehicle.initial_state(60 / 3.6),
                                              tu, table, kinks, slow.time, 1e-6, atol, 0.5,
                                              np.pi / 4, method="rosw")
    assert code == 0 and work["stiff_from"] == 0.0
    assert np.abs(np.degrees(states[:, 8] - slow.states[:, 8])).max() < 1e-4


def test_braking_to_rest_stops_where_lsoda_stops():
    """An outcome that ends the run (at rest) is found inside the compiled loop at the
    same sample."""
    fast = run(model("sd-14dof"), "numba", braking(), None, 60 / 3.6, 6.0)
    slow = run(model("sd-14dof"), "python", braking(), None, 60 / 3.6, 6.0)
    assert fast.outcome.startswith("came to rest at t = ") and fast.outcome == slow.outcome
    assert len(fast.time) == len(slow.time) < 600


def test_a_fault_stops_the_compiled_run_as_it_stops_lsoda():
    """A tiny roll accumulator over a bump: both runs stop naming the same accumulator within
    a few samples and keep their samples (LSODA gives up as the gas empties, with the
    samples so far; the compiled run reaches the empty gas itself and names it)."""
    text = (CIRCUITS / "rpitis-half-equal.toml").read_text().replace(
        "volume = 3.2e-4        # m^3, Table 5.1 V_r", "volume = 1.0e-6", 1)
    m = SuspensionModel(parse_circuit(text, "tiny.toml", folder=CIRCUITS))
    road = profile(bump(0.08, 0.5, start=5.0, side="left"))
    fast = run(m, "numba", straight(), road, 5.0, 3.0)
    slow = run(m, "python", straight(), road, 5.0, 3.0)
    assert fast.status.startswith("stopped:") and slow.status.startswith("stopped:")
    assert "acc_A" in fast.status, fast.status
    assert "integrator failed" in slow.status or "acc_A" in slow.status, slow.status
    # the compiled run reaches the empty gas; LSODA gives up a few samples before it
    assert len(slow.time) <= len(fast.time) <= len(slow.time) + 5 and fast.time[-1] < 3.0


def test_input_table_is_exact_for_piecewise_linear_inputs():
    from hydronet.timedomain.inputs import flat
    from hydronet.timedomain.integrator import input_table
    man = fishhook(200.0)
    rng = np.random.default_rng(3)

    def inputs(t):
        u = np.zeros(N_INPUTS)
        u[0] = man.steer(t)
        return u
    tu, table, _ = input_table(inputs, man, flat(), 16.0, 2.8, 8.0)
    assert len(tu) < 30   # the break points alone
    for t in rng.uniform(0, 8.0, 200):
        assert np.interp(t, tu, table[:, 0]) == pytest.approx(man.steer(t), abs=1e-12)
    road = bump(0.08, 0.5, start=5.0, side="left")
    tu, table, _ = input_table(lambda t: np.concatenate([np.zeros(9), road.wheel_inputs(
        np.array([t]), 10.0, 2.8)[0], np.zeros(N_INPUTS - 13)]), straight(), profile(road),
        10.0, 2.8, 2.0)
    for t in rng.uniform(0, 2.0, 200):
        exact = road.wheel_inputs(np.array([t]), 10.0, 2.8)[0]
        assert np.allclose([np.interp(t, tu, table[:, 9 + j]) for j in range(4)], exact,
                           atol=1e-12)


def test_batch_equals_runs_one_at_a_time():
    from hydronet.timedomain.batch import simulate_batch
    base = load_circuit(CIRCUITS / "rpitis-half.toml")
    from hydronet.circuit.parameters import with_parameters
    circuit = with_parameters(base, {"acc_A.volume": np.array([5e-4, 7.2e-4, 9e-4]),
                                     "acc_B.volume": np.array([5e-4, 7.2e-4, 9e-4])})
    runs = simulate_batch(SuspensionModel(circuit), fishhook(), speed=60 / 3.6, duration=4.0,
                          dt=0.01)
    from hydronet.circuit.parameters import design
    for i, res in enumerate(runs):
        one = simulate(SuspensionModel(design(circuit, i)), fishhook(), speed=60 / 3.6,
                       duration=4.0, dt=0.01, engine="numba")
        assert res.status == one.status
        assert np.array_equal(res.states, one.states)
        assert res.metrics["max_roll_deg"] == one.metrics["max_roll_deg"]
    rolls = [r.metrics["max_roll_deg"] for r in runs]
    assert rolls[0] < rolls[1] < rolls[2]   # larger roll accumulators: softer roll
