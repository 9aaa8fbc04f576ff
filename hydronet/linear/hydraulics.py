"""The linear hydraulic network of the dynamic model: nets as pressure nodes.

Each net (ports joined by lossless lines) has a compliance ``c`` (m^3/Pa): its accumulators'
gas, linearised at the working point (``polytropic``: ``V / (gamma p)``; ``thesis``:
``p_pre V_pre / p**2``), plus its oil over the bulk modulus (chamber dead volumes) and the
compliance its pipes put at their ends. Valves join nets through a resistance; pipes are the
branches of their model (:mod:`hydronet.linear.pipemodels`: a resistance and an inertance,
their flow a state, some with a compliance in series, a pressure state), with the internal
nodes of segmented pipes as nets of their own. Chambers push ``G_n dX/dt`` of oil into the
nets.

Stage: linear; may import hydronet.statics and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hydronet.errors import ConnectivityError
from hydronet.linear.pipemodels import realise
from hydronet.numbers import as_number, dtype_of
from hydronet.statics.model import SuspensionModel
from hydronet.statics.numeric import compile_expressions


@dataclass
class LinearNetwork:
    """Numbers of the linear network of one design or a batch (leading batch axes).

    Attributes
    ----------
    nets : list of str
        Net names, in the circuit file's order (the index of every net axis), then the
        internal nodes of segmented pipes (``PIPE:k``).
    injection : ndarray (*batch, nets, 4)
        ``G_n``: oil pushed into each net per unit strut deflection (m^2).
    compliance : ndarray (*batch, nets)
        m^3/Pa; zero for a net without accumulator or compressible oil.
    valves, pipes : list of (name, net index a, net index b)
        The two-ports joining nets: valves, and the flow branches of the pipes
        (:mod:`hydronet.linear.pipemodels`; a lumped pipe is one branch named after it).
    resistance : ndarray (*batch, valves)
        Valve resistances (Pa s/m^3).
    pipe_resistance, inertance : ndarray (*batch, pipes)
        Pa s/m^3 and kg/m^4.
    pipe_sign : ndarray (pipes,)
        +1: the branch passes its flow from net a to net b; -1: it draws it from both.
    series : list of int
        The branches with a compliance in series (a pressure state each).
    series_compliance : ndarray (*batch, series)
        m^3/Pa.
    lines : list of (PipeNetwork, net index a, net index b)
        The distributed pipes, for the exact frequency response.
    """

    nets: list[str]
    injection: np.ndarray
    compliance: np.ndarray
    valves: list[tuple[str, int, int]]
    resistance: np.ndarray
    pipes: list[tuple[str, int, int]]
    pipe_resistance: np.ndarray
    inertance: np.ndarray
    pipe_sign: np.ndarray = field(default_factory=lambda: np.zeros(0))
    series: list[int] = field(default_factory=list)
    series_compliance: np.ndarray = field(default_factory=lambda: np.zeros(0))
    lines: list = field(default_factory=list)

    @property
    def batch(self) -> tuple[int, ...]:
        """Broadcast batch shape of every array of the network."""
        return np.broadcast_shapes(self.injection.shape[:-2], self.compliance.shape[:-1],
                                   self.resistance.shape[:-1], self.pipe_resistance.shape[:-1],
                                   self.inertance.shape[:-1],
                                   self.series_compliance.shape[:-1])

    def broadcast(self, batch: tuple[int, ...]) -> "LinearNetwork":
        """The same network with every array broadcast to ``batch``.

        Parameters
        ----------
        batch : tuple of int
            Leading batch shape (dimensionless counts of designs), broadcast-compatible with
            :attr:`batch`.

        Returns
        -------
        LinearNetwork
            Read-only broadcast views of the arrays; names and index lists are shared.
        """
        b = lambda x, tail: np.broadcast_to(x, batch + x.shape[len(x.shape) - tail:])  # noqa: E731
        return LinearNetwork(self.nets, b(self.injection, 2), b(self.compliance, 1),
                             self.valves, b(self.resistance, 1), self.pipes,
                             b(self.pipe_resistance, 1), b(self.inertance, 1), self.pipe_sign,
                             self.series, b(self.series_compliance, 1), self.lines)

    def edges_of(self, net: int) -> int:
        """Number of valves and pipes ending at net ``net``.

        Parameters
        ----------
        net : int
            Index of the net in :attr:`nets` (dimensionless).

        Returns
        -------
        int
            Count of two-ports with an end at that net.
        """
        return sum(net in (a, b) for _, a, b in self.valves + self.pipes)


def linear_network(model: SuspensionModel, injection: np.ndarray) -> LinearNetwork:
    """The linear network of ``model`` (batch-aware), given the evaluated ``G_nets``.

    Parameters
    ----------
    model : SuspensionModel
        The suspension at its working point (one design or a batch); its
        ``linearisation`` chooses the gas compliance (see the module docstring).
    injection : ndarray (*batch, nets, 4)
        ``G_nets`` evaluated at the working point: oil pushed into each net per unit strut
        deflection (m^2), nets in the circuit file's order, corners FL, FR, RL, RR.

    Returns
    -------
    LinearNetwork
        Compliances (m^3/Pa), valve and pipe resistances (Pa s/m^3) and pipe inertances
        (kg/m^4) with the broadcast batch shape of the model and ``injection``.
    """
    net = model.circuit.network
    fluid = net.fluid
    names = list(net.nets)
    index = {n: i for i, n in enumerate(names)}
    piped = [(realise(c, fluid), index[a], index[b]) for c, a, b in net.two_ports
             if c.type_name == "pipe"]
    for pn, _, _ in piped:
        names += pn.node_names()
    shapes = [np.shape(s.pressure) for s in model.states.values()] + [
        np.shape(g.volume) for s in model.states.values() for g in s.gases] + [
        np.shape(x) for pn, _, _ in piped for x in pn.node_compliance]
    batch = np.broadcast_shapes(injection.shape[:-2], *shapes)
    compliance = np.zeros(batch + (len(names),), dtype=dtype_of(
        *[s.pressure for s in model.states.values()],
        *[g.volume for s in model.states.values() for g in s.gases],
        *[v for c in net.components.values() for v in c.values.values()
          if isinstance(v, (complex, np.ndarray))],
        *[v for v in (fluid.bulk_modulus, fluid.density, fluid.viscosity) if v is not None]))
    for i, name in enumerate(net.nets):
        vol = net.volume_of_net(name)
        state = model.states[vol.name]
        p = state.pressure
        for acc in net.net_accumulators(name):
            g = next(x for x in state.gases if x.name == acc.name)
            if model.linearisation == "polytropic":
                compliance[..., i] += g.volume / (g.gamma * p)
            else:
                compliance[..., i] += g.precharge * g.precharge_volume / p**2
        if fluid.bulk_modulus:
            oil = sum(net.components[port.split(".")[0]].get("dead_volume", 0.0)
                      for port in net.nets[name])
            compliance[..., i] += oil / fluid.bulk_modulus
    valves, res = [], []
    for comp, a, b in net.two_ports:
        if comp.type_name != "pipe":
            valves.append((comp.name, index[a], index[b]))
            res.append(comp.linear_resistance(fluid))
    pipes, pres, inert, signs, series, scomp, lines = [], [], [], [], [], [], []
    first = len(net.nets)
    for pn, a, b in piped:
        nodes = [a, b] + list(range(first, first + len(pn.node_compliance)))
        first += len(pn.node_compliance)
        compliance[..., a] += pn.end_compliance
        compliance[..., b] += pn.end_compliance
        for k, c in enumerate(pn.node_compliance):
            compliance[..., nodes[2 + k]] += c
        for br, label in zip(pn.branches, pn.branch_names()):
            if br.compliance is not None:
                series.append(len(pipes))
                scomp.append(br.compliance)
            pipes.append((label, nodes[br.a], nodes[br.b]))
            pres.append(br.resistance)
            inert.append(br.inertance)
            signs.append(br.sign)
        if pn.model == "distributed":
            lines.append((pn, a, b))
    rbatch = np.broadcast_shapes(batch, *[np.shape(x) for x in res + pres + inert + scomp])
    stack = lambda xs: np.stack([np.broadcast_to(as_number(x), rbatch) for x in xs],  # noqa: E731
                                axis=-1) if xs else np.zeros(batch + (0,))
    inject = np.concatenate([injection, np.zeros(injection.shape[:-2] + (
        len(names) - len(net.nets), 4))], axis=-2)
    return LinearNetwork(names, inject, compliance, valves, stack(res), pipes, stack(pres),
                         stack(inert), np.asarray(signs, float), series, stack(scomp), lines)


def primitives(model: SuspensionModel):
    """Compiled strut-space primitives of the coupler: K_mech, C_mech and G_nets.

    The compiled function is cached on the model's derivation, so every model sharing that
    derivation (every chunk of a sweep) reuses it.

    Parameters
    ----------
    model : SuspensionModel
        The suspension whose symbolic derivation is compiled.

    Returns
    -------
    Compiled
        Called with parameter values (a mapping name -> number or array, SI units), returns
        ``K_mech`` (springs and anti-roll bars, ``(*batch, 4, 4)``, N/m), ``C_mech`` (shock
        absorbers, ``(*batch, 4, 4)``, N s/m) and ``G_nets`` (``(*batch, nets, 4)``, m^2).
    """
    der = model.derivation
    cache = der.__dict__.setdefault("_coupler_primitives", {})
    if "fn" not in cache:
        cache["fn"] = compile_expressions({"K_mech": der.K_springs + der.K_bars,
                                           "C_mech": der.C_dampers, "G_nets": der.G_nets})
    return cache["fn"]


@dataclass
class NetworkBlocks:
    """The linear network's equations with the nets without compliance eliminated.

    With ``X'`` the strut rates (m/s), ``p`` the state nets' pressure changes (Pa) and ``Q``
    the pipe flows (m^3/s)::

        c_s p'  = J_x X' + J_p p + J_q Q        state nets (compliance c_s)
        I Q'    = H_x X' + H_p p + H_q Q        pipes (inertance I)
        F_hyd   = C_v X' + F_p p + F_q Q        strut forces (N), from the static state
        p_alg   = W_x X' + W_p p + W_q Q        the nets without compliance (Pa)

    Attributes
    ----------
    condensed, state_nets, algebraic : list of int
        Net indices: compliant nets condensed into stiffness (``auto``: no valve or pipe
        touches them), those with a pressure state, those without compliance.
    c_valve, f_p, f_q, j_x, j_p, j_q, h_x, h_p, h_q, w_x, w_p, w_q : numpy.ndarray
        The blocks above (batch axes first).
    """

    condensed: list[int]
    state_nets: list[int]
    algebraic: list[int]
    c_valve: np.ndarray
    f_p: np.ndarray
    f_q: np.ndarray
    j_x: np.ndarray
    j_p: np.ndarray
    j_q: np.ndarray
    h_x: np.ndarray
    h_p: np.ndarray
    h_q: np.ndarray
    w_x: np.ndarray
    w_p: np.ndarray
    w_q: np.ndarray


def network_blocks(net: LinearNetwork, hydraulics: str = "auto") -> NetworkBlocks:
    """Eliminate the nets without compliance from the linear network.

    Parameters
    ----------
    net : LinearNetwork
        With its batch broadcast (:meth:`LinearNetwork.broadcast`).
    hydraulics : {"auto", "states", "condensed"}
        Which compliant nets keep a pressure state (see
        :func:`hydronet.linear.coupler.couple`).

    Returns
    -------
    NetworkBlocks

    Raises
    ------
    ConnectivityError
        When the compliance is zero for part of a batch only, when ``condensed`` meets a net
        that needs a state, or when nets without compliance reach the rest only through
        pipes.
    """
    batch = net.batch
    comp = net.compliance
    has_c = np.all(comp.real > 0, axis=tuple(range(comp.ndim - 1))) if comp.size else np.zeros(0, bool)
    if comp.size and np.any(np.any(comp.real > 0, axis=tuple(range(comp.ndim - 1))) & ~has_c):
        raise ConnectivityError("a net's compliance is zero for some designs of the batch only")
    condensed = [i for i in range(len(net.nets))
                 if has_c[i] and hydraulics != "states" and net.edges_of(i) == 0]
    state_nets = [i for i in range(len(net.nets)) if has_c[i] and i not in condensed]
    if hydraulics == "condensed" and state_nets:
        raise ConnectivityError(
            f"hydraulics condensed: nets {', '.join(net.nets[i] for i in state_nets)} are "
            "touched by valves or pipes, so their pressures need states; use auto or states")
    algebraic = [i for i in range(len(net.nets)) if not has_c[i]]
    g = net.injection  # (*batch, nets, 4)
    # conductance Laplacian of the valves, pipe incidence
    nn = len(net.nets)
    kind = dtype_of(comp, net.resistance, net.pipe_resistance, net.inertance, g)
    lap = np.zeros(batch + (nn, nn), dtype=kind)
    for j, (_, a, b) in enumerate(net.valves):
        cond = 1.0 / net.resistance[..., j]
        lap[..., a, a] += cond
        lap[..., b, b] += cond
        lap[..., a, b] -= cond
        lap[..., b, a] -= cond
    e = np.zeros((nn, len(net.pipes)))
    for j, (_, a, b) in enumerate(net.pipes):
        e[a, j], e[b, j] = 1.0, -float(net.pipe_sign[j])

    s, a_ = state_nets, algebraic
    g_s, g_a = g[..., s, :], g[..., a_, :]
    if a_:
        l_aa = lap[..., a_, :][..., :, a_]
        if np.any(np.abs(np.linalg.det(l_aa)) == 0):
            stuck = [net.nets[i] for i in a_]
            raise ConnectivityError(
                f"nets {', '.join(stuck)} have no compliance and reach the rest only through "
                "pipes (or nothing), so their flow is fixed by the chambers: give [fluid] "
                "bulk_modulus (the oil's compliance), or join them to an accumulator")
        inv = np.linalg.inv(l_aa)
        w_x = inv @ g_a
        w_p = -inv @ lap[..., a_, :][..., :, s]
        w_q = -inv @ e[a_]
    else:
        w_x = np.zeros(batch + (0, 4))
        w_p = np.zeros(batch + (0, len(s)))
        w_q = np.zeros(batch + (0, len(net.pipes)))
    gt = lambda m: np.swapaxes(m, -1, -2)  # noqa: E731
    l_sa = lap[..., s, :][..., :, a_]
    return NetworkBlocks(
        condensed, state_nets, algebraic,
        c_valve=gt(g_a) @ w_x,                 # strut damping (N s/m)
        f_p=gt(g_s) + gt(g_a) @ w_p,           # strut force per state pressure
        f_q=gt(g_a) @ w_q,                     # strut force per pipe flow
        j_x=g_s - l_sa @ w_x,
        j_p=-lap[..., s, :][..., :, s] - l_sa @ w_p,
        j_q=-e[s] - l_sa @ w_q,
        h_x=gt(e[a_]) @ w_x,
        h_p=gt(e[s]) + gt(e[a_]) @ w_p,
        h_q=gt(e[a_]) @ w_q - _diag(net.pipe_resistance),
        w_x=w_x, w_p=w_p, w_q=w_q)


def _diag(x: np.ndarray) -> np.ndarray:
    out = np.zeros(x.shape + (x.shape[-1],), dtype=x.dtype)
    idx = np.arange(x.shape[-1])
    out[..., idx, idx] = x
    return out


