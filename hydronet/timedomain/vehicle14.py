"""The 14-DOF nonlinear vehicle (thesis ch. 4, eqs 4.3-4.28) with any suspension network.

Degrees of freedom: body longitudinal, lateral, vertical, roll, pitch and yaw; four wheel
verticals; four wheel spins. Axes ISO 8855 (x forward, y left, z up; roll positive lifts the
left side, pitch positive lowers the nose). Vertical quantities are changes from the static
equilibrium, whose strut and tyre loads balance gravity. Strut deflections
``X_i = z_wi - (z + y_i phi - x_i theta)`` (bump positive) as in :mod:`hydronet.linear.bodies`.
The reference point is the sprung CG (its static position); the wheels (point masses
``m_ui`` at the corners ``(x_i, y_i)``) move with it in the ground plane.

Body (small roll and pitch; ``docs/physics.md`` derives it)::

    M [u', v', r', phi'', theta'']^T = f           with the symmetric mass matrix

        | m          0         -S_y        0             m_s h_g       |
        | 0          m          S_x       -m_s h_s       0             |
    M = | -S_y       S_x        I_z + J_u -I_xz          0             |
        | 0         -m_s h_s   -I_xz       I_x + m_s h_s^2  0          |
        | m_s h_g    0          0          0             I_y + m_s h_g^2 |

    f = [sum Fx + m v r + S_x r^2,  sum Fy - m u r + S_y r^2,
         sum (x_i Fy_i - y_i Fx_i) - S_x u r - S_y v r,
         sum y_i dF_i + m_s g h_s phi + m_s h_s u r,
         -sum x_i (dF_i + J_i) + m_s g h_g theta + m_s h_g v r]

with ``m = m_s + sum m_ui``, ``S_x = sum m_ui x_i``, ``S_y = sum m_ui y_i``, ``J_u = sum m_ui
(x_i^2 + y_i^2)``, ``h_s`` the sprung CG's height above the roll axis and ``h_g`` above the
ground (the pitch axis): each mass is accelerated where it is, so the steady state is the
whole-vehicle bicycle model's (moments about the whole-vehicle CG balance). The inertias
``I_x, I_y, I_z, I_xz`` are the sprung body's about its CG. Heave: ``m_s z'' = sum (dF_i + J_i)``.

Roll centres (optional vehicle data, default none as in the thesis): each tyre's side force
reaches the body along the line from its contact patch through its axle's roll centre
(height ``h_rc``), whose vertical part is the jacking force ``J_i = -Fy_i h_rc / y_i`` (up on
the body, down on the wheel); with them the wheels' own side inertia, at the wheel centre
height ``R_w``, loads the tyres directly (``U_i = -m_ui a_y,axle (R_w - h_rc) / y_i`` on the
wheel, ``a_y,axle = v' + u r + x_i r'``). Wheels: ``m_u z_w'' = -dF_i - J_i - U_i + dF_z,i`` with the tyre normal load
``F_z = max(0, F_z^static + k_t (z_road - z_w) + c_t (z_road' - z_w'))`` (zero when the
wheel leaves the road: lift-off is a state, not an error), ``I_w omega' = T_i - R_w F_x,i``.
Slips: ``kappa = (R_w omega - V_x) / |V_x|``, ``alpha = delta - atan((v + x_i r) / (u - y_i
r))`` (eqs 4.20-4.21), forces from the Magic Formula under combined slip, rotated by each
wheel's steer angle (the vehicle's ``steer_front`` and ``steer_rear`` times the steer
input). With a relaxation length ``sigma`` the tyre sees a lagged slip,
``tan(alpha)' = (tan(alpha) - tan(alpha)') |V_x| / sigma`` (four more states, after the
network's).

Inputs (:data:`INPUTS`): steer (rad), drive torques FL..RR (N m), brake torques FL..RR (N m,
>= 0, opposing the spin), road heights FL..RR (m), their rates (m/s), and the driver's
target speed (m/s; :mod:`hydronet.timedomain.driver`).

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import numpy as np

from hydronet.circuit.components import CORNERS
from hydronet.statics.model import SuspensionModel
from hydronet.timedomain import driver as driving
from hydronet.timedomain.network import NonlinearNetwork
from hydronet.timedomain.tyres import BAKKER_1987, MagicFormula, tyre_model

BODY = ("X", "Y", "psi", "u", "v", "r", "z", "z_dot", "phi", "phi_dot", "theta", "theta_dot")

INPUTS = (("steer", 1), ("drive", 4), ("brake", 4), ("road", 4), ("road_rate", 4),
          ("target_speed", 1))
"""The input vector's channels and sizes (rad; N m; N m; m; m/s; m/s)."""
N_INPUTS = sum(k for _, k in INPUTS)
ROAD, ROAD_RATE, TARGET_SPEED = slice(9, 13), slice(13, 17), 17
RELAXATION_FLOOR = 0.01
"""The smallest relaxation length (m) a load-dependent one is given (at zero load the
formula's length is zero)."""

SCALE = {"displacement": 1e-2, "rate": 1e-2, "pressure": 1e6, "flow": 1e-3}
"""The magnitude below which a state's error is judged absolutely, not relatively: the
integrators' absolute tolerance is the relative tolerance times it (m and rad; m/s and
rad/s; Pa; m^3/s), so at rtol 1e-6 a strut is resolved to 0.01 um and a pitch rate to
6e-7 deg/s, below anything a run reports. (A tolerance fixed at 1e-9 for every mechanical
state, whatever rtol, resolved those a hundred times finer at rtol 1e-6 and left a pipe
flow, at 1 m^3/s, unresolved.) The rates' scale is set by the smallest metric the
integrator tests hold to 1e-4: the weighted pitch acceleration of a constant-radius run
(about 1e-3 rad/s^2), which a rate scale of 0.1 misses by 1.4e-6 rad/s^2."""


def missing_fields(vehicle) -> list[str]:
    """The vehicle-file fields the 14-DOF model needs that ``vehicle`` lacks.

    Parameters
    ----------
    vehicle : Vehicle

    Returns
    -------
    list of str
        Field names as the vehicle file spells them (empty when it has them all).
    """
    missing = [f for f in ("yaw_inertia", "roll_yaw_product", "wheel_spin_inertia",
                           "wheel_radius", "roll_axis_arm", "cg_height")
               if getattr(vehicle, f) is None]
    return ["cg_to_roll_axis" if f == "roll_axis_arm" else f for f in missing]


def _block_inverse(mm: np.ndarray) -> np.ndarray:
    """The inverse of the body's mass matrix, by its blocks where it has them: with the
    wheels' masses symmetric left to right (``S_y = 0``) the longitudinal-pitch pair
    ``(u', theta'')`` decouples from the lateral-yaw-roll triple, and the inverse's zeros are
    exact (the generated kernel leaves them out)."""
    pair, triple = [0, 4], [1, 2, 3]
    if np.any(mm[np.ix_(pair, triple)]):
        return np.linalg.inv(mm)
    out = np.zeros_like(mm)
    out[np.ix_(pair, pair)] = np.linalg.inv(mm[np.ix_(pair, pair)])
    out[np.ix_(triple, triple)] = np.linalg.inv(mm[np.ix_(triple, triple)])
    return out


class FourteenDOF:
    """Right-hand side and outputs of the 14-DOF vehicle with one suspension design.

    Parameters
    ----------
    model : SuspensionModel
        The suspension; its vehicle needs the handling fields (``suv-14dof``).
    tyre : MagicFormula or TirTyre, optional
        The tyre (default the one the vehicle names: ``tyre`` in its file, else the
        Bakker-Nyborg-Pacejka 1987 set).
    mu : float
        Road friction coefficient.
    network : object, optional
        The suspension network (default ``NonlinearNetwork(model)``); any object with its
        ``size``, ``compliant``, ``initial_state()``, ``rates()`` and ``mechanical_force()``
        will do, such as an exported model co-simulated beside the body
        (:mod:`hydronet.export.cosim`).
    """

    RELAXATION_FLOOR = RELAXATION_FLOOR

    def __init__(self, model: SuspensionModel, tyre: MagicFormula | None = None,
                 mu: float = 1.0, network=None):
        from hydronet.errors import HydronetError
        v = model.circuit.vehicle
        missing = missing_fields(v)
        if missing:
            raise HydronetError(f"vehicle {v.name} lacks {', '.join(missing)} for the 14-DOF "
                                "model; use suv-14dof or add them to the vehicle file")
        tyre = tyre if tyre is not None else tyre_model(getattr(v, "tyre", None)
                                                        or BAKKER_1987.name)
        self.model, self.vehicle, self.tyre, self.mu = model, v, tyre, mu
        self.network = NonlinearNetwork(model) if network is None else network
        pos = np.array([v.corner_position(c) for c in CORNERS])
        self.x, self.y = pos[:, 0], pos[:, 1]
        self.m_u = np.array([v.unsprung_mass_front] * 2 + [v.unsprung_mass_rear] * 2)
        self.steer_gain = np.array([v.steer_front] * 2 + [v.steer_rear] * 2)  # per corner
        self.mass = v.sprung_mass + self.m_u.sum()
        loads = v.static_corner_loads()
        self.fz_static = np.array([loads[c] for c in CORNERS]) + self.m_u * v.gravity
        self.h_s, self.h_g = v.roll_axis_arm, v.cg_height
        self.mass_matrix = self._mass_matrix()
        self.mass_inv = _block_inverse(self.mass_matrix)
        geometry = v.roll_centre_height_front is not None
        self.h_rc = (np.array([v.roll_centre_height_front] * 2 + [v.roll_centre_height_rear] * 2)
                     if geometry else np.zeros(4))
        self.geometry = geometry
        self.relaxation = self._relaxation(HydronetError)
        self.n_net = self.network.size
        self.n_lag = 4 if self.relaxation is not None else 0
        self.size = len(BODY) + 12 + self.n_net + self.n_lag

    def _mass_matrix(self) -> np.ndarray:
        """The body's mass matrix for ``[u', v', r', phi'', theta'']`` (kg, kg m, kg m^2)."""
        v, ms = self.vehicle, self.vehicle.sprung_mass
        sx, sy = float(self.m_u @ self.x), float(self.m_u @ self.y)
        ju = float(self.m_u @ (self.x ** 2 + self.y ** 2))
        hs, hg, ixz = self.h_s, self.h_g, v.roll_yaw_product
        return np.array([
            [self.mass, 0.0, -sy, 0.0, ms * hg],
            [0.0, self.mass, sx, -ms * hs, 0.0],
            [-sy, sx, v.yaw_inertia + ju, -ixz, 0.0],
            [0.0, -ms * hs, -ixz, v.roll_inertia + ms * hs ** 2, 0.0],
            [ms * hg, 0.0, 0.0, 0.0, v.pitch_inertia + ms * hg ** 2]])

    def _relaxation(self, error):
        """``None`` (no lag), ``("constant", sigma)`` or ``("tir", a, b, R0)``."""
        spec = self.vehicle.relaxation_length
        if spec is None:
            return None
        if spec != "tir":
            return ("constant", float(spec))
        coefficients = getattr(self.tyre, "relaxation_coefficients", lambda: None)()
        if coefficients is None:
            raise error(f"vehicle {self.vehicle.name}: relaxation_length = \"tir\" needs a "
                        f".tir tyre with PTY1 and PTY2; the tyre {self.tyre.name} has none "
                        "(give a length in m instead)")
        return ("tir", *coefficients)

    def relaxation_length(self, fz) -> np.ndarray:
        """Each tyre's lateral relaxation length (m) at normal loads ``fz`` (N).

        Parameters
        ----------
        fz : array_like, shape (4,)
            Normal loads (N).

        Returns
        -------
        numpy.ndarray, shape (4,)
            ``sigma`` (m; at least :data:`RELAXATION_FLOOR` for a load-dependent one).
        """
        kind, *c = self.relaxation
        fz = np.asarray(fz, float)
        if kind == "constant":
            return np.full(fz.shape, c[0])
        a, b, r0 = c
        x = np.maximum(fz, 0.0) / b
        return np.maximum(a * 2 * x / (1 + x * x) * r0, RELAXATION_FLOOR)

    def state_scale(self) -> np.ndarray:
        """Each state's :data:`SCALE`: the integrators' absolute tolerance is the relative
        tolerance times it.

        Returns
        -------
        numpy.ndarray, shape (size,)
            In each state's unit (m, rad, m/s, rad/s, Pa, m^3/s; the lagged slips 0.01),
            ordered as :meth:`initial_state`.
        """
        body = [SCALE["rate" if name in ("u", "v", "r") or name.endswith("_dot")
                      else "displacement"] for name in BODY]
        wheels = [SCALE["displacement"]] * 4 + [SCALE["rate"]] * 8   # verticals, rates, spins
        net = self.network
        hydraulic = list(np.where(net.pressure_states(), SCALE["pressure"], SCALE["flow"]))
        return np.array(body + wheels + hydraulic + [SCALE["displacement"]] * self.n_lag)

    def initial_state(self, speed: float) -> np.ndarray:
        """The state of straight running at ``speed`` on the static equilibrium.

        Parameters
        ----------
        speed : float
            Forward speed (m/s); the wheels spin at ``speed / wheel_radius`` (rad/s).

        Returns
        -------
        numpy.ndarray, shape (size,)
            Body states (:data:`BODY`), wheel verticals (m) and their rates (m/s), wheel
            spins (rad/s), then the network's static state (Pa, m^3/s), then (with a
            relaxation length) the four lagged slips ``tan(alpha)'`` (zero).
        """
        y0 = np.zeros(self.size)
        y0[3] = speed
        y0[len(BODY) + 8:len(BODY) + 12] = speed / self.vehicle.wheel_radius
        y0[len(BODY) + 12:len(BODY) + 12 + self.n_net] = self.network.initial_state()
        return y0

    def evaluate(self, t: float, y: np.ndarray, u: np.ndarray, driver: np.ndarray | None = None):
        """``(dy/dt, outputs)`` at time ``t`` for the inputs ``u``.

        Parameters
        ----------
        t : float
            Time (s).
        y : numpy.ndarray, shape (size,)
            State, ordered as :meth:`initial_state`: body (X, Y in m; psi in rad; u, v in
            m/s; r in rad/s; z in m, z_dot in m/s; phi, theta in rad and their rates in
            rad/s), wheel verticals (m), their rates (m/s), wheel spins (rad/s), network
            pressures (Pa, absolute) and pipe flows (m^3/s), lagged slips (-).
        u : numpy.ndarray, shape (N_INPUTS,)
            Inputs (:data:`INPUTS`): steer (rad at gain 1; each wheel turns by its axle's
            steer gain times it), drive torques FL..RR (N m), brake torques FL..RR (N m,
            >= 0), road heights FL..RR (m), their rates (m/s), target speed (m/s).
        driver : numpy.ndarray, optional
            The driver's kernel parameters (:func:`hydronet.timedomain.driver.parameters`);
            default none.

        Returns
        -------
        tuple
            ``(dydt, outputs)``: the state rates, and a dict of derived quantities:
            ``tyre_load`` (N), ``strut_force`` (N), ``deflection`` (m), ``kappa`` (-),
            ``alpha`` (rad, the kinematic slip angle), ``fx`` and ``fy`` (N, body axes),
            ``lateral_acc`` and ``longitudinal_acc`` (m/s^2, of the sprung CG's reference
            point in body axes), ``heave_acc`` (m/s^2), ``roll_acc`` and ``pitch_acc``
            (rad/s^2), ``steer`` (rad, the input at gain 1 the driver applied),
            ``pressures`` (Pa, every net).
        """
        v = self.vehicle
        u = np.asarray(u, float)
        psi, ux, vy, r, z, zd, phi, phid, th, thd = y[2:12]
        zw, zwd, om = y[12:16], y[16:20], y[20:24]
        net_state = y[24:24 + self.n_net]
        steer, torque = u[0], u[1:5] - u[5:9] * np.tanh(om / 0.5)
        if driver is not None:
            applied, extra = driving.law(driver, y, u[TARGET_SPEED], v.wheelbase,
                                         v.steer_front)
            steer = steer if applied is None else applied
            torque = torque + extra
        body = z + self.y * phi - self.x * th
        body_d = zd + self.y * phid - self.x * thd
        xs, xsd = zw - body, zwd - body_d
        net_rates, f_hyd, pressures = self.network.rates(net_state, xsd, t)
        strut = self.network.mechanical_force(xs, xsd) + f_hyd  # dF_i, N
        fz = np.maximum(0.0, self.fz_static + v.tyre_rate * (u[ROAD] - zw)
                        + v.tyre_damping * (u[ROAD_RATE] - zwd))
        delta = self.steer_gain * steer
        vx_b, vy_b = ux - self.y * r, vy + self.x * r
        cd, sd = np.cos(delta), np.sin(delta)
        vxw = vx_b * cd + vy_b * sd
        denom = np.maximum(np.abs(vxw), 0.5)
        kappa = (v.wheel_radius * om - vxw) / denom
        alpha = delta - np.arctan2(vy_b, np.maximum(vx_b, 0.5))
        lag_rates = np.zeros(self.n_lag)
        if self.n_lag:
            lagged = y[24 + self.n_net:]
            lag_rates = (np.tan(alpha) - lagged) * np.abs(vxw) / self.relaxation_length(fz)
            alpha_tyre = np.arctan(lagged)
        else:
            alpha_tyre = alpha
        fxw, fyw = self.tyre.combined(kappa, alpha_tyre, fz, self.mu)
        fx = fxw * cd - fyw * sd
        fy = fxw * sd + fyw * cd
        sfx, sfy = fx.sum(), fy.sum()
        g, ms = v.gravity, v.sprung_mass
        jack = -fy * self.h_rc / self.y   # zero without roll centres
        sx, sy = float(self.m_u @ self.x), float(self.m_u @ self.y)
        f = np.array([
            sfx + self.mass * vy * r + sx * r * r,
            sfy - self.mass * ux * r + sy * r * r,
            (self.x * fy - self.y * fx).sum() - sx * ux * r - sy * vy * r,
            (self.y * strut).sum() + ms * g * self.h_s * phi + ms * self.h_s * ux * r,
            -(self.x * (strut + jack)).sum() + ms * g * self.h_g * th + ms * self.h_g * vy * r])
        du, dv, dr, ddphi, ddth = self.mass_inv @ f
        ddz = (strut + jack).sum() / ms
        wheel_ay = dv + ux * r + self.x * dr   # at the axle's centre: a couple per axle
        overturn = (-self.m_u * wheel_ay * (v.wheel_radius - self.h_rc) / self.y
                    if self.geometry else np.zeros(4))
        ddzw = (-strut - jack - overturn + fz - self.fz_static) / self.m_u
        dom = (torque - v.wheel_radius * fxw) / v.wheel_spin_inertia
        dX = ux * np.cos(psi) - vy * np.sin(psi)
        dY = ux * np.sin(psi) + vy * np.cos(psi)
        dydt = np.concatenate([[dX, dY, r, du, dv, dr, zd, ddz, phid, ddphi, thd, ddth],
                               zwd, ddzw, dom, net_rates, lag_rates])
        outputs = {"tyre_load": fz, "strut_force": strut, "deflection": xs,
                   "kappa": kappa, "alpha": alpha, "fx": fx, "fy": fy,
                   "lateral_acc": dv + ux * r, "longitudinal_acc": du - vy * r,
                   "heave_acc": ddz, "roll_acc": ddphi, "pitch_acc": ddth,
                   "steer": steer, "pressures": pressures}
        return dydt, outputs
