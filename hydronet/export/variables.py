"""The variables of an exported model: names, value references, units and causality.

Every real variable of an exported FMU sits at its value reference in one array of the C
instance (``hydronet/export/c/hn_core.h``): the parameters, the inputs (strut
displacements and velocities), the continuous states, their derivatives, the other outputs
and the co-simulation solver's settings, in that order. A :class:`Variable` says what each
one is; :mod:`hydronet.export.description` writes them into ``modelDescription.xml``.

Stage: export; may import hydronet.design and the stages below.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from hydronet.circuit.components import CORNERS

KINDS = ("parameter", "input", "state", "derivative", "output", "solver", "time")
"""The blocks of the value-reference array, in order."""


@dataclass
class Variable:
    """One real variable of an exported model.

    Attributes
    ----------
    name : str
        Its name (``acc_A.precharge``, ``FL.displacement``, ``nets.A.pressure``, ...).
    kind : str
        One of :data:`KINDS`.
    unit : str
        SI unit ("" for a dimensionless number).
    description : str
        What it is, with its sign convention.
    start : float or None
        Start value (parameters, inputs, solver settings; states start calculated).
    output : bool
        Whether a state is also an output (the compliant nets' pressures are).
    depends : list of str or None
        Names of the states and inputs an output or derivative depends on (None: not
        applicable).
    vr : int
        Value reference (set by :func:`number`).
    minimum, maximum : float or None
        The physical range of a parameter (the loader's), checked by the FMU.
    open_minimum : bool
        Whether the minimum itself is excluded (a bore of 0).
    """

    name: str
    kind: str
    unit: str
    description: str
    start: float | None = None
    output: bool = False
    depends: list[str] | None = None
    vr: int = -1
    state_of: str | None = field(default=None)
    """For a derivative: the name of its state."""
    minimum: float | None = None
    maximum: float | None = None
    open_minimum: bool = False


def parameter_table(parameters: list[Variable]) -> str:
    """C arrays of the parameters' names and physical ranges (``hn_param_names``,
    ``hn_param_lo``, ``hn_param_hi``, ``hn_param_open``, ``hn_param_range``), which the FMU
    checks every value it is given against.

    Parameters
    ----------
    parameters : list of Variable
        The parameters, in value-reference order.

    Returns
    -------
    str
    """
    def quoted(text):
        return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'

    def array(kind, name, values):
        return f"static const {kind} {name}[{max(len(values), 1)}] = {{{', '.join(values) or '0'}}};"

    lo = [repr(float(v.minimum)) for v in parameters]
    hi = [repr(float(v.maximum)) for v in parameters]
    ranges = [quoted(f"{'(' if v.open_minimum else '['}{v.minimum:g}, {v.maximum:g}] {v.unit}".strip())
              for v in parameters]
    return "\n".join([
        array("char *const", "hn_param_names", [quoted(v.name) for v in parameters]),
        array("double", "hn_param_lo", lo), array("double", "hn_param_hi", hi),
        array("int", "hn_param_open", ["1" if v.open_minimum else "0" for v in parameters]),
        array("char *const", "hn_param_range", ranges)])


def number(variables: list[Variable]) -> list[Variable]:
    """Sort ``variables`` into the blocks of :data:`KINDS` (keeping their order within a
    block) and give each its value reference.

    Parameters
    ----------
    variables : list of Variable

    Returns
    -------
    list of Variable
        The same objects, ordered, ``vr`` set.
    """
    ordered = sorted(variables, key=lambda v: KINDS.index(v.kind))
    for vr, v in enumerate(ordered):
        v.vr = vr
    names = [v.name for v in ordered]
    if len(set(names)) != len(names):
        twice = sorted({n for n in names if names.count(n) > 1})
        raise ValueError(f"exported variable names used twice: {', '.join(twice)}")
    return ordered


def strut_inputs() -> list[Variable]:
    """The eight inputs: each corner's strut displacement, then each one's velocity.

    Returns
    -------
    list of Variable
    """
    out = [Variable(f"{c}.displacement", "input", "m", f"strut deflection at {c} from the "
                    "static position, bump (compression) positive", 0.0) for c in CORNERS]
    out += [Variable(f"{c}.velocity", "input", "m/s", f"strut deflection rate at {c}, bump "
                     "positive (the time derivative of the displacement)", 0.0) for c in CORNERS]
    return out


def state_variables(states: list[str], derivative_depends: dict[str, list[str]],
                    note: str = "") -> list[Variable]:
    """The continuous states and their derivatives.

    Parameters
    ----------
    states : list of str
        ``nets.<net>.pressure`` (a compliant net's absolute pressure, Pa, also an output),
        ``<pipe>.node<k>.pressure`` (a pipe's internal node, Pa, also an output),
        ``<pipe>[.<branch>].flow`` (m^3/s) or ``<pipe>.<branch>.series_pressure`` (Pa), in
        state order.
    derivative_depends : dict
        State name -> the states and inputs its derivative depends on.
    note : str
        Added to each description (``"; linearised"``).

    Returns
    -------
    list of Variable
        The states, then their derivatives.
    """
    out = []
    for name in states:
        if name.startswith("nets."):
            out.append(Variable(name, "state", "Pa", f"absolute pressure of net {name[5:-9]} "
                                f"(a state{note})", output=True, depends=[name]))
        elif name.endswith(".series_pressure"):
            out.append(Variable(name, "state", "Pa", f"pressure across the series compliance "
                                f"of branch {name[:-16]} of a distributed pipe (a state{note})"))
        elif name.endswith(".pressure"):
            out.append(Variable(name, "state", "Pa", f"absolute pressure at internal node "
                                f"{name[:-9]} of a pipe (a state{note})", output=True,
                                depends=[name]))
        else:
            out.append(Variable(name, "state", "m^3/s", f"flow through pipe branch {name[:-5]} "
                                f"from its port a to b (a state{note})"))
    for name in states:
        out.append(Variable(f"der({name})", "derivative",
                            "Pa/s" if name.endswith("pressure") else "m^3/s^2",
                            f"time derivative of {name}", depends=sorted(derivative_depends[name]),
                            state_of=name))
    return out


def solver_settings() -> list[Variable]:
    """The co-simulation integrator's settings (relative tolerance, largest step, input
    extrapolation) and the time.

    Returns
    -------
    list of Variable
    """
    return [Variable("solver.relative_tolerance", "solver", "", "relative tolerance of the "
                     "co-simulation integrator (ROS34PW2, adaptive step; absolute tolerance "
                     "this times each state's nominal value)", 1e-6, minimum=1e-14,
                     maximum=0.1),
            Variable("solver.max_step", "solver", "s", "largest internal step of the "
                     "co-simulation integrator (0: none but the communication step)", 0.0,
                     minimum=0.0, maximum=1e6),
            Variable("solver.input_extrapolation", "solver", "", "1: over a communication "
                     "step the inputs change at the slope from the previous communication "
                     "point (unless the master gives their derivatives, FMI 2); 0: they are "
                     "held", 1.0, minimum=0.0, maximum=1.0),
            Variable("time", "time", "s", "simulation time (FMI 3's independent variable)")]


def net_state_name(net: str, circuit_nets: set[str]) -> str:
    """The state name of a net's pressure: ``nets.<net>.pressure`` for a net of the circuit,
    ``<pipe>.node<k>.pressure`` for the k-th internal node of a segmented or distributed pipe
    (the linear network's ``<pipe>:<k>``).

    Parameters
    ----------
    net : str
        The linear network's net name.
    circuit_nets : set of str
        The circuit's own nets.

    Returns
    -------
    str
    """
    if net in circuit_nets:
        return f"nets.{net}.pressure"
    pipe, _, k = net.rpartition(":")
    return f"{pipe}.node{k}.pressure"


def branch_name(label: str) -> str:
    """A pipe branch's variable prefix: the pipe's name for a lumped pipe, else
    ``<pipe>.<branch>`` (``pipe_FL.mode_1``, ``pipe_FL.segment_2_profile_3``).

    Parameters
    ----------
    label : str
        The branch's name in the networks (``<pipe>`` or ``<pipe>:<branch>``,
        :meth:`hydronet.linear.pipemodels.PipeNetwork.branch_names`).

    Returns
    -------
    str
    """
    return label.replace(":", ".")


def network_states(net, circuit_nets: set[str]) -> list[str]:
    """The exported names of a nonlinear network's states, in its order: compliant nets'
    pressures, pipe branches' flows, then each mode's flow and series pressure.

    Parameters
    ----------
    net : NonlinearNetwork
    circuit_nets : set of str
        The circuit's own nets (the others are pipes' internal nodes).

    Returns
    -------
    list of str
    """
    modes = [branch_name(n) for n in net.mode_names]
    return ([net_state_name(net.names[i], circuit_nets) for i in net.compliant]
            + [f"{branch_name(n)}.flow" for n in net.branch_names]
            + [x for n in modes for x in (f"{n}.flow", f"{n}.series_pressure")])

