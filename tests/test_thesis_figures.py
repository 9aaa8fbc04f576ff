"""The explanations of docs/validation.md's "Thesis figures, one by one", as trends.

The single-side bump (thesis 5.3.2, figures 5.11-5.12): the linear 7-DOF rolls RPITIS-half as
much as ARB and damps its roll mode most, so neither a low roll damping nor a low roll
frequency makes the nonlinear RPITIS-half roll most; its ride valves' blow-off does (the left
wheels hop on undamped, leaving the ground several times). Figure 4.9: NHTSA's 6.5 A does not
lift a wheel at 70 km/h; a larger amplitude lifts one at 70 km/h and not at 60 km/h.
(``examples/thesis_figures.py`` prints the numbers.)
"""
import re

import numpy as np
import pytest
from scipy.signal import lsim

import hydronet
from hydronet.circuit.parameters import with_parameters
from hydronet.linear.coupler import couple
from hydronet.linear.modal import modal_analysis
from hydronet.ride.roads import bump
from hydronet.timedomain.inputs import NHTSA_FACTOR, nhtsa_angle
from hydronet.timedomain.simulate import fishhook, profile, simulate, straight
from hydronet.timedomain.vehicle14 import FourteenDOF

from .conftest import CIRCUITS

H, LENGTH, SPEED, START = 0.08, 0.5, 5.0, 2.0  # thesis 5.3.2: m, m, m/s; bump at 2 m


def model(name):
    return hydronet.SuspensionModel(hydronet.load_circuit(CIRCUITS / f"{name}.toml"))


def linear_peak_roll(name):
    """Peak roll (deg) of the linear 7-DOF over the left-side bump, rear wheel delayed."""
    m = model(name)
    system = couple(m).select(["road_FL", "road_RL"], ["roll"])
    t = np.arange(0.0, 5.0, 0.001)
    delay = m.circuit.vehicle.wheelbase / SPEED

    def pulse(s):
        return np.where((s >= 0) & (s <= LENGTH / SPEED),
                        H / 2 * (1 - np.cos(2 * np.pi * s * SPEED / LENGTH)), 0.0)
    u = np.stack([pulse(t - START / SPEED), pulse(t - START / SPEED - delay)], axis=1)
    return np.degrees(np.abs(lsim(system.to_scipy(), u, t)[1])).max()


def bump_run(m, height=H):
    return simulate(m, straight(), profile(bump(height, LENGTH, start=START, side="left")),
                    speed=SPEED, duration=2.5, dt=0.002)


def peak_roll(run):
    return np.degrees(np.abs(run.channel("phi"))).max()


def lift_offs(load):
    off = load <= 0.0
    return int(np.count_nonzero(off[1:] & ~off[:-1]) + off[0])


def roll_mode(name):
    return next(m for m in modal_analysis(couple(model(name))).modes if m.name == "body roll")


def test_rpitis_roll_mode_is_the_best_damped_and_the_stiffest():
    modes = {n: roll_mode(n) for n in ("sd-14dof", "arb-14dof", "arb-half", "rpitis-half")}
    zeta = {n: m.damping_ratio for n, m in modes.items()}
    assert zeta["rpitis-half"] > 1.5 * zeta["arb-14dof"]
    assert zeta["rpitis-half"] > max(zeta["sd-14dof"], zeta["arb-half"])
    assert zeta["arb-14dof"] < zeta["arb-half"] < zeta["sd-14dof"]  # stiffer bars, less damped
    freq = {n: m.frequency_hz for n, m in modes.items()}
    assert freq["rpitis-half"] == max(freq.values())


def test_linear_bump_roll_rpitis_like_arb_sd_least():
    peak = {n: linear_peak_roll(n) for n in ("sd-14dof", "arb-14dof", "rpitis-half")}
    assert peak["sd-14dof"] < 0.8 * min(peak["arb-14dof"], peak["rpitis-half"])
    assert abs(peak["rpitis-half"] / peak["arb-14dof"] - 1) < 0.15


def _linear_ride_valves(scale):
    """RPITIS-half with ride valves at their low-flow resistance (no blow-off) and its roll
    accumulators at ``scale`` times the pressures and gas volume (same gamma p / V)."""
    text = (CIRCUITS / "rpitis-half.toml").read_text()

    def linear(match):
        flow = [float(x) for x in match.group(2).split(",")]
        drop = [float(x) for x in match.group(3).split(",")]
        i = flow.index(0.0) + 1
        return f'{match.group(1)}model = "linear"\nresistance = {drop[i] / flow[i]!r}\n'
    text, n = re.subn(r'(\[components\.ride_\w+\]\ntype = "valve"\n)model = "table".*\n'
                      r'flow = \[([^\]]*)\].*\npressure_drop = \[([^\]]*)\].*\n', linear, text)
    assert n == 4
    circuit = hydronet.parse_circuit(text, folder=CIRCUITS)
    values = {f"{a}.{p}": circuit.components[a].values[p] * scale
              for a in ("acc_A", "acc_B") for p in ("volume", "precharge", "working_pressure")}
    return hydronet.SuspensionModel(with_parameters(circuit, values))


def test_rpitis_bump_roll_comes_from_the_ride_valves_blow_off():
    shipped = model("rpitis-half")
    big, small = bump_run(shipped), bump_run(shipped, 0.002)
    linear = linear_peak_roll("rpitis-half")
    # small amplitude: the nonlinear model is the linear one
    assert abs(peak_roll(small) * H / 0.002 / linear - 1) < 0.15
    # 8 cm: over 1.5 times the linear roll, the FL wheel leaving the ground again and again
    assert peak_roll(big) > 1.5 * linear
    assert lift_offs(big.outputs["tyre_load"][:, 0]) >= 3
    arb = bump_run(model("arb-14dof"))
    assert peak_roll(big) > 1.5 * peak_roll(arb)
    assert lift_offs(arb.outputs["tyre_load"][:, 0]) == 1
    # ride valves without blow-off (room above vapour pressure from 3x the pressure)
    stiff = _linear_ride_valves(3.0)
    assert hydronet.mode_stiffness(stiff).stiffness["roll"] == pytest.approx(
        hydronet.mode_stiffness(shipped).stiffness["roll"], rel=1e-6)
    fixed = bump_run(stiff)
    assert fixed.status == "ok"
    assert peak_roll(fixed) < 0.7 * peak_roll(big)
    assert peak_roll(fixed) < 1.4 * peak_roll(arb)
    assert lift_offs(fixed.outputs["tyre_load"][:, 0]) == 1
    # and at the shipped 2 MPa they pull the top chamber below vapour pressure
    assert "cavitates" in bump_run(_linear_ride_valves(1.0)).status


def test_fishhook_amplitude_that_lifts_off_at_70_not_60_kmh():
    m = model("arb-14dof")
    a = np.degrees(nhtsa_angle(FourteenDOF(m))) * 18.0  # NHTSA's A, handwheel degrees

    def lifts(amp, kmh):
        return "lift-off" in simulate(m, fishhook(amp), speed=kmh / 3.6, duration=6.0,
                                      dt=0.01).outcome
    assert not lifts(NHTSA_FACTOR * a, 70)  # the thesis's 70 km/h needs more than 6.5 A
    window = [k for k in np.arange(7.0, 15.5, 0.5) if lifts(k * a, 70) and not lifts(k * a, 60)]
    assert window, "no amplitude from 7 A to 15 A lifts off at 70 km/h and not at 60 km/h"
