"""hydronet's 14-DOF with roll centres against an outside model: CommonRoad's multi-body
model (``commonroad-vehicle-models``, the ``crosscheck`` extra; skipped without it), issue 22.

The Table 4.1 SUV (``sd-14dof``, roll centres 0 or 0.08 / 0.15 m) is mapped into CommonRoad's
parameters by ``tests/commonroad_adapter.py``, and hydronet runs on CommonRoad's own tyre
curve (its pure lateral Magic Formula written in hydronet's 1987 form, equal to 4e-7), so the
comparisons below test the bodies, suspensions and links. The two models still differ where
their authors chose differently; each test says where, and how much that is:

- CommonRoad takes the moment of the body's springs on each axle with the arms of the
  untilted body (``sumL_uf``), leaving out ``(F_SL + F_SR) (R_w - h_ra) sin(phi)``: its lateral
  load transfer is short of the whole vehicle's moment balance by ``m_s g phi (R_w - h_ra) /
  T`` (6 to 13 % on this soft car), and its axles roll less, so the body does (1 to 2 %).
  The adapter's ``consistent`` run adds that moment back.
- CommonRoad's slip angles take the sprung CG's side velocity, which the body's roll rate
  swings by ``(h_s - h_ra) phi'`` over the axles; hydronet's (and the contact patches') do
  not. Nothing in a steady turn, but in the fishhook it damps the roll-sideslip oscillation
  and cuts the lateral acceleration's overshoot. The adapter's ``axle_slip`` run takes the
  axles' side velocities instead.
- Otherwise: CommonRoad's joints are compliant (its BMW's 175 kN/m), its yaw puts the whole
  mass at the sprung CG, its trigonometry is exact where hydronet's body uses small angles.
"""
from __future__ import annotations

import functools

import numpy as np
import pytest

from hydronet import SuspensionModel, load_circuit
from hydronet.timedomain.inputs import fishhook, nhtsa_angle
from hydronet.timedomain.simulate import simulate as hydronet_run
from hydronet.timedomain.vehicle14 import FourteenDOF

from . import commonroad_adapter as cra
from .conftest import CIRCUITS

pytest.importorskip("vehiclemodels")

G = 9.81
SPEED = 60 / 3.6
STEER_DEG = 2.0          # road wheel: 0.34 g, 6 deg of roll on the soft SD car
ROLL_CENTRES = {"ground": (0.0, 0.0), "raised": (0.08, 0.15)}


@functools.cache
def car(roll_centres):
    """The sd-14dof circuit with these roll centres, its CommonRoad parameters and tyre."""
    c = cra.with_roll_centres(load_circuit(CIRCUITS / "sd-14dof.toml"), *roll_centres)
    p = cra.parameters(c)
    return c, p, cra.matching_tyre(p)


@functools.cache
def turn(roll_centres, which):
    """A steady turn at STEER_DEG: ``hydronet``, ``commonroad`` or ``consistent``."""
    c, p, tyre = car(roll_centres)
    if which == "hydronet":
        return cra.hydronet_steady(c, tyre, STEER_DEG, SPEED)
    return cra.commonroad_steady(p, STEER_DEG, SPEED, consistent=which == "consistent")


def test_the_matching_tyre_is_commonroads_lateral_curve():
    """hydronet's 1987-form set reproduces CommonRoad's pure lateral force (zero camber)."""
    from vehiclemodels.utils.tire_model import formula_lateral
    _, p, tyre = car(ROLL_CENTRES["raised"])
    for fz in (1500.0, 4800.0, 9000.0):
        for alpha in (0.002, 0.02, 0.1, 0.4):
            want = formula_lateral(-alpha, 0.0, fz, p.tire)[0]   # SAE: its slip is -alpha
            assert float(tyre.pure_fy(alpha, fz)) == pytest.approx(want, rel=1e-6)


def test_the_mapped_vehicle_has_hydronets_static_loads_and_roll_stiffness():
    """The shared quantities arrive: CommonRoad's static tyre loads are hydronet's, and its
    springs give hydronet's axle roll stiffness ``k t^2 / 2``."""
    from vehiclemodels.vehicle_dynamics_mb import vehicle_dynamics_mb
    c, p, _ = car(ROLL_CENTRES["raised"])
    x = cra.equilibrium(p, SPEED)
    np.testing.assert_allclose(cra.tyre_loads(np.array(x)[:, None], p)[:, 0],
                               FourteenDOF(SuspensionModel(c)).fz_static, rtol=1e-9)
    rates = vehicle_dynamics_mb(list(x), [0.0, 0.0], p)
    # at rest on its springs: no heave, roll or axle acceleration (its tyre's longitudinal
    # force at zero slip, -2.5 % of the load from p_hx1 and p_vx1, pitches it a little until
    # the wheels find their free-rolling slip)
    assert max(abs(rates[k]) for k in (7, 12, 14, 15, 17, 19, 20, 22)) < 1e-9
    for k, t, axle in ((p.K_sf, p.T_f, "front"), (p.K_sr, p.T_r, "rear")):
        assert k * t ** 2 / 2 == pytest.approx(cra.suspension(c).spring[axle] * t ** 2 / 2)


@pytest.mark.parametrize("name", ROLL_CENTRES)
def test_steady_roll_gradient_agrees(name):
    """Roll per g at 0.34 g: CommonRoad as published within 3 % (low: its axles roll less,
    the missing spring-tilt moment), and within 1 % once that moment is added (the rest is
    its exact trigonometry at 6 deg of roll against hydronet's small angles)."""
    ours = turn(ROLL_CENTRES[name], "hydronet").roll_gradient()
    theirs = turn(ROLL_CENTRES[name], "commonroad").roll_gradient()
    fixed = turn(ROLL_CENTRES[name], "consistent").roll_gradient()
    assert theirs == pytest.approx(ours, rel=0.03)
    assert theirs < ours
    assert fixed == pytest.approx(ours, rel=0.01)


@pytest.mark.parametrize("name", ROLL_CENTRES)
def test_steady_lateral_load_transfer_per_axle_agrees(name):
    """Each axle's load transfer per g: CommonRoad's plus the moment it leaves out
    (``m_s g phi (R_w - h_ra) / T``, shared by the static axle loads) is hydronet's within
    1.5 %; with the moment in its equations, within 1 %. The front/rear split agrees within
    1.2 points as published and 0.3 points with the moment (the rest: CommonRoad's yaw with
    the whole mass at the sprung CG, its compliant joints)."""
    _, p, _ = car(ROLL_CENTRES[name])
    ours, theirs, fixed = (turn(ROLL_CENTRES[name], w)
                           for w in ("hydronet", "commonroad", "consistent"))
    wheelbase = p.a + p.b
    missing = {"front": p.m_s * G * p.b / wheelbase * (p.R_w - p.h_raf) / p.T_f,
               "rear": p.m_s * G * p.a / wheelbase * (p.R_w - p.h_rar) / p.T_r}
    for axle in ("front", "rear"):
        roll_per_g = theirs.phi / (theirs.ay / G)
        assert theirs.transfer()[axle] + missing[axle] * roll_per_g == pytest.approx(
            ours.transfer()[axle], rel=0.015)
        assert fixed.transfer()[axle] == pytest.approx(ours.transfer()[axle], rel=0.01)
    assert abs(theirs.front_share() - ours.front_share()) < 0.012
    assert abs(fixed.front_share() - ours.front_share()) < 0.003


def test_without_roll_centres_hydronet_lacks_the_links_share():
    """The thesis's model (no roll centres, roll axis ``cg_to_roll_axis`` = 0.4 m below the
    CG) against CommonRoad with its joints on that axis (0.25 m): CommonRoad transfers each
    axle's ``Fy_axle h_ra / T`` more (the side forces reach the body through the links), which
    the thesis's model leaves out, within 5 %, and its body rolls more by its axles' extra
    roll."""
    c, p, tyre = car((None, None))
    ours = cra.hydronet_steady(c, tyre, STEER_DEG, SPEED)
    theirs = cra.commonroad_steady(p, STEER_DEG, SPEED, consistent=True)
    per_g = ours.ay / G
    for axle, side, h, t in (("front", ours.fy[0], p.h_raf, p.T_f),
                             ("rear", ours.fy[1], p.h_rar, p.T_r)):
        links = side * h / t / per_g
        extra = theirs.transfer()[axle] - ours.transfer()[axle]
        assert extra == pytest.approx(links, rel=0.05)
    assert theirs.roll_gradient() > 1.05 * ours.roll_gradient()


@functools.cache
def fishhook_runs():
    """The fishhook at 2 A (NHTSA's 6.5 A lifts this car's wheels even at 35 km/h, which
    CommonRoad, whose tyre loads go negative, cannot follow), 60 km/h, roll centres 0.08 /
    0.15 m: hydronet, CommonRoad as published, and CommonRoad with both of its differences
    taken out."""
    c, p, tyre = car(ROLL_CENTRES["raised"])
    model = SuspensionModel(c)
    amplitude = 2.0 * np.degrees(nhtsa_angle(FourteenDOF(model, tyre))) * 18.0
    man = fishhook(amplitude)
    duration = man.breaks[-2]                # to the end of the hold at -amplitude
    ours = hydronet_run(model, man, speed=SPEED, duration=duration, dt=0.002, tyre=tyre)
    runs = {"hydronet": (ours.time, ours.channel("phi"),
                         ours.outputs["fy"].sum(axis=1) / p.m, ours.outputs["tyre_load"])}
    for name, options in (("commonroad", {}),
                          ("both fixed", {"consistent": True, "axle_slip": True})):
        r = cra.simulate(p, man.steer, man.breaks, SPEED, duration, dt=0.002, **options)
        runs[name] = (r.time, r.phi, r.ay, r.fz.T)
    return runs


def _peaks(run):
    time, phi, ay, fz = run
    return {"roll": np.degrees(np.abs(phi).max()), "ay": np.abs(ay).max() / G,
            "min_load": fz.min(), "roll_end": np.degrees(phi[time > time[-1] - 0.3].mean()),
            "ay_end": ay[time > time[-1] - 0.3].mean() / G}


def test_fishhook_peak_roll_and_lateral_acceleration():
    """Fishhook, no wheel lifting in either model: peak roll within 5 % as published; peak
    lateral acceleration 15 to 30 % lower in CommonRoad (its slip angles see the body's roll
    swing, which damps the roll-sideslip overshoot) and within 7 % of hydronet once its slip
    angles take the axles' velocities (measured 4.6 %; its compliant joints, 175 kN/m, make
    the rest: ten times stiffer, 0.5 %). At the end of the hold the lateral acceleration
    agrees within 1.5 % and the roll, still ringing, within 6 %."""
    runs = fishhook_runs()
    ours, theirs, fixed = (_peaks(runs[k]) for k in ("hydronet", "commonroad", "both fixed"))
    assert min(ours["min_load"], theirs["min_load"], fixed["min_load"]) > 500.0
    assert theirs["roll"] == pytest.approx(ours["roll"], rel=0.05)
    assert fixed["roll"] == pytest.approx(ours["roll"], rel=0.05)
    assert 0.70 * ours["ay"] < theirs["ay"] < 0.85 * ours["ay"]
    assert fixed["ay"] == pytest.approx(ours["ay"], rel=0.07)
    assert theirs["ay_end"] == pytest.approx(ours["ay_end"], rel=0.015)
    assert theirs["roll_end"] == pytest.approx(ours["roll_end"], rel=0.06)
