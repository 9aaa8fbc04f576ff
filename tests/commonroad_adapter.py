"""A hydronet vehicle as CommonRoad's multi-body model: the outside model of the roll-centre
cross-check (``tests/test_commonroad.py``, issue 22).

CommonRoad's multi-body model (``vehiclemodels.vehicle_dynamics_mb``, the DOT model of
Althoff and Wuersching, "CommonRoad: Vehicle Models", 2020; the optional test dependency
``commonroad-vehicle-models``) has 29 states: the sprung body (6 DOF), a rigid front and a
rigid rear unsprung axle (lateral, vertical and roll each, each on two vertical tyre springs
``K_zt``), four wheel spins and two compliant lateral joints between body and axles at the
roll-axis heights ``h_raf``, ``h_rar`` (stiffness ``K_ras``, damping ``K_rad``). The body
sits on per-corner springs ``K_sf``, ``K_sr`` and dampers ``K_sdf``, ``K_sdr`` at the track
and a torsion roll stiffness ``K_tsf``, ``K_tsr`` per axle (negative: an anti-roll bar). Its
z axis points down; y left, roll positive lifting the left side as in ISO 8855. Inputs: the
front wheels' steer rate (rad/s) and a longitudinal acceleration (m/s^2, turned into rear
drive torque ``m R_w u`` or braking torque). Its tyre is a PAC2002-like Magic Formula
(``parameters_tire.yaml``) with cornering stiffness ``-p_ky1 F_z`` and peak ``p_dy1 F_z``
(no load sensitivity), camber from the body roll and the suspension travel, and a lateral
contact-patch compliance ``K_lt``.

:func:`parameters` fills CommonRoad's parameter set from a hydronet circuit with what the two
models share; :func:`matching_tyre` writes CommonRoad's lateral pure-slip curve as a hydronet
:class:`~hydronet.timedomain.tyres.MagicFormula` (the 1987 form reproduces it exactly at zero
camber), so the two vehicles can run on the same tyre; :func:`simulate` integrates the MB
model (scipy ``solve_ivp``) under a hydronet steer history.
"""
from __future__ import annotations

import copy
import itertools
from dataclasses import dataclass, replace

import numpy as np
from scipy.integrate import solve_ivp

from hydronet.circuit.components import CORNERS
from hydronet.timedomain.tyres import MagicFormula

G = 9.81
"""CommonRoad's gravity (m/s^2, written into vehicle_dynamics_mb)."""

CAMBER_COEFFICIENTS = ("p_dy3", "p_hy1", "p_hy3", "p_vy1", "p_vy3", "r_vy3")
"""CommonRoad's lateral coefficients that act through camber; ``p_hy1`` and ``p_vy1`` are
switched by ``sign(gamma)`` (a force step of about 10 % of the load as the camber crosses
zero), the rest scale with it. hydronet's tyre has no camber."""


def with_roll_centres(circuit, front: float | None, rear: float | None):
    """The circuit with its vehicle's roll centres set (m above ground; None: none, the
    thesis's model with its ``cg_to_roll_axis``)."""
    v = circuit.vehicle
    if front is None:
        return replace(circuit, vehicle=replace(v, roll_centre_height_front=None,
                                                roll_centre_height_rear=None))
    return replace(circuit, vehicle=replace(v, roll_centre_height_front=front,
                                            roll_centre_height_rear=rear,
                                            cg_to_roll_axis=None))


@dataclass(frozen=True)
class Suspension:
    """The circuit's linear suspension per axle: corner spring and damper rates (N/m, N s/m)
    and the anti-roll bar's roll stiffness (N m/rad)."""

    spring: dict
    damper: dict
    bar: dict


def suspension(circuit) -> Suspension:
    """Per-axle spring, damper and bar rates of a circuit of springs, dampers and anti-roll
    bars (a hydraulic circuit has no CommonRoad counterpart: ValueError)."""
    spring = {c: 0.0 for c in CORNERS}
    damper = {c: 0.0 for c in CORNERS}
    bar = {"front": 0.0, "rear": 0.0}
    tracks = circuit.vehicle.tracks
    for comp in circuit.network.components.values():
        kind = type(comp).__name__
        if kind in ("Spring", "Damper"):
            target = spring if kind == "Spring" else damper
            for corner in comp.values["corners"]:
                target[corner] += comp.linear_value()
        elif kind == "AntirollBar":
            axle = comp.axle()
            length = comp.values.get("length", tracks[axle])
            bar[axle] += comp.values["rate"] * (tracks[axle] / length) ** 2
        else:
            raise ValueError(f"{comp.name}: a {kind} has no counterpart in CommonRoad's "
                             "multi-body model (springs, dampers and anti-roll bars only)")
    axles = {"front": ("FL", "FR"), "rear": ("RL", "RR")}
    for rates in (spring, damper):
        for left, right in axles.values():
            if rates[left] != rates[right]:
                raise ValueError("CommonRoad's model needs equal left and right rates")
    return Suspension({a: spring[c[0]] for a, c in axles.items()},
                      {a: damper[c[0]] for a, c in axles.items()}, bar)


def parameters(circuit, camber: bool = False, template: int = 2):
    """CommonRoad MB parameters of a hydronet circuit, as far as the models share quantities.

    Shared: masses (CommonRoad's ``m_uf``, ``m_ur`` are per axle), the sprung CG's position
    (``a``, ``b``) and height ``h_s``, the sprung inertias, the whole vehicle's yaw inertia
    (hydronet's ``I_z`` plus the wheels at the corners), the tracks, spring and damper rates
    per corner, anti-roll bars (``K_tsf = -rate``), tyre rate, wheel radius and spin inertia,
    the roll-axis heights. Without roll centres (the thesis's model) the roll axis is put at
    ``cg_height - cg_to_roll_axis`` at both axles.

    Set to hydronet's assumptions: each axle's roll inertia that of its two point wheels
    (``m_u,axle (T / 2)^2``), no camber change with travel (``D``, ``E`` zero), a rigid contact
    patch (``K_lt = 0``), the camber terms of the tyre zeroed (unless ``camber``), steering
    rate limits opened to 10 rad/s (CommonRoad's 0.4 rad/s would clip the fishhook's 0.70).
    Kept from the template car (CommonRoad vehicle 2, a BMW 320i): the lateral joint's
    stiffness and damping ``K_ras``, ``K_rad`` (hydronet's links are rigid) and the
    longitudinal limits.

    Parameters
    ----------
    circuit : Circuit
        Springs, dampers and anti-roll bars on a 14-DOF vehicle.
    camber : bool
        Keep CommonRoad's camber coefficients of the tyre.
    template : int
        CommonRoad vehicle id the unshared values come from.

    Returns
    -------
    vehiclemodels.vehicle_parameters.VehicleParameters
    """
    from vehiclemodels.vehicle_parameters import setup_vehicle_parameters
    v, s = circuit.vehicle, suspension(circuit)
    p = copy.deepcopy(setup_vehicle_parameters(template))
    muf, mur = 2 * v.unsprung_mass_front, 2 * v.unsprung_mass_rear
    a, b = v.cg_to_front_axle, v.cg_to_rear_axle
    tf, tr = v.track_front, v.track_rear
    p.m_s, p.m_uf, p.m_ur = v.sprung_mass, muf, mur
    p.m = v.sprung_mass + muf + mur
    p.a, p.b, p.T_f, p.T_r = a, b, tf, tr
    p.I_Phi_s, p.I_y_s, p.I_xz_s = v.roll_inertia, v.pitch_inertia, v.roll_yaw_product
    p.I_z = v.yaw_inertia + muf * (a ** 2 + tf ** 2 / 4) + mur * (b ** 2 + tr ** 2 / 4)
    p.K_sf, p.K_sr = s.spring["front"], s.spring["rear"]
    p.K_sdf, p.K_sdr = s.damper["front"], s.damper["rear"]
    p.K_tsf, p.K_tsr = -s.bar["front"], -s.bar["rear"]
    p.K_zt = v.tyre_rate
    p.R_w, p.I_y_w = v.wheel_radius, v.wheel_spin_inertia
    p.h_s = v.cg_height
    p.h_cg = (v.sprung_mass * v.cg_height + (muf + mur) * v.wheel_radius) / p.m
    if v.roll_centre_height_front is None:
        p.h_raf = p.h_rar = v.cg_height - v.cg_to_roll_axis
    else:
        p.h_raf, p.h_rar = v.roll_centre_height_front, v.roll_centre_height_rear
    p.I_uf, p.I_ur = muf * tf ** 2 / 4, mur * tr ** 2 / 4
    p.K_lt = 0.0
    p.D_f = p.D_r = p.E_f = p.E_r = 0.0
    if not camber:
        for name in CAMBER_COEFFICIENTS:
            setattr(p.tire, name, 0.0)
    p.steering.v_min, p.steering.v_max = -10.0, 10.0
    return p


def matching_tyre(p) -> MagicFormula:
    """CommonRoad's tyre as a hydronet 1987-form Magic Formula: the same lateral pure-slip
    curve at zero camber (``C = p_cy1``, ``D = p_dy1 F_z``, ``E = p_ey1``, cornering stiffness
    ``-p_ky1 F_z``: ``b3 sin(atan(b5 F_z))`` with ``b5`` small, linear to 1e-6 below 10 kN)
    and its longitudinal curve without the small shifts (``p_hx1``, ``p_vx1``); the
    combined-slip rules differ (hydronet's similarity, CommonRoad's weighting functions)."""
    t = p.tire
    per_kn_deg = -t.p_ky1 * 1000.0 / np.degrees(1.0)   # N/deg per kN of load
    b5 = 1e-4
    lateral = (t.p_cy1, 0.0, 1000.0 * t.p_dy1, per_kn_deg / b5, 1.0, b5, 0.0, 0.0, t.p_ey1)
    longitudinal = (t.p_cx1, 0.0, 1000.0 * t.p_dx1, 0.0, t.p_kx1 * 1000.0 / 100.0, 0.0,
                    0.0, 0.0, t.p_ex1, 0.0, 0.0)
    return MagicFormula(a=longitudinal, b=lateral, form="1987", name="commonroad-pac2002",
                        source="CommonRoad parameters_tire.yaml, pure slip, zero camber")


def equilibrium(p, speed: float) -> list:
    """CommonRoad's straight-running state at ``speed`` (m/s) on its static equilibrium:
    ``init_mb`` with the body lowered and pitched onto the tyres' static deflection (its own
    initial state leaves the springs off equilibrium by that deflection)."""
    from vehiclemodels.init_mb import init_mb
    x = init_mb([0.0, 0.0, 0.0, speed, 0.0, 0.0, 0.0], p)
    zf, zr = x[16], x[21]
    x[11] = (p.a * zr + p.b * zf) / (p.a + p.b)
    x[8] = (x[11] - zf) / p.a
    return x


@dataclass
class Run:
    """A CommonRoad MB run sampled on ``time`` (s): roll angle ``phi`` (rad, sprung body,
    positive lifting the left), the whole vehicle's lateral acceleration ``ay`` (m/s^2, the
    tyres' side forces over the total mass), forward speed ``u`` (m/s), yaw rate ``r``
    (rad/s), tyre loads ``fz`` (N, FL FR RL RR) and the states ``x``."""

    time: np.ndarray
    phi: np.ndarray
    ay: np.ndarray
    u: np.ndarray
    r: np.ndarray
    fz: np.ndarray
    x: np.ndarray


def tyre_loads(x, p) -> np.ndarray:
    """CommonRoad's four tyre loads (N, FL FR RL RR) from states ``x`` (29, n); negative when
    its wheel would have left the ground (the model does not let it)."""
    out = []
    for z, phi, t in ((x[16], x[13], p.T_f), (x[21], x[18], p.T_r)):
        base = z + p.R_w * (np.cos(phi) - 1)
        out += [(base - 0.5 * t * np.sin(phi)) * p.K_zt, (base + 0.5 * t * np.sin(phi)) * p.K_zt]
    return np.array(out)


def spring_tilt_moment(x, p) -> tuple[float, float]:
    """The moment (N m, about x, CommonRoad's axes) of the body's spring forces on each axle
    that CommonRoad's ``sumL_uf``, ``sumL_ur`` leave out.

    CommonRoad applies the springs along the body's z axis (they tilt with the roll ``phi``:
    ``-(F_SL + F_SR) sin(phi)`` in ``sumY_uf``) but takes their moment about the axle's centre
    with the arms ``T / 2`` of the untilted body. Along the tilted line the arms are ``T / 2
    -+ y_u``, with ``y_u = -(R_w - h_ra) sin(phi)`` the axle centre's lateral coordinate in body
    axes (the axle hangs from the body at the joint, ``h_s - h_ra`` below the CG), so the
    moment ``(F_SL + F_SR) (R_w - h_ra) sin(phi)`` is missing: first order in the roll, it
    takes ``m_s g (R_w - h_ra) phi / T`` (shared by the static axle loads) from each axle's
    lateral load transfer, and the whole vehicle's roll moment about the ground no longer
    balances.
    """
    out = []
    for lever, k, c, h, share, i in ((p.a, p.K_sf, p.K_sdf, p.h_raf, p.b, 16),
                                     (-p.b, p.K_sr, p.K_sdr, p.h_rar, p.a, 21)):
        static = p.m_s * G * share / (p.a + p.b)                     # both corners
        z = (p.h_s - p.R_w + x[i] - x[11]) / np.cos(x[6]) - p.h_s + p.R_w + lever * x[8]
        dz = x[i + 1] - x[12] + lever * x[9]                         # z_S, dz_S of one side
        total = static - 2 * z * k - 2 * dz * c                      # left + right; bars cancel
        out.append(total * (p.R_w - h) * np.sin(x[6]))
    return out[0], out[1]


def axle_slip_dynamics():
    """CommonRoad's ``vehicle_dynamics_mb`` with its slip angles taken from each axle's own
    side velocity (states 16 and 21, 1-based) where it takes the sprung CG's (``x[10] + a r``,
    ``x[10] - b r``): the body's roll swings its CG sideways by ``(h_s - h_ra) phi`` over the
    axles, and that swing does not move the contact patches. Made by rewriting the four
    ``alpha_`` lines of the installed source (RuntimeError if they are not as expected)."""
    import inspect

    import vehiclemodels.vehicle_dynamics_mb as module
    lines = inspect.getsource(module.vehicle_dynamics_mb).splitlines()
    swaps = {"alpha_LF": ("x[10] + p.a*x[5]", "x[15]"), "alpha_RF": ("x[10] + p.a*x[5]", "x[15]"),
             "alpha_LR": ("x[10] - p.b*x[5]", "x[20]"), "alpha_RR": ("x[10] - p.b*x[5]", "x[20]")}
    done = set()
    for k, line in enumerate(lines):
        name = line.strip().split(" ")[0]
        if name in swaps and "atan" in line and swaps[name][0] in line:
            lines[k] = line.replace(*swaps[name])
            done.add(name)
    if done != set(swaps):
        raise RuntimeError("vehicle_dynamics_mb's slip angles are not written as expected "
                           f"(rewrote {sorted(done)})")
    namespace = dict(vars(module))
    exec("\n".join(lines), namespace)   # noqa: S102 - the installed package's own source
    return namespace["vehicle_dynamics_mb"]


def simulate(p, steer, breaks, speed: float, duration: float, dt: float = 0.005,
             rtol: float = 1e-7, consistent: bool = False, axle_slip: bool = False) -> Run:
    """Integrate CommonRoad's MB model under a piecewise-linear road-wheel steer ``steer(t)``
    (rad, ISO 8855: positive steers left; its kinks at ``breaks``, s), coasting from ``speed``
    (m/s; zero longitudinal input, as hydronet's open-loop manoeuvres).

    CommonRoad's axes are SAE's (x forward, y right, z down; its positive steer turns right):
    it is given ``-steer``, and its lateral acceleration and yaw rate are returned with ISO
    signs (roll is the same rotation in both). The steer-rate input is the steer's slope on
    each span between breaks, so the model's steer state is the hydronet steer exactly; each
    span is integrated separately (LSODA). ``consistent`` adds
    :func:`spring_tilt_moment` to the axles' roll equations; ``axle_slip`` takes the slip
    angles from the axles' side velocities (:func:`axle_slip_dynamics`).
    """
    from vehiclemodels.vehicle_dynamics_mb import vehicle_dynamics_mb as mb
    if axle_slip:
        mb = axle_slip_dynamics()

    def vehicle_dynamics_mb(x, u, p):
        f = mb(x, u, p)
        if consistent:
            front, rear = spring_tilt_moment(x, p)
            f[14] += front / p.I_uf
            f[19] += rear / p.I_ur
        return f
    edges = sorted({0.0, duration, *(b for b in breaks if 0.0 < b < duration)})
    x = np.array(equilibrium(p, speed), float)
    x[2] = -steer(0.0)
    times, states = [], []
    for t0, t1 in itertools.pairwise(edges):
        rate = -(steer(t1 - 1e-9) - steer(t0)) / (t1 - t0 - 1e-9)
        grid = np.arange(np.ceil(t0 / dt - 1e-9), np.floor(t1 / dt + 1e-9) + 1) * dt
        grid = grid[(grid >= t0) & (grid <= t1)]
        sol = solve_ivp(lambda t, y, rate=rate: vehicle_dynamics_mb(list(y), [rate, 0.0], p),
                        (t0, t1), x, method="LSODA", t_eval=grid, rtol=rtol, atol=1e-9)
        if not sol.success:
            raise RuntimeError(f"CommonRoad MB: {sol.message} at {sol.t[-1]:.3f} s")
        keep = sol.t < t1 if t1 < duration else np.ones(sol.t.size, bool)
        times.append(sol.t[keep])
        states.append(sol.y[:, keep])
        x = sol.y[:, -1].copy()
    time, x = np.concatenate(times), np.concatenate(states, axis=1)
    ay = np.empty(time.size)
    for k in range(time.size):
        f = vehicle_dynamics_mb(list(x[:, k]), [0.0, 0.0], p)
        ay[k] = -((p.m_s * f[10] + p.m_uf * f[15] + p.m_ur * f[20]) / p.m + x[5, k] * x[3, k])
    return Run(time, x[6], ay, x[3], -x[5], tyre_loads(x, p), x)


@dataclass(frozen=True)
class Steady:
    """A steady turn, averaged over the last second: whole-vehicle lateral acceleration
    ``ay`` (m/s^2), body roll ``phi`` (rad), tyre loads ``fz`` (N, FL FR RL RR) and the
    axles' side forces ``fy`` (N, front and rear; None where not recorded)."""

    ay: float
    phi: float
    fz: np.ndarray
    fy: tuple | None = None

    def roll_gradient(self) -> float:
        """Body roll per lateral acceleration (deg/g)."""
        return float(np.degrees(self.phi) / (self.ay / G))

    def transfer(self) -> dict:
        """Each axle's lateral load transfer ``(F_out - F_in) / 2`` per g (N/g)."""
        fz, per_g = self.fz, self.ay / G
        return {"front": (fz[1] - fz[0]) / 2 / per_g, "rear": (fz[3] - fz[2]) / 2 / per_g}

    def front_share(self) -> float:
        """The front axle's share of the lateral load transfer (-)."""
        t = self.transfer()
        return t["front"] / (t["front"] + t["rear"])


def step_steer_turn(steer_deg: float):
    """The steady turn's manoeuvre: hydronet's step steer ramped over 0.5 s from 0.5 s."""
    from hydronet.timedomain.inputs import step_steer
    return step_steer(steer_deg, start=0.5, ramp=0.5)


def hydronet_steady(circuit, tyre, steer_deg: float, speed: float,
                    duration: float = 6.0) -> Steady:
    """hydronet's 14-DOF in a steady turn at ``steer_deg`` of road-wheel steer."""
    from hydronet import SuspensionModel
    from hydronet.timedomain.simulate import simulate as run
    res = run(SuspensionModel(circuit), step_steer_turn(steer_deg), speed=speed,
              duration=duration, tyre=tyre)
    late = res.time > duration - 1.0
    fy = res.outputs["fy"][late].mean(axis=0)
    mass = circuit.vehicle.sprung_mass + 2 * (circuit.vehicle.unsprung_mass_front
                                              + circuit.vehicle.unsprung_mass_rear)
    return Steady(float(fy.sum() / mass), float(res.channel("phi")[late].mean()),
                  res.outputs["tyre_load"][late].mean(axis=0), (fy[0] + fy[1], fy[2] + fy[3]))


def commonroad_steady(p, steer_deg: float, speed: float, duration: float = 6.0,
                      **options) -> Steady:
    """CommonRoad's MB model in the same steady turn (``options`` of :func:`simulate`)."""
    man = step_steer_turn(steer_deg)
    res = simulate(p, man.steer, man.breaks, speed, duration, **options)
    late = res.time > duration - 1.0
    return Steady(float(res.ay[late].mean()), float(res.phi[late].mean()),
                  res.fz[:, late].mean(axis=1))
