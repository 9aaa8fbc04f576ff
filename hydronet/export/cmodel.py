"""C source of a circuit's nonlinear network: the equations the time domain integrates.

The text is written from the same structure as
:class:`hydronet.timedomain.network.NonlinearNetwork` (compliant nets with their gas and
oil, pipes, the valve trees of the nets without compliance, the valves between compliant
nets, the anti-roll bars and the corner elements), equation for equation, with the
constants as C expressions of the circuit's parameters
(:func:`hydronet.statics.ccode.network_constants`), so an exported model keeps them as
parameters. It defines, for ``hydronet/export/c/hn_core.h``:

- ``hn_constants(P, K)``: the derived constants from the parameters ``P``;
- ``hn_start(P, K, x)``: the static state (net pressures at their static values, zero pipe
  flows);
- ``hn_rates(P, K, x, u, dx, y)``: the state rates and the outputs at inputs ``u`` (strut
  displacements FL..RR in m, velocities in m/s);
- ``hn_fault(P, K, x, message, n)``: whether an accepted state is unphysical (a pressure
  below vapour or absurdly high, every accumulator of a net empty), naming the net;
- ``hn_nominal(P, scale)``: each state's nominal size.

Tabulated laws (valve, spring and damper tables) are constants of the source: their points
are not parameters.

Stage: export; may import hydronet.design and the stages below.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from hydronet.circuit.comments import value_comments
from hydronet.circuit.components import CORNERS
from hydronet.circuit.ranges import RANGES
from hydronet.statics.ccode import NetworkConstants, network_constants
from hydronet.statics.model import SuspensionModel
from hydronet.timedomain.network import VAPOUR, NonlinearNetwork
from hydronet.export.variables import (Variable, net_state_name, network_states,
                                       parameter_table, solver_settings, state_variables,
                                       strut_inputs)

FLOW_NOMINAL = 1e-4
"""Nominal pipe flow (m^3/s) for the integrators' absolute tolerance."""
STATIC_PRESSURE_MAX = 1e10
"""Largest static pressure an exported model accepts (Pa)."""


@dataclass
class ModelSource:
    """A model's C text and its variables.

    Attributes
    ----------
    text : str
        ``model.c``: sizes, start values and the model functions.
    variables : list of Variable
        Every real variable (:func:`hydronet.export.variables.number` orders them).
    """

    text: str
    variables: list[Variable]


def network_source(model: SuspensionModel) -> ModelSource:
    """The C source of ``model``'s nonlinear network.

    Parameters
    ----------
    model : SuspensionModel
        One design at its working point.

    Returns
    -------
    ModelSource

    Raises
    ------
    ConnectivityError
        For a network the time-domain model does not handle (as ``simulate`` refuses it).

    Notes
    -----
    A segmented or distributed pipe enters as its realisation
    (:mod:`hydronet.linear.pipemodels`), as in the time domain. Its branches' values follow
    from the pipe's and the oil's by Bessel series and modal sums, not by expressions of
    them, so with such a pipe every pipe's values and every net's oil compliance are the
    design's numbers in the C: the pipes' sizes, the dead volumes and the oil's properties
    are then not parameters of the exported model.
    """
    net = NonlinearNetwork(model)
    consts = network_constants(model.circuit, model.derivation)
    return _Writer(model, net, consts).source()


class _Writer:
    """Writes one network's C text, line by line."""

    def __init__(self, model: SuspensionModel, net: NonlinearNetwork, consts: NetworkConstants):
        self.model, self.net, self.c = model, net, consts
        self.realised = any(c.type_name == "pipe" and c.model != "lumped"
                            for c in model.circuit.components.values())
        self.params = list(consts.parameters)
        self.static_at = len(self.params)   # the nets' static pressures follow
        self.k: list[str] = []          # derived constants, K[i]
        self.tables: list[str] = []

    # -- helpers
    def constant(self, expr: str) -> str:
        """``K[i]`` holding ``expr`` (computed once, at initialisation)."""
        self.k.append(expr)
        return f"K[{len(self.k) - 1}]"

    def number(self, value) -> str:
        """``K[i]`` holding a design's number (exactly, as a C double)."""
        return self.constant(repr(float(np.real(value))))

    def param(self, comp, key: str, default_key: str | None = None) -> str:
        """``P[k]`` of ``comp``'s parameter ``key`` (``default_key``'s where ``key`` is not
        given: an orifice's rebound coefficient defaults to its bump one)."""
        name = f"{comp.name}.{key}"
        if key not in comp.values and default_key is not None:
            name = f"{comp.name}.{default_key}"
        return self.c.parameter(name)

    def table(self, xs, ys) -> tuple[str, int]:
        """A constant table's C name and size (``x`` points then ``y`` points)."""
        name = f"T{len(self.tables)}"
        values = ", ".join(repr(float(v)) for v in list(xs) + list(ys))
        self.tables.append(f"static const double {name}[] = {{{values}}};")
        return name, len(xs)

    def valve_law(self, valve, x: str, inverse: bool) -> str:
        """C expression of a valve's law: ``p_a - p_b`` (Pa) at the flow ``x`` (m^3/s, a -> b),
        or with ``inverse`` the flow at the pressure drop ``x`` (Pa)."""
        if valve.model == "linear":
            r = self.param(valve, "resistance")
            return f"({x}) / {r}" if inverse else f"{r} * ({x})"
        if valve.model == "orifice":
            kb = self.param(valve, "coefficient")
            kr = self.param(valve, "coefficient_rebound", "coefficient")
            return f"hn_orifice_{'flow' if inverse else 'drop'}({kb}, {kr}, {x})"
        qt = np.asarray(valve.values["flow"], float)
        dp = np.asarray(valve.values["pressure_drop"], float)
        name, n = self.table(qt, dp)
        dp0 = float(np.interp(0.0, qt, dp))
        if inverse:   # flow at dp: the table read backwards, shifted to zero flow at zero drop
            return f"hn_held({x}, {name} + {n}, {name}, {n}, {dp0!r})"
        return f"(hn_held({x}, {name}, {name} + {n}, {n}, 0.0) - {dp0!r})"

    def element_force(self, comp, x: str) -> str:
        """C expression of a spring's, damper's or stop's force (N) at ``x``."""
        v = comp.values
        if comp.type_name == "bump_stop":
            k, cb = self.param(comp, "rate"), self.param(comp, "bump_clearance")
            text = f"{k} * fmax({x} - {cb}, 0.0)"
            if "rebound_clearance" in v:
                text += f" + {k} * fmin({x} + {self.param(comp, 'rebound_clearance')}, 0.0)"
            return f"({text})"
        if comp.rate_key in v:
            return f"{self.param(comp, comp.rate_key)} * {x}"
        xs, fs = np.asarray(v[comp.table_key], float), np.asarray(v["force"], float)
        name, n = self.table(xs, fs)
        return f"hn_table_force({x}, {name}, {name} + {n}, {n}, {float(np.interp(0.0, xs, fs))!r})"

    # -- the text
    def source(self) -> ModelSource:
        net, names = self.net, self.net.names
        nc = len(net.compliant)
        g = {key: self.constant(expr) for key, expr in self.c.g.items()}
        kb = {key: self.constant(expr) for key, expr in self.c.k_bars.items()}
        if self.realised:   # the design's numbers (see network_source)
            oil = {i: self.number(net.oil[i]) for i in net.compliant if float(net.oil[i]) > 0}
            pipes = [(c, a, b, self.number(r), self.number(inert))
                     for c, a, b, r, inert in net.pipes]
        else:
            oil = {n: self.constant(expr) for n, expr in self.c.oil.items()}
            pipes = [(c, a, b, self.constant(self.c.pipe_resistance[c.name]),
                      self.constant(self.c.pipe_inertance[c.name])) for c, a, b, _, _ in net.pipes]
        modes = [(a, b, sign, self.number(r), self.number(inert), self.number(cs))
                 for _, a, b, sign, r, inert, cs in net.modes]
        nq = len(pipes)
        gas = {}   # net -> [(accumulator, precharge, volume, gamma)] as C
        for i in range(len(names)):
            gas[i] = [(a, self.c.parameter(f"{a}.precharge"), self.c.parameter(f"{a}.volume"),
                       self.c.parameter(f"{a}.gamma")) for a, _, _, _ in net.gases[i]]
        floor = {}
        for i in net.compliant:
            terms = [f"{v} / ({gm} * {pre})" for _, pre, v, gm in gas[i]]
            floor[i] = self.constant("1e-3 * (" + " + ".join(terms) + ")") if terms else "0.0"
        # a pipe's internal node starts at, and is measured from, its end's static pressure
        ps = {i: f"P[{self.static_at + net.node_end.get(i, i)}]" for i in range(len(names))}

        body = ["    double pn[HN_NN], inflow[HN_NN];",
                "    int i;",
                "    (void)P; (void)K;",
                "    for (i = 0; i < HN_NN; i++) inflow[i] = 0.0;"]
        for k, i in enumerate(net.compliant):
            body.append(f"    pn[{i}] = x[{k}];")
        for (n, c), expr in sorted(g.items()):
            body.append(f"    inflow[{n}] += {expr} * u[{4 + c}];   /* G X' */")
        for j, (c, a, b, _, _) in enumerate(pipes):
            body.append(f"    inflow[{a}] -= x[{nc + j}]; inflow[{b}] += x[{nc + j}];   /* {c.name} */")
        for m, (a, b, sign, _, _, _) in enumerate(modes):
            q = f"x[{nc + nq + 2 * m}]"
            body.append(f"    inflow[{a}] -= {q}; inflow[{b}] {'+' if sign > 0 else '-'}= {q};"
                        f"   /* {net.mode_names[m]} */")
        for c, child, parent, sign in net.order:  # leaf to root: conservation
            body.append(f"    inflow[{parent}] += inflow[{child}];   /* {c.name} */")
        for c, child, parent, sign in reversed(net.order):  # root to leaf: pressures
            s = "" if sign > 0 else "-"
            body.append(f"    pn[{child}] = pn[{parent}] {'+' if sign > 0 else '-'} "
                        f"{self.valve_law(c, f'{s}inflow[{child}]', False)};   /* {c.name} */")
        for c, a, b in net.between:
            body.append(f"    {{ double q = {self.valve_law(c, f'pn[{a}] - pn[{b}]', True)};   "
                        f"/* {c.name} */")
            body.append(f"      inflow[{a}] -= q; inflow[{b}] += q; }}")
        ratio = {}   # accumulator -> its slot of gr[]: (pre / p)^(1/gamma), shared with outputs
        inverse = {}
        for i in range(len(names)):
            for a, pre, v, gm in gas[i]:
                ratio[a] = len(ratio)
                inverse[a] = self.constant(f"1.0 / {gm}")
        body.insert(1, f"    double gr[{max(len(ratio), 1)}];")
        for k, i in enumerate(net.compliant):
            body.append(f"    {{ double pc = pn[{i}] > {VAPOUR!r} ? pn[{i}] : {VAPOUR!r}, "
                        f"cm = {oil.get(i, '0.0')};   /* net {names[i]} */")
            for a, pre, v, gm in gas[i]:
                r = f"gr[{ratio[a]}]"
                body.append(f"      {r} = pc > {pre} ? pow({pre} / pc, {inverse[a]}) : 1.0;")
                body.append(f"      if (pc > {pre}) cm += {v} * {r} / ({gm} * pc);")
            body.append(f"      if (cm <= 0.0) cm = {floor[i]};")
            body.append(f"      dx[{k}] = inflow[{i}] / cm; }}")
        for j, (c, a, b, r, inert) in enumerate(pipes):
            body.append(f"    dx[{nc + j}] = (pn[{a}] - pn[{b}] - {r} * x[{nc + j}]) / {inert};")
        for m, (a, b, sign, r, inert, cs) in enumerate(modes):   # I Q' = dp_a -+ dp_b - p_c - R Q
            k = nc + nq + 2 * m
            body.append(f"    dx[{k}] = ((pn[{a}] - {ps[a]}) {'-' if sign > 0 else '+'} "
                        f"(pn[{b}] - {ps[b]}) - x[{k + 1}] - {r} * x[{k}]) / {inert};")
            body.append(f"    dx[{k + 1}] = x[{k}] / {cs};")
        # outputs: total strut force, hydraulic force, the other nets' pressures, gas volumes
        body.append("    if (!y) return;   /* the integrator asks for the rates only */")
        for i in range(4):
            hyd = [f"{expr} * (pn[{n}] - {ps[n]})" for (n, c), expr in sorted(g.items())
                   if c == i]
            body.append(f"    y[{4 + i}] = {' + '.join(hyd) if hyd else '0.0'};")
            mech = [f"{expr} * u[{j}]" for (r, j), expr in sorted(kb.items()) if r == i]
            for comp, idx, quantity in net.corner_elements:
                if i in idx:
                    mech.append(self.element_force(comp, f"u[{4 + i if quantity == 'damping' else i}]"))
            body.append(f"    y[{i}] = y[{4 + i}]" + "".join(f" + {m}" for m in mech) + ";")
        algebraic = [i for i in range(len(names)) if i not in net.compliant]
        for m, i in enumerate(algebraic):
            body.append(f"    y[{8 + m}] = pn[{i}];")
        at = 8 + len(algebraic)
        for i in range(len(names)):
            for a, pre, v, gm in gas[i]:
                body.append(f"    y[{at}] = pn[{i}] > {pre} ? {v} * (pn[{i}] > {VAPOUR!r} ? "
                            f"gr[{ratio[a]}] : pow({pre} / pn[{i}], {inverse[a]})) : {v};"
                            f"   /* {a} */")
                at += 1
        n_out = at

        fault = ["    (void)P; (void)K;"]
        for k, i in enumerate(net.compliant):
            fault.append(f"    if (!(x[{k}] >= {VAPOUR!r} && x[{k}] <= 1e3 * fmax({ps[i]}, 1e5))) "
                         "{ snprintf(message, n, \"net %s: pressure %.6g Pa is outside the "
                         "physical range (below vapour or gas compressed to nothing)\", "
                         f"\"{names[i]}\", x[{k}]); return 1; }}")
            if gas[i] and i not in oil:
                cond = " && ".join(f"x[{k}] <= {pre}" for _, pre, _, _ in gas[i])
                accs = ", ".join(a for a, _, _, _ in gas[i])
                fault.append(f"    if ({cond}) {{ snprintf(message, n, \"accumulator {accs} on "
                             f"net %s is empty (pressure %.6g Pa below precharge)\", "
                             f"\"{names[i]}\", x[{k}]); return 1; }}")
        fault.append("    return 0;")
        nominal = [f"    scale[{k}] = fmax(fabs({ps[i]}), 1e5);" for k, i in enumerate(net.compliant)]
        nominal += [f"    scale[{nc + j}] = {FLOW_NOMINAL!r};" for j in range(nq)]
        for m in range(len(modes)):
            nominal += [f"    scale[{nc + nq + 2 * m}] = {FLOW_NOMINAL!r};",
                        f"    scale[{nc + nq + 2 * m + 1}] = 1e5;"]

        variables = self._variables(g, kb, algebraic, gas, ps)
        functions = "\n".join([
            "static void hn_constants(const double *P, double *K) {",
            "    (void)P; (void)K;",
            *[f"    K[{i}] = {expr};" for i, expr in enumerate(self.k)],
            "}",
            "static void hn_start(const double *P, const double *K, double *x) {",
            "    (void)P; (void)K; (void)x;",
            *[f"    x[{k}] = {ps[i]};" for k, i in enumerate(net.compliant)],
            *[f"    x[{nc + j}] = 0.0;" for j in range(nq + 2 * len(modes))],
            "}",
            "static void hn_rates(const double *P, const double *K, const double *x, "
            "const double *u, double *dx, double *y) {",
            *body,
            "}",
            "static int hn_fault(const double *P, const double *K, const double *x, "
            "char *message, size_t n) {",
            *fault,
            "}",
            "static void hn_nominal(const double *P, double *scale) {",
            "    (void)P; (void)scale;",
            *nominal,
            "}",
            ""])
        # only the parameters the equations use are exported (a working_pressure, a
        # reference_flow or the oil's density without pipes would change nothing)
        start = [p.value for p in self.params] + [float(v) for v in net.p_static]
        used = sorted({int(k) for k in re.findall(r"P\[(\d+)\]", functions)})
        renumber = {old: new for new, old in enumerate(used)}
        functions = re.sub(r"P\[(\d+)\]", lambda m: f"P[{renumber[int(m.group(1))]}]",
                           functions)
        keep = {variables[k].name for k in used}
        variables = [v for v in variables if v.kind != "parameter" or v.name in keep]
        start = [start[k] for k in used]
        text = "\n".join([
            f"/* {self.model.circuit.name}: the nonlinear network, written by hydronet from "
            "its derivation. */",
            f"#define HN_NP {len(start)}",
            f"#define HN_NK {len(self.k)}",
            f"#define HN_NX {net.size}",
            "#define HN_NU 8",
            f"#define HN_NY {n_out}",
            f"#define HN_NN {max(len(names), 1)}",
            "#include <math.h>",
            "#include <stdio.h>",
            f"static const double hn_start_parameters[HN_NP > 0 ? HN_NP : 1] = "
            f"{{{', '.join(repr(v) for v in start) or '0.0'}}};",
            parameter_table([v for v in variables if v.kind == "parameter"]),
            *self.tables,
            HELPERS,
            functions])
        return ModelSource(text, variables)

    def _variables(self, g, kb, algebraic, gas, ps) -> list[Variable]:
        """Parameters, inputs, states, derivatives, outputs, with their dependencies."""
        net, names = self.net, self.net.names
        notes = value_comments(self.model.circuit.path)

        def described(p):
            table, _, key = p.name.rpartition(".")
            note = notes.get(("fluid" if table == "fluid" else f"components.{table}", key))
            return f"{p.doc} (circuit file: {note})" if note else p.doc

        def ranged(p):
            r = RANGES[p.limits]
            return Variable(p.name, "parameter", p.unit, described(p), p.value, minimum=r.lo,
                            maximum=r.hi, open_minimum=r.lo_open)

        out = [ranged(p) for p in self.params]
        out += [Variable(f"nets.{n}.static_pressure", "parameter", "Pa",
                         f"static (working-point) absolute pressure of net {n}, where the run "
                         "starts and from which the forces are measured; hydronet computed it "
                         "for the vehicle's static loads", float(net.p_static[i]), minimum=0.0,
                         maximum=STATIC_PRESSURE_MAX, open_minimum=True)
                for i, n in enumerate(names)]
        out += strut_inputs()
        disp = [f"{c}.displacement" for c in CORNERS]
        vel = [f"{c}.velocity" for c in CORNERS]
        circuit_nets = set(self.model.circuit.network.nets)
        pressure = {i: net_state_name(names[i], circuit_nets) for i in range(len(names))}
        states = network_states(net, circuit_nets)
        nc, nq = len(net.compliant), len(net.pipes)
        flows = states[nc:nc + nq]
        mode_flows, series = states[nc + nq::2], states[nc + nq + 1::2]
        # structural dependencies: which states and inputs each quantity depends on
        children: dict[int, list[int]] = {}
        for _, child, parent, _ in net.order:
            children.setdefault(parent, []).append(child)
        pipe_of = {}
        ends = [(a, b, q) for (_, a, b, _, _), q in zip(net.pipes, flows)] + [
            (a, b, q) for (_, a, b, *_), q in zip(net.modes, mode_flows)]
        for a, b, q in ends:
            pipe_of.setdefault(a, []).append(q)
            pipe_of.setdefault(b, []).append(q)

        def own_flow(n):
            return {vel[c] for (m, c) in g if m == n} | set(pipe_of.get(n, []))

        def subtree_flow(n):
            deps = own_flow(n)
            for ch in children.get(n, []):
                deps |= subtree_flow(ch)
            return deps

        pdeps = {i: {pressure[i]} for i in net.compliant}
        for c, child, parent, sign in reversed(net.order):
            pdeps[child] = pdeps[parent] | subtree_flow(child)
        derivs = {}
        for i in net.compliant:
            deps = {pressure[i]} | subtree_flow(i)
            for c, a, b in net.between:
                if i in (a, b):
                    deps |= pdeps[a] | pdeps[b]
            derivs[pressure[i]] = deps
        for (_, a, b, _, _), q in zip(net.pipes, flows):
            derivs[q] = pdeps[a] | pdeps[b] | {q}
        for (_, a, b, *_), q, pc in zip(net.modes, mode_flows, series):
            derivs[q] = pdeps[a] | pdeps[b] | {q, pc}
            derivs[pc] = {q}
        out += state_variables(states, derivs)
        hyd = {i: set().union(*[pdeps[n] for (n, c) in g if c == i]) for i in range(4)}
        for i, corner in enumerate(CORNERS):
            deps = set(hyd[i]) | {disp[j] for (r, j) in kb if r == i}
            for comp, idx, quantity in net.corner_elements:
                if i in idx:
                    deps.add(vel[i] if quantity == "damping" else disp[i])
            out.append(Variable(f"{corner}.force", "output", "N", f"strut force change at "
                                f"{corner} from the static state, hydraulic and mechanical "
                                "(springs, dampers, bars, stops), positive extending the strut "
                                "(up on the body, down on the wheel)", depends=sorted(deps)))
        for i, corner in enumerate(CORNERS):
            out.append(Variable(f"{corner}.hydraulic_force", "output", "N", f"the chambers' "
                                f"part of {corner}.force: sum of area times pressure change "
                                "over the strut's chambers", depends=sorted(hyd[i])))
        for i in algebraic:
            out.append(Variable(pressure[i], "output", "Pa", f"absolute pressure of net "
                                f"{names[i]} (no compliance: set by its valve)",
                                depends=sorted(pdeps[i])))
        for i in range(len(names)):
            for a, *_ in gas[i]:
                out.append(Variable(f"{a}.gas_volume", "output", "m^3", f"gas volume of "
                                    f"accumulator {a} (polytropic; its precharge volume when "
                                    "the net is below precharge)", depends=sorted(pdeps[i])))
        out += solver_settings()   # the outputs above are in the order the C writes them
        return out


HELPERS = r"""
static inline double hn_held(double x, const double *xs, const double *ys, int n, double shift) {
    int i;
    if (x != x) return x;
    if (x <= xs[0] - shift) return ys[0];
    for (i = 0; i < n - 1; i++)
        if (x < xs[i + 1] - shift)
            return ys[i] + (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]) * (x - (xs[i] - shift));
    return ys[n - 1];
}
static inline double hn_orifice_drop(double kb, double kr, double q) {
    return (q >= 0.0 ? kb : kr) * q * fabs(q);
}
static inline double hn_orifice_flow(double kb, double kr, double dp) {
    if (dp == 0.0) return 0.0;
    return copysign(sqrt(fabs(dp) / (dp >= 0.0 ? kb : kr)), dp);
}
static inline double hn_table_force(double x, const double *xs, const double *fs, int n, double f0) {
    if (x < xs[0]) return fs[0] - f0 + (fs[1] - fs[0]) / (xs[1] - xs[0]) * (x - xs[0]);
    if (x > xs[n - 1]) return fs[n - 1] - f0 + (fs[n - 1] - fs[n - 2]) / (xs[n - 1] - xs[n - 2]) * (x - xs[n - 1]);
    return hn_held(x, xs, fs, n, 0.0) - f0;
}
"""
