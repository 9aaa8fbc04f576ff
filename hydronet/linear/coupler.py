"""The coupler: any suspension network on any body model, as one linear state-space system.

Equations (strut deflections ``X = L q``, strut forces ``F`` resisting bump)::

    M q'' = -(L^T K_mech L + K_tyre) q - L^T C_mech L q' - L^T F_hyd + inputs
    c_n p_n' = G_n X' - (valve flows out of n) - (pipe flows out of n)     compliant nets
    0        = G_n X' - (valve flows out of n) - (pipe flows out of n)     nets without compliance
    I_j Q_j' = p_a - s_j p_b - R_j Q_j - p_cj,  C_j p_cj' = Q_j               pipe branches
    F_hyd    = G_n^T p

Nets without compliance are eliminated (their pressures follow algebraically: a damping
term). ``hydraulics="auto"`` turns each compliant net that no valve or pipe touches (no
resistance between its chambers and its accumulator) into an added stiffness
``G_n^T G_n / c_n`` instead of a pressure state; ``"states"`` keeps a pressure state for every
compliant net (the thesis's 16/18-state form, eqs 3.31, 6.26). Both give the same modes
(tested).

Each pipe is the branches of its model (:mod:`hydronet.linear.pipemodels`): a lumped pipe one
branch (``s_j = 1``, no ``p_c``), a segmented one a chain through internal nets, a distributed
one its modal expansion (odd modes draw from both ends, ``s_j = -1``, and have a compliance in
series). :func:`~hydronet.linear.response.frequency_response` replaces a distributed pipe's
modes by its exact four-pole matrix.

State vector: ``[q, q', p (state nets), Q (pipe branches), p_c (series compliances)]``.

Stage: linear; may import hydronet.statics and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from hydronet.circuit.components import CORNERS
from hydronet.errors import NumericalError
from hydronet.linear.bodies import BodyModel, body_model
from hydronet.linear.hydraulics import linear_network, network_blocks, primitives
from hydronet.numbers import dtype_of
from hydronet.statics.model import SuspensionModel

HYDRAULICS = ("auto", "states", "condensed")

ROAD_MODES = {"bounce": (1, 1, 1, 1), "roll": (1, -1, 1, -1), "pitch": (1, 1, -1, -1),
              "warp": (1, -1, -1, 1), "front_bump": (1, 1, 0, 0), "rear_bump": (0, 0, 1, 1)}
"""Road inputs shaped like the modes (m at each wheel per unit input), plus axle bumps."""


@dataclass
class LinearSystem:
    """``x' = A x + B u``, ``y = C x + D u`` with named states, inputs and outputs.

    Arrays carry leading batch axes for a batch of designs.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    input_units: dict[str, str] = field(default_factory=dict)
    output_units: dict[str, str] = field(default_factory=dict)
    body: BodyModel | None = None
    name: str = ""
    colour: str | None = None
    energy_weights: np.ndarray | None = None
    """Per state: twice the energy per unit squared amplitude (mass on velocities,
    compliance on pressures, inertance on pipe flows, zero on displacements)."""
    condensed_pressure: np.ndarray | None = None
    """``(*batch, condensed nets, n)``: pressure of each condensed net per unit coordinate
    (Pa/m, Pa/rad), ``p = G_n L q / c_n``; its oil and gas store ``c_n p^2 / 2`` (J), energy
    that the condensed stiffness holds in the mechanical potential. ``None`` or no rows when
    no net is condensed."""
    condensed_compliance: np.ndarray | None = None
    """``(*batch, condensed nets)``: compliance ``c_n`` of each condensed net (m^3/Pa)."""
    lines: list = field(default_factory=list)
    """Distributed pipes as ``(PipeNetwork, state of the net at a, state of the net at b)``:
    the frequency response corrects their modal branches to the exact line."""
    pipe_models: dict = field(default_factory=dict)
    """How many pipes each model has (``{"distributed": 8}``), for what is printed."""

    def designs(self, index) -> LinearSystem:
        """The designs ``index`` of the batch (a slice, ``None`` for a batch of one, ...).

        Parameters
        ----------
        index : slice, int, None or tuple
            A numpy index on the leading batch axes of every array (dimensionless).

        Returns
        -------
        LinearSystem
            The same names, units and body; every array (``A``, ``B``, ``C``, ``D``, energy
            weights, condensed pressures and compliances) indexed on its batch axes.
        """
        def pick(x):
            return None if x is None else x[index]

        return replace(self, A=self.A[index], B=self.B[index], C=self.C[index],
                       D=self.D[index], energy_weights=pick(self.energy_weights),
                       condensed_pressure=pick(self.condensed_pressure),
                       condensed_compliance=pick(self.condensed_compliance))

    @property
    def batch(self) -> tuple[int, ...]:
        """Leading batch shape of the matrices (``()`` for one design)."""
        return self.A.shape[:-2]

    def select(self, inputs=None, outputs=None) -> "LinearSystem":
        """The system restricted to some inputs and outputs (by name).

        Parameters
        ----------
        inputs : sequence of str, optional
            Names from :attr:`inputs` to keep, in the order given (every input when
            omitted or empty); each is in the unit of :attr:`input_units` (m or N m).
        outputs : sequence of str, optional
            Names from :attr:`outputs` to keep, in the order given (every output when
            omitted or empty); units in :attr:`output_units`.

        Returns
        -------
        LinearSystem
            Same ``A``, states, body, energy weights and condensed nets; ``B``, ``C`` and
            ``D`` restricted.
        """
        iu = [self.inputs.index(n) for n in (inputs or self.inputs)]
        iy = [self.outputs.index(n) for n in (outputs or self.outputs)]
        return replace(self, B=self.B[..., iu], C=self.C[..., iy, :],
                       D=self.D[..., iy, :][..., iu], inputs=tuple(self.inputs[i] for i in iu),
                       outputs=tuple(self.outputs[i] for i in iy))

    def to_scipy(self):
        """A :class:`scipy.signal.StateSpace` (one design).

        scipy's object has no names: states, inputs and outputs keep the order of
        :attr:`states`, :attr:`inputs` and :attr:`outputs` of this object.

        Returns
        -------
        scipy.signal.StateSpace
            Continuous-time, time in s; inputs and outputs in :attr:`input_units` and
            :attr:`output_units`.

        Raises
        ------
        ValueError
            For a batch of designs.
        """
        from scipy.signal import StateSpace

        if self.batch:
            raise ValueError("to_scipy() needs one design, not a batch")
        return StateSpace(self.A, self.B, self.C, self.D)

    def to_control(self):
        """A named ``control.StateSpace`` (python-control, an optional dependency; one design).

        Returns
        -------
        control.StateSpace
            With the state, input and output names of this system.
        """
        try:
            import control
        except ImportError:
            from hydronet.errors import HydronetError
            raise HydronetError("to_control needs python-control: pip install control") from None
        if self.batch:
            raise ValueError("to_control() needs one design, not a batch")
        return control.ss(self.A, self.B, self.C, self.D, states=list(self.states),
                          inputs=list(self.inputs), outputs=list(self.outputs),
                          name=self.name or None)

    def __repr__(self) -> str:
        batch = f", batch {self.batch}" if self.batch else ""
        return (f"LinearSystem({self.name!r}, {len(self.states)} states, {len(self.inputs)} "
                f"inputs, {len(self.outputs)} outputs, body {self.body.name!r}{batch})")

    def to_dict(self) -> dict:
        """JSON-ready matrices and names."""
        return {"name": self.name, "states": list(self.states), "inputs": list(self.inputs),
                "outputs": list(self.outputs), "A": self.A.tolist(), "B": self.B.tolist(),
                "C": self.C.tolist(), "D": self.D.tolist(),
                "input_units": self.input_units, "output_units": self.output_units}


def couple(model: SuspensionModel, body: str | BodyModel = "7dof",
           hydraulics: str = "auto", outputs: bool = True) -> LinearSystem:
    """The coupled linear model of a suspension on a body model.

    Parameters
    ----------
    model : SuspensionModel
        The suspension at its working point (one design or a batch).
    body : str or BodyModel
        ``"7dof"`` (default), ``"fixed-body"``, or a :class:`BodyModel`.
    hydraulics : {"auto", "states", "condensed"}
        ``auto``: nets that no valve or pipe touches become added stiffness, the others get
        a pressure state; ``states``: every compliant net gets a pressure state;
        ``condensed``: every compliant net becomes added stiffness (a
        :class:`ConnectivityError` when a valve or pipe touches one, whose pressure then
        needs a state).
    outputs : bool
        Build the output matrices ``C``, ``D`` (skip them for a modal sweep of a large
        batch: they are ``batch x outputs x states``).

    Returns
    -------
    LinearSystem
        States ``[q, q', p, Q]`` (m or rad, m/s or rad/s, Pa, m^3/s); inputs the road
        height under each corner ``road_FL`` ... ``road_RR`` and the mode-shaped road
        patterns of :data:`ROAD_MODES` (m), plus the body model's loads (N m); outputs
        (when ``outputs``) the body outputs (``heave`` m, ``roll`` and ``pitch`` rad for
        ``7dof``; none for ``fixed-body``) and their accelerations ``*_acc``, the strut
        deflections ``deflection_*`` (m, bump positive) and the dynamic tyre loads
        ``tyre_load_*`` (N); arrays with the batch shape of ``model`` first. The condensed
        nets' pressures per unit coordinate (Pa/m, Pa/rad) and compliances (m^3/Pa) ride along
        (:attr:`LinearSystem.condensed_pressure`), so that a mode's energy in their oil and gas
        can be told from the springs' (:mod:`hydronet.linear.energy`).

    Raises
    ------
    ConnectivityError
        For a net without compliance that reaches no compliant net through valves.
    """
    if hydraulics not in HYDRAULICS:
        raise ValueError(f"hydraulics must be one of {', '.join(HYDRAULICS)}")
    body = body if isinstance(body, BodyModel) else body_model(body, model.circuit.vehicle)
    prim = primitives(model)(model.values)
    net = linear_network(model, prim["G_nets"])
    batch = np.broadcast_shapes(prim["K_mech"].shape[:-2], net.batch)
    prim = {k: np.broadcast_to(v, batch + v.shape[-2:]) for k, v in prim.items()}
    net = net.broadcast(batch)
    n = body.n
    lk = body.corner_kinematics
    k_q = np.asarray(lk.T @ prim["K_mech"] @ lk, dtype=dtype_of(lk, prim["K_mech"],
                                                                 body.tyre_rate))
    c_q = lk.T @ prim["C_mech"] @ lk
    for i, dof in enumerate(body.wheel_dofs):
        k_q[..., dof, dof] += body.tyre_rate[i]

    blocks = network_blocks(net, hydraulics)
    comp, condensed, s = net.compliance, blocks.condensed, blocks.state_nets
    g = net.injection  # (*batch, nets, 4)
    for i in condensed:
        gi = g[..., i, :]
        k_q = k_q + lk.T @ (gi[..., :, None] * gi[..., None, :] / comp[..., i, None, None]) @ lk
    c_cond = comp[..., condensed]  # (*batch, condensed)
    p_cond = (g[..., condensed, :] @ lk) / c_cond[..., None]  # Pa per unit coordinate
    kind = dtype_of(k_q, c_q, blocks.j_p, blocks.h_q, body.mass, lk)
    c_valve, f_p, f_q = blocks.c_valve, blocks.f_p, blocks.f_q
    j_x, j_p, j_q, h_x, h_p, h_q = (blocks.j_x, blocks.j_p, blocks.j_q, blocks.h_x,
                                    blocks.h_p, blocks.h_q)

    ns, nq, nc = len(s), len(net.pipes), len(net.series)
    size = 2 * n + ns + nq + nc
    minv = np.linalg.inv(body.mass)
    amat = np.zeros(batch + (size, size), dtype=kind)
    iq, iv, ip = slice(0, n), slice(n, 2 * n), slice(2 * n, 2 * n + ns)
    iQ, ic = slice(2 * n + ns, 2 * n + ns + nq), slice(2 * n + ns + nq, size)
    amat[..., iq, iv] = np.eye(n)
    amat[..., iv, iq] = -minv @ k_q
    amat[..., iv, iv] = -minv @ (c_q + lk.T @ c_valve @ lk)
    amat[..., iv, ip] = -minv @ lk.T @ f_p
    amat[..., iv, iQ] = -minv @ lk.T @ f_q
    if ns:
        cinv = 1.0 / comp[..., s]
        amat[..., ip, iv] = cinv[..., :, None] * (j_x @ lk)
        amat[..., ip, ip] = cinv[..., :, None] * j_p
        amat[..., ip, iQ] = cinv[..., :, None] * j_q
    if nq:
        iinv = 1.0 / net.inertance
        amat[..., iQ, iv] = iinv[..., :, None] * (h_x @ lk)
        amat[..., iQ, ip] = iinv[..., :, None] * h_p
        amat[..., iQ, iQ] = iinv[..., :, None] * h_q
    for m, j in enumerate(net.series):  # a compliance in series: I Q' = ... - p_c, C p_c' = Q
        amat[..., 2 * n + ns + j, 2 * n + ns + nq + m] = -1.0 / net.inertance[..., j]
        amat[..., 2 * n + ns + nq + m, 2 * n + ns + j] = 1.0 / net.series_compliance[..., m]

    inputs, force = _inputs(body)
    bmat = np.zeros(batch + (size, len(inputs)), dtype=kind)
    bmat[..., iv, :] = minv @ force
    if outputs:
        out_names, units, cmat, dmat = _outputs(body, amat, bmat, inputs, n, size, lk)
    else:
        out_names, units = (), {}
        cmat, dmat = np.zeros(batch + (0, size)), np.zeros(batch + (0, len(inputs)))
    states = (tuple(body.dofs) + tuple(f"{d}_dot" for d in body.dofs)
              + tuple(f"p_{net.nets[i]}" for i in s) + tuple(f"Q_{p[0]}" for p in net.pipes)
              + tuple(f"p_{net.pipes[j][0]}" for j in net.series))
    input_units = {u: ("N m" if u.endswith("moment") else "m") for u in inputs}
    weights = np.zeros(batch + (size,), dtype=kind)  # energy per |state|^2 / 2: M, compliance, inertance
    weights[..., iv] = np.diag(body.mass)
    if ns:
        weights[..., ip] = comp[..., s]
    if nq:
        weights[..., iQ] = net.inertance
    if nc:
        weights[..., ic] = net.series_compliance
    for name, m in (("A", amat), ("B", bmat)):
        if not np.all(np.isfinite(m)):
            bad = np.argwhere(~np.isfinite(m))[0][-2:]
            raise NumericalError(
                f"the linear model of {model.circuit.name} is not finite ({name}[{states[bad[0]]}"
                f", {(states if name == 'A' else inputs)[bad[1]]}]): a parameter is too large "
                "or too small for this circuit; check its values", component=model.circuit.name)
    lines = [(pn, 2 * n + s.index(a), 2 * n + s.index(b)) for pn, a, b in net.lines]
    pipe_models: dict[str, int] = {}
    for comp in model.circuit.components.values():
        if comp.type_name == "pipe":
            pipe_models[comp.model] = pipe_models.get(comp.model, 0) + 1
    return LinearSystem(amat, bmat, cmat, dmat, states, inputs, out_names, input_units, units,
                        body, model.circuit.name, model.circuit.colour, weights, p_cond, c_cond,
                        lines, pipe_models)


def _inputs(body: BodyModel) -> tuple[tuple[str, ...], np.ndarray]:
    """Input names and their generalised force per unit input (n x inputs)."""
    names, cols = [], []
    for i, c in enumerate(CORNERS):
        names.append(f"road_{c}")
        cols.append(_road_force(body, np.eye(4)[i]))
    for mode, pattern in ROAD_MODES.items():
        names.append(mode)
        cols.append(_road_force(body, np.array(pattern, float)))
    for load, vec in body.loads.items():
        names.append(load)
        cols.append(vec)
    return tuple(names), np.stack(cols, axis=1)


def _road_force(body: BodyModel, road: np.ndarray) -> np.ndarray:
    f = np.zeros(body.n, dtype=body.tyre_rate.dtype)
    for i, dof in enumerate(body.wheel_dofs):
        f[dof] += body.tyre_rate[i] * road[i]
    return f


def road_pattern(name: str) -> np.ndarray:
    """Road displacement at FL, FR, RL, RR (m) per unit of a road input (zero for loads).

    Parameters
    ----------
    name : str
        An input name of :func:`couple`: ``road_FL`` ... ``road_RR``, a key of
        :data:`ROAD_MODES`, or a load (``roll_moment``, ``pitch_moment``).

    Returns
    -------
    ndarray (4,)
        Road height under each corner (m) per unit input (m); zeros for a load or an
        unknown name.
    """
    if name.startswith("road_"):
        return np.eye(4)[CORNERS.index(name[5:])]
    return np.array(ROAD_MODES.get(name, (0, 0, 0, 0)), float)


def _outputs(body, amat, bmat, inputs, n, size, lk):
    batch = amat.shape[:-2]
    rows_c, rows_d, names, units = [], [], [], {}

    def add(name, unit, c, d):
        names.append(name)
        units[name] = unit
        rows_c.append(np.broadcast_to(c, batch + (size,)))
        rows_d.append(np.broadcast_to(d, batch + (len(inputs),)))

    zero_d = np.zeros(len(inputs))
    for out, (dof, unit) in body.body_outputs.items():
        add(out, unit, np.eye(size)[dof], zero_d)
    for out, (dof, unit) in body.body_outputs.items():
        add(f"{out}_acc", f"{unit}/s^2", amat[..., n + dof, :], bmat[..., n + dof, :])
    for i, c in enumerate(CORNERS):
        row = np.zeros(size, dtype_of(lk))  # complex where it carries a complex-step tangent
        row[:n] = lk[i]
        add(f"deflection_{c}", "m", row, zero_d)
    for i, c in enumerate(CORNERS):
        row = np.zeros(size, dtype_of(body.tyre_rate))
        row[body.wheel_dofs[i]] = -body.tyre_rate[i]
        d = np.array([body.tyre_rate[i] * road_pattern(u)[i] for u in inputs])
        add(f"tyre_load_{c}", "N", row, d)
    return (tuple(names), units, np.stack(rows_c, axis=-2), np.stack(rows_d, axis=-2))
