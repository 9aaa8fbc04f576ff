"""The 14-DOF nonlinear vehicle (thesis ch. 4, eqs 4.3-4.28) with any suspension network.

Degrees of freedom: body longitudinal, lateral, vertical, roll, pitch and yaw; four wheel
verticals; four wheel spins. Axes ISO 8855 (x forward, y left, z up; roll positive lifts the
left side, pitch positive lowers the nose). Vertical quantities are changes from the static
equilibrium, whose strut and tyre loads balance gravity. Strut deflections
``X_i = z_wi - (z + y_i phi - x_i theta)`` (bump positive) as in :mod:`hydronet.linear.bodies`.

Body (small roll and pitch, eqs 4.4-4.14)::

    m (u' - v r) = sum Fx          m (v' + u r) = sum Fy        (m = m_s + sum m_u)
    m_s z'' = sum dF_i
    I_x phi'' - I_xz r' = sum y_i dF_i + h_s sum Fy + m_s g h_s phi
    I_y theta'' = -sum x_i dF_i - h_g sum Fx + m_s g h_g theta
    I_z r' - I_xz phi'' = sum (x_i Fy_i - y_i Fx_i)

Wheels: ``m_u z_w'' = -dF_i + dF_z,i`` with the tyre normal load
``F_z = max(0, F_z^static + k_t (z_road - z_w))`` (zero when the wheel leaves the road: lift-off
is a state, not an error), ``I_w omega' = T_i - R_w F_x,i``. Slips: ``kappa = (R_w omega -
V_x) / |V_x|``, ``alpha = delta - atan((v + x_i r) / (u - y_i r))`` (eqs 4.20-4.21), forces from
the Magic Formula under combined slip, rotated by each wheel's steer angle (the vehicle's
``steer_front`` and ``steer_rear`` times the steer input).

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import numpy as np

from hydronet.circuit.components import CORNERS
from hydronet.statics.model import SuspensionModel
from hydronet.timedomain.network import NonlinearNetwork
from hydronet.timedomain.tyres import BAKKER_1987, MagicFormula, tyre_model

BODY = ("X", "Y", "psi", "u", "v", "r", "z", "z_dot", "phi", "phi_dot", "theta", "theta_dot")

SCALE = {"displacement": 1e-2, "rate": 1e-2, "pressure": 1e6, "flow": 1e-3}
"""The magnitude below which a state's error is judged absolutely, not relatively: the
integrators' absolute tolerance is the relative tolerance times it (m and rad; m/s and
rad/s; Pa; m^3/s), so at rtol 1e-6 a strut is resolved to 0.01 um and a pitch rate to
6e-7 deg/s, below anything a run reports. (A tolerance fixed at 1e-9 for every mechanical
state, whatever rtol, resolved those a hundred times finer at rtol 1e-6 and left a pipe
flow, at 1 m^3/s, unresolved.) The rates' scale is set by the smallest metric the
integrator tests hold to 1e-4: the weighted pitch acceleration of a constant-radius run
(about 1e-3 rad/s^2), which a rate scale of 0.1 misses by 1.4e-6 rad/s^2."""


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
    """

    def __init__(self, model: SuspensionModel, tyre: MagicFormula | None = None,
                 mu: float = 1.0):
        v = model.circuit.vehicle
        missing = [f for f in ("yaw_inertia", "roll_yaw_product", "wheel_spin_inertia",
                               "wheel_radius", "cg_to_roll_axis", "cg_height")
                   if getattr(v, f) is None]
        if missing:
            from hydronet.errors import HydronetError
            raise HydronetError(f"vehicle {v.name} lacks {', '.join(missing)} for the 14-DOF "
                                "model; use suv-14dof or add them to the vehicle file")
        tyre = tyre if tyre is not None else tyre_model(getattr(v, "tyre", None)
                                                        or BAKKER_1987.name)
        self.model, self.vehicle, self.tyre, self.mu = model, v, tyre, mu
        self.network = NonlinearNetwork(model)
        pos = np.array([v.corner_position(c) for c in CORNERS])
        self.x, self.y = pos[:, 0], pos[:, 1]
        self.m_u = np.array([v.unsprung_mass_front] * 2 + [v.unsprung_mass_rear] * 2)
        self.steer_gain = np.array([v.steer_front] * 2 + [v.steer_rear] * 2)  # per corner
        self.mass = v.sprung_mass + self.m_u.sum()
        loads = v.static_corner_loads()
        self.fz_static = np.array([loads[c] for c in CORNERS]) + self.m_u * v.gravity
        inertia = np.array([[v.roll_inertia, -v.roll_yaw_product],
                            [-v.roll_yaw_product, v.yaw_inertia]])
        self.roll_yaw_inv = np.linalg.inv(inertia)
        self.n_net = self.network.size
        self.size = len(BODY) + 12 + self.n_net

    def state_scale(self) -> np.ndarray:
        """Each state's :data:`SCALE`: the integrators' absolute tolerance is the relative
        tolerance times it.

        Returns
        -------
        numpy.ndarray, shape (size,)
            In each state's unit (m, rad, m/s, rad/s, Pa, m^3/s), ordered as
            :meth:`initial_state`.
        """
        body = [SCALE["rate" if name in ("u", "v", "r") or name.endswith("_dot")
                      else "displacement"] for name in BODY]
        wheels = [SCALE["displacement"]] * 4 + [SCALE["rate"]] * 8   # verticals, rates, spins
        net = self.network
        n_p = len(net.compliant)
        hydraulic = [SCALE["pressure"]] * n_p + [SCALE["flow"]] * (net.size - n_p)
        return np.array(body + wheels + hydraulic)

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
            spins (rad/s), then the network's static state (Pa, m^3/s).
        """
        y0 = np.zeros(self.size)
        y0[3] = speed
        y0[len(BODY) + 8:len(BODY) + 12] = speed / self.vehicle.wheel_radius
        y0[len(BODY) + 12:] = self.network.initial_state()
        return y0

    def evaluate(self, t: float, y: np.ndarray, steer: float, torque: np.ndarray,
                 road: np.ndarray):
        """``(dy/dt, outputs)`` at time ``t`` for steer input ``steer`` (rad of road-wheel angle
        at gain 1), wheel torques ``torque`` (N m, drive positive) and road heights ``road`` (m).

        Parameters
        ----------
        t : float
            Time (s).
        y : numpy.ndarray, shape (size,)
            State, ordered as :meth:`initial_state`: body (X, Y in m; psi in rad; u, v in
            m/s; r in rad/s; z in m, z_dot in m/s; phi, theta in rad and their rates in
            rad/s), wheel verticals (m), their rates (m/s), wheel spins (rad/s), network
            pressures (Pa, absolute) and pipe flows (m^3/s).
        steer : float
            Steer input (rad); each wheel turns by its axle's steer gain times it.
        torque : numpy.ndarray, shape (4,)
            Net wheel torque FL, FR, RL, RR (N m, forward positive; brakes already applied).
        road : numpy.ndarray, shape (4,)
            Road height under each wheel (m).

        Returns
        -------
        tuple
            ``(dydt, outputs)``: the state rates, and a dict of derived quantities:
            ``tyre_load`` (N), ``strut_force`` (N), ``deflection`` (m), ``kappa`` (-),
            ``alpha`` (rad), ``fx`` and ``fy`` (N, body axes), ``lateral_acc`` and
            ``longitudinal_acc`` (m/s^2), ``heave_acc`` (m/s^2), ``roll_acc`` and
            ``pitch_acc`` (rad/s^2), ``pressures`` (Pa, every net).
        """
        v = self.vehicle
        psi, u, vy, r, z, zd, phi, phid, th, thd = y[2:12]
        zw, zwd, om = y[12:16], y[16:20], y[20:24]
        net_state = y[24:]
        body = z + self.y * phi - self.x * th
        body_d = zd + self.y * phid - self.x * thd
        xs, xsd = zw - body, zwd - body_d
        net_rates, f_hyd, pressures = self.network.rates(net_state, xsd, t)
        strut = self.network.mechanical_force(xs, xsd) + f_hyd  # dF_i, N
        fz = np.maximum(0.0, self.fz_static + v.tyre_rate * (road - zw))
        delta = self.steer_gain * steer
        vx_b, vy_b = u - self.y * r, vy + self.x * r
        cd, sd = np.cos(delta), np.sin(delta)
        vxw = vx_b * cd + vy_b * sd
        denom = np.maximum(np.abs(vxw), 0.5)
        kappa = (v.wheel_radius * om - vxw) / denom
        alpha = delta - np.arctan2(vy_b, np.maximum(vx_b, 0.5))
        fxw, fyw = self.tyre.combined(kappa, alpha, fz, self.mu)
        fx = fxw * cd - fyw * sd
        fy = fxw * sd + fyw * cd
        sfx, sfy = fx.sum(), fy.sum()
        g, ms = v.gravity, v.sprung_mass
        du = sfx / self.mass + vy * r
        dv = sfy / self.mass - u * r
        ddz = strut.sum() / ms
        mx = (self.y * strut).sum() + v.cg_to_roll_axis * sfy + ms * g * v.cg_to_roll_axis * phi
        mz = (self.x * fy - self.y * fx).sum()
        ddphi, dr = self.roll_yaw_inv @ np.array([mx, mz])
        my = -(self.x * strut).sum() - v.cg_height * sfx + ms * g * v.cg_height * th
        ddth = my / v.pitch_inertia
        ddzw = (-strut + fz - self.fz_static) / self.m_u
        dom = (torque - v.wheel_radius * fxw) / v.wheel_spin_inertia
        dX = u * np.cos(psi) - vy * np.sin(psi)
        dY = u * np.sin(psi) + vy * np.cos(psi)
        dydt = np.concatenate([[dX, dY, r, du, dv, dr, zd, ddz, phid, ddphi, thd, ddth],
                               zwd, ddzw, dom, net_rates])
        outputs = {"tyre_load": fz, "strut_force": strut, "deflection": xs,
                   "kappa": kappa, "alpha": alpha, "fx": fx, "fy": fy,
                   "lateral_acc": dv + u * r, "longitudinal_acc": du - vy * r,
                   "heave_acc": ddz, "roll_acc": ddphi, "pitch_acc": ddth,
                   "pressures": pressures}
        return dydt, outputs
