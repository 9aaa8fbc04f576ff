"""Nonlinear 14-DOF time domain: agreement with the linear model at small amplitude, the
thesis's fishhook and braking trends, and failures that keep their results."""
from __future__ import annotations

import numpy as np
import pytest

from hydronet import SuspensionModel, load_circuit, parse_circuit
from hydronet.linear.coupler import couple
from hydronet.linear.response import frequency_response
from hydronet.timedomain.simulate import (
    braking,
    fishhook,
    simulate,
    straight,
    warp_sine,
)

from .conftest import CIRCUITS


def model(name):
    return SuspensionModel(load_circuit(CIRCUITS / f"{name}.toml"))


@pytest.mark.parametrize("name", ["sd-14dof", "rpitis-half"])
def test_small_warp_sine_equals_the_linear_model(name):
    """A 1 mm, 2 Hz warp sine at 60 km/h: the steady tyre-load amplitude of the nonlinear
    model (gas law, valve tables, Magic Formula, gravity terms) within 2 % of the linear FRF
    of the 7-DOF body rolling about the roll axis (roll inertia I_x + m_s h_s^2): at speed the
    tyres' side forces hold the axles laterally at 2 Hz, so the 14-DOF's body rolls about its
    roll axis, not about its CG as the free 7-DOF body does (RPITIS-half's warp rolls the
    body: 8 % less tyre load than the free body's FRF)."""
    import dataclasses
    m = model(name)
    res = simulate(m, straight(), warp_sine(2.0, 0.001), speed=60 / 3.6, duration=5.0, dt=0.002)
    assert res.status == "ok"
    load = res.outputs["tyre_load"][res.time > 3.0, 0]
    amplitude = (load.max() - load.min()) / 2
    c = m.circuit
    v = c.vehicle
    held = dataclasses.replace(c, vehicle=dataclasses.replace(
        v, roll_inertia=v.roll_inertia + v.sprung_mass * v.cg_to_roll_axis ** 2))
    linear = frequency_response(couple(SuspensionModel(held)), np.array([2.0]), ["warp"],
                                ["tyre_load_FL"])
    assert amplitude == pytest.approx(0.001 * linear.magnitude("tyre_load_FL", "warp")[0],
                                      rel=0.02)


def test_fishhook_roll_ranking():
    """Thesis figure 5.6 at 60 km/h: RPITIS rolls least, ARB-half most."""
    roll = {n: simulate(model(n), fishhook(), speed=60 / 3.6, duration=6.0,
                        dt=0.01).metrics["max_roll_deg"]
            for n in ("rpitis-half", "arb-14dof", "arb-half")}
    assert roll["rpitis-half"] < roll["arb-14dof"] < roll["arb-half"]


def test_braking_pitch_ranking():
    """Thesis figure 5.8: SD-half pitches about twice as much as SD (we assert 1.5-2.5x),
    RPITIS least."""
    pitch = {n: simulate(model(n), braking(), speed=60 / 3.6, duration=4.0,
                         dt=0.01).metrics["max_pitch_deg"]
             for n in ("sd-14dof", "sd-half", "rpitis-half")}
    assert 1.5 < pitch["sd-half"] / pitch["sd-14dof"] < 2.5
    assert pitch["rpitis-half"] < pitch["sd-14dof"]


def test_straight_run_stays_at_rest():
    res = simulate(model("rpitis-half"), duration=1.0, dt=0.01)
    assert res.status == "ok"
    assert np.abs(res.channel("z")).max() < 1e-9 and np.abs(res.channel("phi")).max() < 1e-9
    assert res.channel("u")[-1] == pytest.approx(60 / 3.6, rel=1e-9)


def test_failure_names_the_component_and_keeps_results():
    """A tiny roll accumulator over a one-side bump: its circuit's pressure collapses; the
    run stops with a message naming the net or accumulator and the time, and keeps what it
    computed before."""
    text = (CIRCUITS / "rpitis-half-equal.toml").read_text().replace(
        "volume = 3.2e-4        # m^3, Table 5.1 V_r", "volume = 1.0e-6", 1)
    m = SuspensionModel(parse_circuit(text, "tiny.toml", folder=CIRCUITS))
    from hydronet.ride.roads import bump
    from hydronet.timedomain.simulate import profile
    res = simulate(m, straight(), profile(bump(0.08, 0.5, start=5.0, side="left")),
                   speed=5.0, duration=3.0, dt=0.01)
    assert res.status.startswith("stopped:")
    # the chamber net behind acc_A's valve cavitates first, or acc_A empties
    assert ("roll_FL_top cavitates" in res.status or "acc_A" in res.status
            or "integrator" in res.status), res.status
    assert 0 < res.time[-1] < 3.0 and len(res.time) == len(res.states)


def test_fishhook_speed_sweep_saturates():
    """Thesis figure 4.9 (Table 4.1 SUV with its bars), NHTSA fishhook: the peak lateral
    acceleration stops growing with speed once the tyres saturate (over 10 % from 30 to 40
    km/h, under 5 % from 70 to 80), the smallest tyre load falls with speed, below a fifth
    of its static value by 90 km/h, where the car spins out. (The thesis sees lift-off at 70
    km/h: see docs/validation.md.)"""
    m = {kmh: simulate(model("arb-14dof"), fishhook(), speed=kmh / 3.6, duration=6.0,
                       dt=0.01) for kmh in (30, 40, 50, 60, 70, 80, 90)}
    ay = {k: r.metrics["max_lateral_accel"] for k, r in m.items()}
    assert ay[40] / ay[30] > 1.1 and ay[80] / ay[70] < 1.05
    loads = [m[k].metrics["min_tyre_load"] for k in (30, 40, 50, 60, 70, 80, 90)]
    assert all(b < a for a, b in zip(loads, loads[1:]))
    assert loads[-1] < 0.2 * 4600 and not m[70].metrics["lift_off"]
    assert "spun out" in [kind for kind, _ in m[90].events]
    assert all(m[k].outcome == "completed" for k in (30, 40, 50, 60, 70))


def test_zero_warp_suspension_keeps_tyre_loads_under_slow_warp():
    """Thesis figure 6.8: under a 0.2 Hz, 0.05 m warp input ZWHPIS's tyre load variation is
    about a tenth of ARB's (we assert under 15 %); SD lies between."""
    var = {}
    for name in ("arb", "sd", "zwhpis"):
        m = SuspensionModel(load_circuit(CIRCUITS / f"{name}.toml", vehicle="suv-14dof"))
        res = simulate(m, straight(), warp_sine(0.2, 0.05), speed=1.0, duration=7.0, dt=0.01)
        var[name] = res.metrics["max_tyre_load_variation"]
    assert var["zwhpis"] < 0.15 * var["arb"] and var["zwhpis"] < var["sd"] < var["arb"]


def test_spring_table_bump_stop_and_damper_table():
    """A tabulated progressive spring and damper and a bump stop: linear analyses use the
    slopes at zero; in the time domain the stop limits travel over a big bump."""
    from hydronet import mode_stiffness
    from hydronet.ride.roads import bump
    from hydronet.timedomain.simulate import profile
    base = (CIRCUITS / "sd-14dof.toml").read_text()
    tables = base.replace("rate = 42e3", "deflection = [-0.1, 0.0, 0.05, 0.1]\n"
                          "force = [-4200, 0, 2100, 6300]", 1)
    tables = tables.replace("coefficient = 2500", "velocity = [-1.0, 0.0, 1.0]\n"
                            "force = [-3500, 0, 1500]", 1)
    stops = tables + ('\n[components.stops]\ntype = "bump_stop"\ncorners = ["FL", "FR", '
                      '"RL", "RR"]\nrate = 5e5\nbump_clearance = 0.04\n')
    m_tab = SuspensionModel(parse_circuit(tables, "tables.toml", folder=CIRCUITS))
    m_stop = SuspensionModel(parse_circuit(stops, "stops.toml", folder=CIRCUITS))
    assert mode_stiffness(m_tab).stiffness == pytest.approx(
        mode_stiffness(model("sd-14dof")).stiffness, rel=1e-12)
    assert mode_stiffness(m_tab).damping["bounce"] == pytest.approx(
        2 * 2500 + 2 * 2500, rel=1e-12)
    road = profile(bump(0.15, 1.0, start=3.0, side="both"))
    travel = {n: simulate(m, straight(), road, speed=3.0, duration=3.0, dt=0.005)
              .outputs["deflection"][:, 0].max() for n, m in (("tab", m_tab), ("stop", m_stop))}
    assert travel["stop"] < travel["tab"] and travel["tab"] > 0.04


def test_braking_to_rest_ends_the_run_without_reversing():
    """Brake torque opposes the wheels' spin; a run whose vehicle stops ends there."""
    res = simulate(model("sd-14dof"), braking(), speed=60 / 3.6, duration=6.0, dt=0.01)
    assert res.status == "ok" and res.outcome.startswith("came to rest at t = ")
    assert res.channel("u").min() > 0.4 and res.time[-1] < 6.0


def test_readme_fishhook_completes_and_rpitis_rolls_least():
    """The README's example: ARB-half and the tuned RPITIS-half both complete the NHTSA
    fishhook at 60 km/h (no spin-out, no lift-off), RPITIS-half rolling least."""
    runs = {n: simulate(model(n), fishhook(), speed=60 / 3.6, duration=10.0, dt=0.01)
            for n in ("arb-half", "rpitis-half")}
    for name, r in runs.items():
        assert r.status == "ok" and r.outcome == "completed", (name, r.outcome)
        assert r.time[-1] == pytest.approx(10.0)
    assert runs["rpitis-half"].metrics["max_roll_deg"] < runs["arb-half"].metrics["max_roll_deg"]


def test_tuned_rpitis_half_steers_like_arb_and_the_equal_split_oversteers():
    """Thesis 5.3.2 / figure 5.6: tuned by its cylinder sizes, RPITIS-half's yaw-rate history
    is within 10 % RMS of ARB's over the whole fishhook and it rolls less; the equal split
    (rpitis-half-equal) oversteers: over twice ARB's body sideslip, 20 % off its yaw rate."""
    runs = {n: simulate(model(n), fishhook(), speed=60 / 3.6, duration=6.0, dt=0.01)
            for n in ("arb-14dof", "rpitis-half", "rpitis-half-equal")}
    ref = runs["arb-14dof"].channel("r")

    def mismatch(name):
        r = runs[name].channel("r")
        return np.sqrt(np.mean((r - ref) ** 2) / np.mean(ref ** 2))
    assert all(r.outcome == "completed" for r in runs.values())
    assert mismatch("rpitis-half") < 0.10
    assert runs["rpitis-half"].metrics["max_roll_deg"] < runs["arb-14dof"].metrics["max_roll_deg"]
    assert mismatch("rpitis-half-equal") > 0.2
    assert (runs["rpitis-half-equal"].metrics["max_sideslip_deg"]
            > 2 * runs["arb-14dof"].metrics["max_sideslip_deg"])


def test_braking_comes_to_rest_as_an_outcome():
    res = simulate(model("sd-14dof"), braking(), speed=60 / 3.6, duration=6.0, dt=0.01)
    assert res.status == "ok" and res.outcome.startswith("came to rest at t = ")
    assert [k for k, _ in res.events] == ["rest"]


def test_random_road_rolls_the_car():
    """Coherent ISO 8608 tracks excite roll (identical tracks cannot)."""
    from hydronet.ride.roads import iso8608
    from hydronet.timedomain.simulate import profile
    rolls = {}
    for tracks in ("coherent", "identical"):
        road = profile(iso8608("C", length=200, seed=2, tracks=tracks, track_width=1.15))
        rolls[tracks] = simulate(model("sd-14dof"), straight(), road, speed=60 / 3.6,
                                 duration=4.0, dt=0.01).metrics["max_roll_deg"]
    assert rolls["coherent"] > 0.2 and rolls["identical"] < 1e-6


@pytest.mark.parametrize("name", ["sd-14dof", "arb-14dof", "zwhpis"])
def test_standstill_rig_run_equals_a_slow_one(name):
    """A four-post rig at standstill (speed 0, slips regularised) gives the metrics of the same
    run at 0.5 m/s within 2 % (or to 1e-6 of their scale where they are nil)."""
    from hydronet.timedomain.simulate import four_post
    m = model(name)
    for road in (warp_sine(0.2, 0.05), four_post("7.3")):
        still = simulate(m, road=road, speed=0.0, duration=6.0, dt=0.01)
        slow = simulate(m, road=road, speed=0.5, duration=6.0, dt=0.01)
        assert still.status == "ok" and still.outcome == "completed"
        for key in ("max_roll_deg", "max_tyre_load_variation", "min_tyre_load"):
            a, b = still.metrics[key], slow.metrics[key]
            scale = {"max_roll_deg": 1.0, "max_tyre_load_variation": 1e3,
                     "min_tyre_load": 1e3}[key]
            assert abs(a - b) <= 0.02 * abs(b) + 1e-6 * scale, (key, a, b)


def test_a_profile_road_at_standstill_is_refused():
    from hydronet.ride.roads import iso8608
    from hydronet.timedomain.simulate import profile
    with pytest.raises(ValueError, match="standstill"):
        simulate(model("sd-14dof"), road=profile(iso8608("C", length=50)), speed=0.0,
                 duration=1.0)


def test_sine_with_dwell_steer_and_its_fmvss_metrics():
    """FMVSS 126's sine with dwell: 0.7 Hz, the second peak held 0.5 s, completion of steer at
    start + 3/(4 f) + 0.5 + 1/(4 f); the yaw-rate ratios are the yaw rate 1.0 s and 1.75 s
    after it over the peak yaw rate of the second lobe, computed here by hand."""
    from hydronet.timedomain.simulate import sine_with_dwell
    man = sine_with_dwell(100.0, ratio=20.0)
    a = np.radians(100.0) / 20.0
    end = 1.0 + 3 / 2.8 + 0.5 + 1 / 2.8
    assert man.marks["end_steer"] == pytest.approx(end)
    assert man.steer(1.0 + 1 / 2.8) == pytest.approx(a)            # first peak
    assert man.steer(1.0 + 3 / 2.8 + 0.25) == pytest.approx(-a)     # held at the second
    assert man.steer(end + 0.01) == 0.0 and man.steer(0.5) == 0.0
    res = simulate(model("arb-14dof"), man, speed=80 / 3.6, duration=end + 2.0, dt=0.005)
    m = res.metrics
    from scipy.signal import find_peaks
    r, t = res.channel("r"), res.time
    lobe = (t >= man.marks["reverse"]) & (t <= end + 1.0)
    # the first local peak after the steer changes sign; the second lobe turns right
    first = find_peaks(-r[lobe], height=0.0)[0][0]
    peak = r[lobe][first]
    assert m["yaw_rate_ratio_1s"] == pytest.approx(np.interp(end + 1.0, t, r) / peak, rel=1e-9)
    assert m["yaw_rate_ratio_1_75s"] == pytest.approx(np.interp(end + 1.75, t, r) / peak,
                                                      rel=1e-9)
    # S7.11: the double integral of the CG's lateral acceleration from the beginning of steer,
    # where the handwheel (100 sin(2 pi 0.7 (t - 1)) degrees) reaches 5 degrees
    # (tests/test_steady_state.py checks it against an independent integration), not the
    # earth-frame Y travelled, which differs by a few per cent
    from hydronet.timedomain.simulate import lateral_displacement
    bos = 1.0 + np.arcsin(5.0 / 100.0) / (2 * np.pi * 0.7)
    assert m["lateral_displacement_m"] == pytest.approx(
        lateral_displacement(t, res.outputs["lateral_acc"], bos, bos + 1.07), rel=1e-6)
    earth = abs(np.interp(bos + 1.07, t, res.channel("Y")) - np.interp(bos, t, res.channel("Y")))
    assert m["lateral_displacement_m"] != pytest.approx(earth, rel=0.005)


def test_constant_radius_holds_the_circle_and_the_speed():
    """The closed-loop driver on a 60 m circle at 40 km/h: the steady state's radius within
    1 % of the circle, its speed within 0.5 % of the entry speed, and its lateral
    acceleration u^2 / R (within 2 %)."""
    from hydronet.timedomain.simulate import constant_radius
    speed = 40 / 3.6
    res = simulate(model("sd-14dof"), constant_radius(60.0), speed=speed, duration=12.0,
                   dt=0.01)
    m = res.metrics
    assert m["steady_radius_m"] == pytest.approx(60.0, rel=0.01)
    assert m["steady_speed_kmh"] == pytest.approx(40.0, rel=0.005)
    assert m["steady_lateral_acc_g"] == pytest.approx(speed ** 2 / 60.0 / 9.81, rel=0.02)
    assert "understeer_gradient_deg_g" not in m   # a secant is no ISO 4138 gradient


def test_a_run_whose_state_overflows_is_a_fault_not_ok(tmp_path):
    """A tyre file that makes the forces overflow ends the run as a fault (status stopped),
    never as an ok run of NaN metrics."""
    from importlib import resources

    from hydronet.errors import HydronetError
    from hydronet.timedomain.tir import TirTyre
    text = (resources.files("hydronet.circuit") / "vehicles" / "bakker-1987-mf61.tir").read_text()
    (tmp_path / "huge.tir").write_text(text.replace("LMUY                     = 1",
                                                    "LMUY                     = 1e300", 1))
    tyre = TirTyre(tmp_path / "huge.tir")
    try:
        res = simulate(model("arb-14dof"), fishhook(), speed=60 / 3.6, duration=3.0, dt=0.01,
                       tyre=tyre)
    except HydronetError:
        return  # refused before the run: as good
    assert res.status != "ok" or np.all(np.isfinite(res.states))


def test_steering_at_standstill_is_refused():
    from hydronet.timedomain.simulate import sine_with_dwell
    for man in (fishhook(), sine_with_dwell()):
        with pytest.raises(ValueError, match="needs the car moving"):
            simulate(model("sd-14dof"), man, speed=0.0, duration=2.0)
