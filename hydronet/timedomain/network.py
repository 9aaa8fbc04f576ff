"""The nonlinear hydraulic network for time-domain simulation (one design).

States: the absolute pressure of every net with compliance (the internal nodes of segmented
pipes among them), the flow of every pipe branch, and the flow and series pressure of every
mode of a distributed pipe (:mod:`hydronet.linear.pipemodels`).
Gas follows ``p V^gamma = const`` in every accumulator (an accumulator whose pressure falls
below its precharge is empty and adds no compliance); oil adds ``V_oil / beta``. Valves
follow their own curves (linear, orifice, table). Nets without compliance form trees that
hang from one compliant net through one valve each: their flows follow from the chambers
(conservation, leaf to root) and their pressures from the valve curves (root to leaf).
Valves between two compliant nets pass the flow their curve gives for the pressure
difference.

Sign conventions as in :mod:`hydronet.linear.coupler`: ``G_n X'`` is the oil the chambers push into
net ``n``; strut forces are ``G_n^T (p - p_static)`` (changes from the static state).

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import numpy as np

from hydronet.errors import ConnectivityError, NumericalError
from hydronet.linear.pipemodels import realise
from hydronet.numbers import as_number, interp, signed_root
from hydronet.statics.model import SuspensionModel
from hydronet.statics.numeric import compile_expressions

VAPOUR = 2.0e3  # Pa, absolute: below this the oil cavitates


class NonlinearNetwork:
    """Right-hand side of the nonlinear network of one design.

    Parameters
    ----------
    model : SuspensionModel
        One design (no array-valued parameters).
    """

    def __init__(self, model: SuspensionModel):
        der = model.derivation
        net = model.circuit.network
        self.names = list(net.nets)
        index = {n: i for i, n in enumerate(self.names)}
        parts = network_parts(der)(model.values)   # compiled once per topology
        # complex where the parameters carry a complex-step tangent (calibration's Jacobian)
        self.g = as_number(parts["g"]).reshape(len(self.names), 4) if self.names \
            else np.zeros((0, 4))
        self.k_bars = as_number(parts["k_bars"]).reshape(4, 4)
        self.corner_elements = []  # (component, corner indices): springs, dampers, stops
        from hydronet.circuit.components import CORNERS
        for comp in model.circuit.components.values():
            if hasattr(comp, "force") and "corners" in comp.values:
                idx = [CORNERS.index(c) for c in comp.values["corners"]]
                self.corner_elements.append((comp, idx, getattr(comp, "quantity", "")))
        self.p_static = as_number([model.states[net.volume_of_net(n).name].pressure
                                   for n in self.names])
        self.gases: list[list[tuple[str, float, float, float]]] = []  # (name, pre, V_pre, gamma)
        oils = []
        fluid = net.fluid
        for name in self.names:
            self.gases.append([(a.name, a.get("precharge"), a.get("volume"), a.get("gamma"))
                               for a in net.net_accumulators(name)])
            oil = sum(net.components[p.split(".")[0]].get("dead_volume", 0.0)
                      for p in net.nets[name])
            oils.append(oil / fluid.bulk_modulus if fluid.bulk_modulus else 0.0)
        self.pipes = []   # flow branches (component, a, b, R, I): the flow leaves a, enters b
        self.modes = []   # branches with a compliance in series (component, a, b, sign, R, I, C)
        self.branch_names = []   # each branch's name (PipeNetwork.branch_names)
        self.mode_names = []     # each mode's name (pipe:mode_k)
        self.node_end = {}       # a pipe's internal node -> the net at its end a
        for comp, a, b in net.two_ports:
            if comp.type_name != "pipe":
                continue
            parts = realise(comp, fluid)
            nodes = [index[a], index[b]]
            for c, node in zip(parts.node_compliance, parts.node_names()):
                nodes.append(len(self.names))
                self.node_end[len(self.names)] = index[a]
                self.names.append(node)
                self.gases.append([])
                oils.append(c)
            self.p_static = np.append(self.p_static, [self.p_static[index[a]]]
                                      * len(parts.node_compliance))
            oils[index[a]] += parts.end_compliance
            oils[index[b]] += parts.end_compliance
            for br, name in zip(parts.branches, parts.branch_names()):
                if br.compliance is None:
                    self.pipes.append((comp, nodes[br.a], nodes[br.b], br.resistance,
                                       br.inertance))
                    self.branch_names.append(name)
                else:
                    self.modes.append((comp, nodes[br.a], nodes[br.b], br.sign, br.resistance,
                                       br.inertance, br.compliance))
                    self.mode_names.append(name)
        self.g = np.concatenate([self.g, np.zeros((len(self.names) - len(net.nets), 4),
                                                  self.g.dtype)]) if self.names else self.g
        self.oil = as_number(oils) if oils else np.zeros(0)
        self.compliant = [i for i in range(len(self.names))
                          if self.gases[i] or np.real(self.oil[i]) > 0]
        valves = [(c, index[a], index[b]) for c, a, b in net.two_ports if c.type_name != "pipe"]
        self.between = [(c, a, b) for c, a, b in valves
                        if a in self.compliant and b in self.compliant]
        self.order = self._trees(valves)
        # complex-step tangents anywhere (calibration's Jacobian): compute in complex
        self._complex = any(np.iscomplexobj(v) for v in (self.g, self.p_static, self.oil)) or \
            any(np.iscomplexobj(v) for c in model.circuit.components.values()
                for v in c.values.values()) or \
            any(np.iscomplexobj(x) for _, _, _, r, i in self.pipes for x in (r, i))

    def _trees(self, valves):
        """Valves into nets without compliance, ordered leaf to root: (valve, child, parent,
        sign) with ``sign`` +1 when the flow child -> parent is the valve's a -> b."""
        algebraic = set(range(len(self.names))) - set(self.compliant)
        edges = [(c, a, b) for c, a, b in valves if a in algebraic or b in algebraic]
        order, settled = [], set(self.compliant)
        remaining = list(edges)
        while remaining:  # attach nets to the settled set one valve at a time (root to leaf)
            progress = False
            for c, a, b in list(remaining):
                if (a in settled) == (b in settled):
                    continue
                child, parent = (b, a) if a in settled else (a, b)
                order.append((c, child, parent, +1 if child == a else -1))
                settled.add(child)
                remaining.remove((c, a, b))
                progress = True
            if not progress:
                names = ", ".join(self.names[i] for i in sorted(algebraic - settled)) or \
                    ", ".join(c.name for c, _, _ in remaining)
                raise ConnectivityError(f"nets {names}: nets without compliance joined by "
                                        "valves to more than one compliant net (or in a loop) "
                                        "are valid, and the linear models handle them, but the "
                                        "time-domain model does not yet; give them some oil "
                                        "compliance (dead_volume and [fluid] bulk_modulus)")
        missing = algebraic - settled
        if missing:
            raise ConnectivityError(f"nets {', '.join(self.names[i] for i in sorted(missing))} "
                                    "have no compliance and no valve to a compliant net")
        return order[::-1]  # leaf to root

    @property
    def size(self) -> int:
        """Number of states: compliant-net pressures, pipe flows, then each mode's flow and
        series pressure."""
        return len(self.compliant) + len(self.pipes) + 2 * len(self.modes)

    def pressure_states(self) -> np.ndarray:
        """Which states are pressures (Pa; the others are flows, m^3/s), for tolerances.

        Returns
        -------
        ndarray of bool, shape (size,)
        """
        return np.array([True] * len(self.compliant) + [False] * len(self.pipes)
                        + [False, True] * len(self.modes), bool)

    def initial_state(self) -> np.ndarray:
        """The static state: compliant-net pressures at their static values (Pa, absolute),
        zero flows (m^3/s) and uncharged series compliances (Pa, from static)."""
        return np.concatenate([self.p_static[self.compliant],
                               np.zeros(len(self.pipes) + 2 * len(self.modes))])

    def compliance(self, i: int, p: float, t: float, strict: bool = True) -> float:
        """dV/dp of net ``i`` at pressure ``p`` (m^3/Pa).

        ``strict=False`` (the integrator's trial stages) returns a bounded floor instead of
        raising where the accumulators are empty; accepted states are checked strictly.

        Parameters
        ----------
        i : int
            Index of the net in :attr:`names` (dimensionless); a compliant one.
        p : float
            Absolute pressure of the net (Pa).
        t : float
            Time (s), for the error message.
        strict : bool
            Raise where the net has no compliance left instead of returning the floor
            (1/1000 of the accumulators' compliance at precharge).

        Returns
        -------
        float
            Oil compliance plus that of every accumulator above its precharge (m^3/Pa).

        Raises
        ------
        NumericalError
            With ``strict``, when every accumulator of the net is empty.
        """
        c = self.oil[i]
        for _, pre, v_pre, gamma in self.gases[i]:
            if p.real > pre.real:  # real parts: a complex-step tangent rides along
                c += v_pre * (pre / p) ** (1 / gamma) / (gamma * p)
        if c.real <= 0 and not strict:  # a bounded stiffness for trial states (1000x the gas's)
            return 1e-3 * sum(v_pre / (gamma * pre) for _, pre, v_pre, gamma in self.gases[i])
        if c.real <= 0:
            names = ", ".join(g[0] for g in self.gases[i])
            raise NumericalError(f"accumulator {names} on net {self.names[i]} is empty at "
                                 f"t = {t:.4g} s (pressure {p:.4g} Pa below precharge)",
                                 component=names, at=t)
        return c

    def check(self, state: np.ndarray, t: float) -> None:
        """Raise :class:`NumericalError` if an accepted state is unphysical: a pressure below
        vapour or absurdly high, or an empty accumulator.

        Parameters
        ----------
        state : numpy.ndarray
            Network state: compliant-net pressures (Pa, absolute), pipe branch flows (m^3/s),
            then each mode's flow (m^3/s) and series pressure (Pa), as :attr:`size` orders.
        t : float
            Time (s), for the error message.

        Raises
        ------
        NumericalError
            Naming the net or accumulator and the time.
        """
        for k, i in enumerate(self.compliant):
            p = np.real(state[k])
            if p < VAPOUR or p > 1e3 * max(np.real(self.p_static[i]), 1e5):
                raise NumericalError(f"net {self.names[i]}: pressure {p:.4g} Pa at t = "
                                     f"{t:.4g} s is outside the physical range (below vapour "
                                     "or gas compressed to nothing)", component=self.names[i],
                                     at=t)
            self.compliance(i, p, t, strict=True)

    def rates(self, state: np.ndarray, xdot: np.ndarray, t: float = 0.0):
        """``(d state / dt, hydraulic strut forces (N), all net pressures (Pa))``.

        Evaluated at any state the integrator tries; :meth:`check` judges accepted ones.

        Parameters
        ----------
        state : numpy.ndarray
            Network state: compliant-net pressures (Pa, absolute), pipe branch flows (m^3/s),
            then each mode's flow (m^3/s) and series pressure (Pa), as :attr:`size` orders.
        xdot : numpy.ndarray, shape (4,)
            Strut deflection rates FL, FR, RL, RR (m/s, bump positive).
        t : float
            Time (s), for error messages.

        Returns
        -------
        tuple
            ``(dstate, force, p)``: state rates (Pa/s, then m^3/s^2), hydraulic strut forces
            FL..RR as changes from the static state (N), and the absolute pressure of every
            net (Pa).
        """
        nc, npipe = len(self.compliant), len(self.pipes)
        p = np.zeros(len(self.names), complex if self._complex or np.iscomplexobj(state)
                     else float)
        p[self.compliant] = state[:nc]
        flows = state[nc:nc + npipe]
        modes = state[nc + npipe:].reshape(-1, 2)   # (flow, series pressure) of each mode
        inflow = (self.g @ xdot).astype(p.dtype)  # oil pushed in by the chambers
        for j, (_, a, b, _, _) in enumerate(self.pipes):
            inflow[a] -= flows[j]
            inflow[b] += flows[j]
        for m, (_, a, b, sign, _, _, _) in enumerate(self.modes):
            inflow[a] -= modes[m, 0]
            inflow[b] += sign * modes[m, 0]
        valve_flow = {}
        for c, child, parent, sign in self.order:  # leaf to root: conservation
            q = inflow[child]  # everything entering the child leaves through this valve
            inflow[parent] += q
            inflow[child] = 0.0
            valve_flow[c.name] = (q, child, parent, sign)
        for c, child, parent, sign in reversed(self.order):  # root to leaf: pressures
            q = valve_flow[c.name][0]
            dp = c.pressure_drop(sign * q)[()]  # p_a - p_b for flow a -> b
            p[child] = p[parent] + sign * dp
        for c, a, b in self.between:
            q = _flow(c, p[a] - p[b])
            inflow[a] -= q
            inflow[b] += q
        pdot = np.array([inflow[i] / self.compliance(
            i, p[i] if p[i].real > VAPOUR else VAPOUR, t, strict=False)
            for i in self.compliant], p.dtype)
        qdot = np.array([(p[a] - p[b] - r * flows[j]) / inert
                         for j, (_, a, b, r, inert) in enumerate(self.pipes)], p.dtype)
        dp = p - self.p_static
        mdot = np.array([((dp[a] - sign * dp[b] - modes[m, 1] - r * modes[m, 0]) / inert,
                          modes[m, 0] / c)
                         for m, (_, a, b, sign, r, inert, c) in enumerate(self.modes)],
                        p.dtype).reshape(-1)
        force = self.g.T @ dp if len(p) else np.zeros(4)
        return np.concatenate([pdot, qdot, mdot]), force, p

    def mechanical_force(self, x: np.ndarray, xdot: np.ndarray) -> np.ndarray:
        """Springs and dampers (linear or tabulated), bump stops and anti-roll bars (N),
        from the static state.

        Parameters
        ----------
        x : numpy.ndarray, shape (..., 4)
            Strut deflections FL, FR, RL, RR from the static state (m, bump positive).
        xdot : numpy.ndarray, shape (..., 4)
            Strut deflection rates (m/s), for the dampers.

        Returns
        -------
        numpy.ndarray, shape (..., 4)
            Mechanical strut force change at each corner (N).
        """
        x, xdot = np.asarray(x), np.asarray(xdot)
        f = (x @ self.k_bars.T).astype(complex if self._complex else float)
        for comp, idx, quantity in self.corner_elements:
            f[..., idx] += comp.force(xdot[..., idx] if quantity == "damping" else x[..., idx])
        return f


def _flow(valve, dp: float) -> float:
    """Flow a -> b (m^3/s) through ``valve`` at pressure drop ``dp`` (inverse curve)."""
    model = valve.model
    if model == "linear":
        return dp / valve.values["resistance"]
    if model == "orifice":
        k = valve.values["coefficient"] if np.real(dp) >= 0 else valve.values.get(
            "coefficient_rebound", valve.values["coefficient"])
        return signed_root(dp / k)[()]
    q = np.asarray(valve.values["flow"], float)
    d = np.asarray(valve.values["pressure_drop"], float)
    d0 = np.interp(0.0, q, d)
    return interp(dp, d - d0, q)[()]


def network_parts(der):
    """``G_nets`` and ``K_bars`` of a derivation as one compiled function of the parameter
    values, made once per derivation (designs of one topology share it).

    Parameters
    ----------
    der : Derivation
        The topology's symbolic derivation.

    Returns
    -------
    callable
        Parameter values (SI) -> ``{"g": G_nets (m^2), "k_bars": K_bars (N/m)}``.
    """
    fn = der.__dict__.get("_network_parts")
    if fn is None:
        fn = compile_expressions({"g": der.G_nets, "k_bars": der.K_bars})
        der.__dict__["_network_parts"] = fn
    return fn
