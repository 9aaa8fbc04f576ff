"""The linearised network as a state space, as matrices (JSON, MAT) and as C source.

About the static equilibrium, with hydronet's linearisation (the model's gas linearisation,
each valve at its linear resistance: an orifice at its ``reference_flow``, a table at its
slope through zero flow; pipes laminar), the network with every compliant net as a pressure
state (:func:`hydronet.linear.hydraulics.network_blocks`, ``states``) is::

    x' = A x + B u        x = [p - p_static (state nets, Pa), Q (pipe flows, m^3/s),
                               p_c (series pressures of distributed pipes' modes, Pa)]
    y  = C x + D u        u = [X (strut displacements, m), X' (strut velocities, m/s)]

with the outputs each strut's force change (hydraulic plus the springs', dampers' and bars'
linear rates, N), its hydraulic part (N), every net's pressure change (Pa) and every
accumulator's gas volume change (m^3). These are the same equations ``hydronet frf`` and
``modal`` use, so the exported model's frequency response is theirs.

Stage: export; may import hydronet.design and the stages below.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hydronet.circuit.components import CORNERS
from hydronet.errors import HydronetError
from hydronet.files import atomic_path, writable_file, write_text
from hydronet.export.cmodel import FLOW_NOMINAL, ModelSource
from hydronet.export.variables import (Variable, branch_name, net_state_name,
                                       network_states, parameter_table, solver_settings,
                                       state_variables, strut_inputs)
from hydronet.linear.hydraulics import linear_network, network_blocks, primitives
from hydronet.statics.model import SuspensionModel
from hydronet.timedomain.network import NonlinearNetwork

FORMATS = ("json", "mat")


@dataclass
class StateSpace:
    """The linearised network (deviation variables about the static equilibrium).

    Attributes
    ----------
    a, b, c, d : numpy.ndarray
        The matrices (SI units).
    states, inputs, outputs : list of str
        Their names (the FMU's variable names).
    units : dict
        Name -> SI unit of every state, input and output.
    operating_point : dict
        Name -> value at the static equilibrium (absolute pressures in Pa, gas volumes in
        m^3; zero for flows, displacements, velocities and force changes).
    circuit : str
        The circuit's name.
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    d: np.ndarray
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    units: dict
    operating_point: dict
    circuit: str

    def to_dict(self) -> dict:
        """JSON-ready: the matrices as nested lists with their names, units and the
        operating point.

        Returns
        -------
        dict
        """
        return {"circuit": self.circuit,
                "definition": "x' = A x + B u, y = C x + D u in deviations from the static "
                              "equilibrium (operating_point); SI units",
                "states": self.states, "inputs": self.inputs, "outputs": self.outputs,
                "units": self.units, "operating_point": self.operating_point,
                "A": self.a.tolist(), "B": self.b.tolist(), "C": self.c.tolist(),
                "D": self.d.tolist()}

    def frequency_response(self, frequency_hz: np.ndarray) -> np.ndarray:
        """``C (j w I - A)^-1 B + D`` at each frequency: shape (frequencies, outputs, inputs).

        Parameters
        ----------
        frequency_hz : numpy.ndarray
            Hz.

        Returns
        -------
        numpy.ndarray
            Complex.
        """
        s = 2j * np.pi * np.asarray(frequency_hz, float)
        n = self.a.shape[0]
        eye = np.eye(n)
        out = np.empty((s.size, self.c.shape[0], self.b.shape[1]), complex)
        for k, sk in enumerate(s):
            out[k] = self.c @ np.linalg.solve(sk * eye - self.a, self.b) + self.d if n \
                else self.d
        return out


def state_space(model: SuspensionModel) -> StateSpace:
    """The linearised network of ``model`` (one design).

    Parameters
    ----------
    model : SuspensionModel

    Returns
    -------
    StateSpace

    A segmented or distributed pipe enters as its realisation
    (:mod:`hydronet.linear.pipemodels`), as in ``modal`` and the time domain: its internal
    nodes' pressures, its branches' flows and its modes' series pressures are states.
    """
    prim = primitives(model)(model.values)
    k_mech = np.real(np.asarray(prim["K_mech"], float))
    c_mech = np.real(np.asarray(prim["C_mech"], float))
    net = linear_network(model, np.asarray(prim["G_nets"]))
    net = net.broadcast(net.batch)
    blocks = network_blocks(net, "states")
    s, alg = blocks.state_nets, blocks.algebraic
    comp, inert = net.compliance, net.inertance
    ns, nq, nc = len(s), len(net.pipes), len(net.series)
    size = ns + nq + nc
    a = np.zeros((size, size))
    b = np.zeros((size, 8))
    if ns:
        cinv = 1.0 / comp[s]
        a[:ns, :ns] = cinv[:, None] * blocks.j_p
        a[:ns, ns:ns + nq] = cinv[:, None] * blocks.j_q
        b[:ns, 4:] = cinv[:, None] * blocks.j_x
    if nq:
        iinv = 1.0 / inert
        a[ns:ns + nq, :ns] = iinv[:, None] * blocks.h_p
        a[ns:ns + nq, ns:ns + nq] = iinv[:, None] * blocks.h_q
        b[ns:ns + nq, 4:] = iinv[:, None] * blocks.h_x
    for m, j in enumerate(net.series):   # a compliance in series: I Q' = ... - p_c, C p_c' = Q
        a[ns + j, ns + nq + m] = -1.0 / inert[j]
        a[ns + nq + m, ns + j] = 1.0 / net.series_compliance[m]
    names = net.nets
    rows_c, rows_d, outputs, units = [], [], [], {}

    def add(name, unit, c_row, d_row):
        outputs.append(name)
        units[name] = unit
        rows_c.append(c_row)
        rows_d.append(d_row)

    fx = np.hstack([blocks.f_p, blocks.f_q, np.zeros((4, nc))])
    for i, corner in enumerate(CORNERS):
        add(f"{corner}.force", "N", fx[i], np.r_[k_mech[i], c_mech[i] + blocks.c_valve[i]])
    for i, corner in enumerate(CORNERS):
        add(f"{corner}.hydraulic_force", "N", fx[i], np.r_[np.zeros(4), blocks.c_valve[i]])
    pressure_rows = {}
    for k, i in enumerate(s):
        pressure_rows[i] = (np.eye(size)[k], np.zeros(8))
    for k, i in enumerate(alg):
        pressure_rows[i] = (np.r_[blocks.w_p[k], blocks.w_q[k], np.zeros(nc)],
                            np.r_[np.zeros(4), blocks.w_x[k]])
    for i in alg:
        add(f"nets.{names[i]}.pressure", "Pa", *pressure_rows[i])
    nl = NonlinearNetwork(model)
    if list(names) != nl.names:
        raise HydronetError(f"{model.circuit.name}: the linear and nonlinear networks disagree "
                            "on the nets (a bug, please report it)")
    circuit_nets = set(model.circuit.network.nets)
    net_state = [net_state_name(name, circuit_nets) for name in names]
    op = {net_state[i]: float(nl.p_static[i]) for i in s}   # a pipe's nodes: its ends' pressure
    for i, name in enumerate(names):
        if name not in circuit_nets:
            continue
        state = model.states[model.circuit.network.volume_of_net(name).name]
        op[f"nets.{name}.pressure"] = float(state.pressure)
        for acc in model.circuit.network.net_accumulators(name):
            gas = next(x for x in state.gases if x.name == acc.name)
            per_pa = (gas.volume / (gas.gamma * state.pressure) if model.linearisation ==
                      "polytropic" else gas.precharge * gas.precharge_volume / state.pressure**2)
            if i in pressure_rows:
                add(f"{acc.name}.gas_volume", "m^3", -per_pa * pressure_rows[i][0],
                    -per_pa * pressure_rows[i][1])
            op[f"{acc.name}.gas_volume"] = float(gas.volume)
    states = ([net_state[i] for i in s] + [f"{branch_name(p[0])}.flow" for p in net.pipes]
              + [f"{branch_name(net.pipes[j][0])}.series_pressure" for j in net.series])
    for name in states:
        units[name] = "Pa" if name.endswith("pressure") else "m^3/s"
    inputs = [f"{c}.displacement" for c in CORNERS] + [f"{c}.velocity" for c in CORNERS]
    units.update({n: ("m" if n.endswith("displacement") else "m/s") for n in inputs})
    c = np.array(rows_c) if rows_c else np.zeros((0, size))
    d = np.array(rows_d) if rows_d else np.zeros((0, 8))
    # in the nonlinear FMU's order, so that the two FMUs' states match by index as by name
    order = network_states(nl, circuit_nets)
    if sorted(order) != sorted(states):
        raise HydronetError(f"{model.circuit.name}: the linear and nonlinear networks disagree "
                            "on the states (a bug, please report it)")
    k = [states.index(x) for x in order]
    return StateSpace(a[np.ix_(k, k)], b[k], c[:, k], d, order, inputs, outputs, units, op,
                      model.circuit.name)


def write_matrices(ss: StateSpace, path: Path, fmt: str) -> Path:
    """Write the matrices as JSON or MAT (scipy.io), atomically.

    Parameters
    ----------
    ss : StateSpace
    path : Path
        The file (``.json`` or ``.mat``).
    fmt : {"json", "mat"}

    Returns
    -------
    Path

    Raises
    ------
    HydronetError
        For a bad format or an unwritable path.
    """
    if fmt not in FORMATS:
        raise HydronetError(f"--format {fmt}: use json or mat")
    writable_file("--out", path, (f".{fmt}",))
    path = Path(path)
    if fmt == "json":
        write_text(path, json.dumps(ss.to_dict(), indent=1) + "\n")
        return path
    from scipy.io import savemat
    with atomic_path(path) as partial, open(partial, "wb") as fh:
        savemat(fh, {"A": ss.a, "B": ss.b, "C": ss.c, "D": ss.d,
                     "states": np.array(ss.states, dtype=object),
                     "inputs": np.array(ss.inputs, dtype=object),
                     "outputs": np.array(ss.outputs, dtype=object),
                     "x_operating": np.array([ss.operating_point.get(n, 0.0) for n in ss.states]),
                     "y_operating": np.array([ss.operating_point.get(n, 0.0) for n in ss.outputs])})
    return path


def linear_source(model: SuspensionModel) -> ModelSource:
    """C source of the linearised network, for :func:`hydronet.export.fmu.build_fmu`.

    Parameters
    ----------
    model : SuspensionModel

    Returns
    -------
    ModelSource
        No parameters (the matrices are constants); states and outputs named as the
        nonlinear model's, in absolute values (pressures Pa, gas volumes m^3).
    """
    ss = state_space(model)
    n, ny = len(ss.states), len(ss.outputs)
    x0 = np.array([ss.operating_point.get(s, 0.0) for s in ss.states])
    y0 = np.array([ss.operating_point.get(o, 0.0) for o in ss.outputs])

    def array(name, values):
        flat = np.asarray(values, float).ravel()
        return (f"static const double {name}[{max(flat.size, 1)}] = "
                f"{{{', '.join(repr(float(v)) for v in flat) or '0.0'}}};")

    text = "\n".join([
        f"/* {ss.circuit}: the network linearised about its static equilibrium, written by "
        "hydronet. */",
        "#define HN_NP 0", "#define HN_NK 0", f"#define HN_NX {n}", "#define HN_NU 8",
        f"#define HN_NY {ny}",
        "#include <math.h>", "#include <stdio.h>",
        "static const double hn_start_parameters[1] = {0.0};",
        parameter_table([]),
        array("LA", ss.a), array("LB", ss.b), array("LC", ss.c), array("LD", ss.d),
        array("LX0", x0), array("LY0", y0),
        "static void hn_constants(const double *P, double *K) { (void)P; (void)K; }",
        "static void hn_start(const double *P, const double *K, double *x) {",
        "    int i; (void)P; (void)K;",
        "    for (i = 0; i < HN_NX; i++) x[i] = LX0[i];",
        "}",
        "static void hn_rates(const double *P, const double *K, const double *x, "
        "const double *u, double *dx, double *y) {",
        "    int i, j; double e[HN_NX > 0 ? HN_NX : 1]; (void)P; (void)K;",
        "    for (j = 0; j < HN_NX; j++) e[j] = x[j] - LX0[j];",
        "    for (i = 0; i < HN_NX; i++) { dx[i] = 0.0;",
        "        for (j = 0; j < HN_NX; j++) dx[i] += LA[i * HN_NX + j] * e[j];",
        "        for (j = 0; j < HN_NU; j++) dx[i] += LB[i * HN_NU + j] * u[j]; }",
        "    if (!y) return;",
        "    for (i = 0; i < HN_NY; i++) { y[i] = LY0[i];",
        "        for (j = 0; j < HN_NX; j++) y[i] += LC[i * HN_NX + j] * e[j];",
        "        for (j = 0; j < HN_NU; j++) y[i] += LD[i * HN_NU + j] * u[j]; }",
        "}",
        "static int hn_fault(const double *P, const double *K, const double *x, char *message, "
        "size_t n) { (void)P; (void)K; (void)x; (void)message; (void)n; return 0; }",
        "static void hn_nominal(const double *P, double *scale) {",
        "    (void)P; (void)scale;",
        *[f"    scale[{k}] = "
          f"{float(max(abs(x0[k]), 1e5)) if s.endswith('pressure') else FLOW_NOMINAL!r};"
          for k, s in enumerate(ss.states)],
        "}", ""])
    variables = strut_inputs()

    def deps(row_c, row_d):
        return sorted({ss.states[j] for j in np.flatnonzero(row_c)}
                      | {ss.inputs[j] for j in np.flatnonzero(row_d)})

    variables += state_variables(ss.states, {name: deps(ss.a[k], ss.b[k])
                                             for k, name in enumerate(ss.states)}, "; linearised")
    meaning = {"force": "strut force change from the static state, hydraulic plus the "
                        "mechanical elements' linear rates, positive extending the strut",
               "hydraulic_force": "the chambers' part of the strut force change",
               "pressure": "absolute pressure of the net (no compliance: set by its valve)",
               "gas_volume": "gas volume of the accumulator"}
    for k, name in enumerate(ss.outputs):
        what = meaning[name.rsplit(".", 1)[1]]
        variables.append(Variable(name, "output", ss.units[name], f"{what} (linearised)",
                                  depends=deps(ss.c[k], ss.d[k])))
    variables += solver_settings()
    return ModelSource(text, variables)
