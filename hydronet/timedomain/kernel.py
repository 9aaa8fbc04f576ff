"""Generated right-hand side of the 14-DOF vehicle with one suspension design.

:class:`~hydronet.timedomain.vehicle14.FourteenDOF` is the readable reference: numpy on small arrays,
about 200 us per call. This module writes the same equations as straight-line scalar Python
source from the same model description (the network's incidence, trees and curves, the
corner elements, the vehicle and the tyre):

- ``python`` (always available): plain Python on floats with :mod:`math`, numbers written in
  as literals and tables as inline conditional expressions, about 10 us per call;
- ``generated`` (the optional ``fast`` extra): the same source compiled with ``numba.njit``
  together with the compiled integrator, cached on disk by its text: about half a
  microsecond per call, but 25-30 s of compilation for every new topology.

The default compiled engine, ``numba``, is instead the data kernel
(:mod:`hydronet.timedomain.datakernel`): one compiled routine for every topology, the network
given as data (:mod:`hydronet.timedomain.packing`), built once per installation. :class:`Kernel`
wraps all three.

For ``generated`` the source depends only on the structure (which nets, valves, tables and
how long) and the tyre set; every other number is an entry of the parameter vector ``p``, so
designs of one topology share a compiled kernel. Under LSODA the engines get an inexact
Newton Jacobian that differences only the stiff columns (:class:`_StiffColumns`).
``tests/test_kernel.py`` checks every kernel against the reference at random states to 1e-9.

Inputs ``u``: steer (rad; each wheel turns by its axle's steer gain, the vehicle's
``steer_front`` and ``steer_rear``, times it), drive torque FL..RR (N m), brake torque FL..RR
(N m, >= 0, opposing the spin), road height FL..RR (m), their rates (m/s) and the driver's
target speed (m/s). Outputs (:data:`OUTPUTS`): the derived quantities the reference returns,
flattened.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations


import numpy as np

from hydronet.timedomain import driver as driving
from hydronet.timedomain.compiled import (  # noqa: F401 - the engine's state, importable here
    _load,
    compiled_ready,
    data_module,
    kernel_folder,
    numba_available,
    resolve_engine,
)
from hydronet.timedomain.kernel_text import NUMBA_JACOBIAN, TYRE_HELPER  # noqa: F401
from hydronet.timedomain.network import VAPOUR

OUTPUTS = (("tyre_load", 4), ("strut_force", 4), ("deflection", 4), ("kappa", 4),
           ("alpha", 4), ("fx", 4), ("fy", 4), ("lateral_acc", 1), ("longitudinal_acc", 1),
           ("heave_acc", 1), ("roll_acc", 1), ("pitch_acc", 1), ("steer", 1))
"""Names and sizes of the output vector, followed by all net pressures (Pa)."""

class _Writer:
    """Collects parameters (numbers go to ``p``) and lines of the generated body."""

    def __init__(self):
        self.p: list[float] = [0.0] * driving.SLOTS   # the driver's slots come first
        self.lines: list[str] = []
        self.for_outputs: set[int] = set()   # lines only the outputs need

    def output(self, line: str) -> None:
        """A line only ``outputs`` needs (``rhs`` leaves it out)."""
        self.for_outputs.add(len(self.lines))
        self(line)

    def body(self, outputs: bool) -> str:
        """The body's text for ``outputs`` or for ``rhs``."""
        return "\n".join(line for k, line in enumerate(self.lines)
                         if outputs or k not in self.for_outputs)

    def c(self, value: float) -> str:
        self.p.append(float(value))
        return f"p[{len(self.p) - 1}]"

    def __call__(self, line: str) -> None:
        self.lines.append("    " + line)


def _table(w: _Writer, x: str, xs, ys, extend: bool) -> str:
    """Piecewise-linear table at ``x`` as one inline conditional expression (no call, no
    loop): held at the ends like ``np.interp`` or, with ``extend``, continued with the end
    slopes. ``x`` is bound to a fresh name first."""
    name = f"tb{len(w.lines)}"
    w(f"{name} = {x}")
    n = len(xs)
    slope = [(ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]) for i in range(n - 1)]
    pieces = [f"{w.c(ys[i])} + {w.c(slope[i])} * ({name} - {w.c(xs[i])})" for i in range(n - 1)]
    if extend:
        chain = [f"{pieces[i]} if {name} < {w.c(xs[i + 1])}" for i in range(n - 2)]
        return "(" + " else ".join(chain + [pieces[-1]]) + ")"
    chain = [f"{w.c(ys[0])} if {name} <= {w.c(xs[0])}"]
    chain += [f"{pieces[i]} if {name} < {w.c(xs[i + 1])}" for i in range(n - 1)]
    return "(" + " else ".join(chain + [w.c(ys[-1])]) + ")"


def _sum(terms: list[str]) -> str:
    return " + ".join(terms) if terms else "0.0"


def _orifice(w: _Writer, valve, sign_of: str) -> str:
    """The orifice coefficient for the direction of ``sign_of``: bump (>= 0) or rebound."""
    kb = valve.values["coefficient"]
    kr = valve.values.get("coefficient_rebound", kb)
    return f"({w.c(kb)} if ({sign_of}) >= 0 else {w.c(kr)})"


def _pressure_drop(w: _Writer, valve, q: str) -> str:
    """Expression of ``p_a - p_b`` (Pa) at flow ``q`` a -> b (matches Valve.pressure_drop)."""
    v = valve.values
    if valve.model == "linear":
        return f"{w.c(v['resistance'])} * ({q})"
    if valve.model == "orifice":
        return f"({_orifice(w, valve, q)} * ({q}) * abs({q}))"
    qt, dpt = np.asarray(v["flow"], float), np.asarray(v["pressure_drop"], float)
    return f"({_table(w, q, qt, dpt, extend=False)} - {w.c(np.interp(0.0, qt, dpt))})"


def _flow(w: _Writer, valve, dp: str) -> str:
    """Expression of the flow a -> b at pressure drop ``dp`` (matches hydronet.timedomain.network._flow)."""
    v = valve.values
    if valve.model == "linear":
        return f"({dp}) / {w.c(v['resistance'])}"
    if valve.model == "orifice":
        return f"(copysign(sqrt(abs({dp}) / {_orifice(w, valve, dp)}), {dp}) if ({dp}) != 0 else 0.0)"
    q, d = np.asarray(v["flow"], float), np.asarray(v["pressure_drop"], float)
    return _table(w, dp, d - np.interp(0.0, q, d), q, extend=False)


def _body(vehicle) -> _Writer:
    """The generated body: from ``y``, ``u``, ``p`` to the names ``dy{i}`` and outputs."""
    w = _Writer()
    v, net = vehicle.vehicle, vehicle.network
    w("psi = y[2]; u_ = y[3]; vy = y[4]; r = y[5]; z = y[6]; zd = y[7]")
    w("phi = y[8]; phid = y[9]; th = y[10]; thd = y[11]")
    for line in driving.kernel_lines(w.c, v.wheelbase, v.steer_front):
        w(line)
    for i in range(4):
        w(f"xs{i} = y[{12 + i}] - (z + {w.c(vehicle.y[i])} * phi - {w.c(vehicle.x[i])} * th)")
        w(f"xsd{i} = y[{16 + i}] - (zd + {w.c(vehicle.y[i])} * phid - "
          f"{w.c(vehicle.x[i])} * thd)")
    # --- network: pressures, flows, hydraulic strut forces
    nc = len(net.compliant)
    for k, i in enumerate(net.compliant):
        w(f"pn{i} = y[{24 + k}]")
    npipe = len(net.pipes)
    for j in range(npipe):
        w(f"qp{j} = y[{24 + nc + j}]")
    for m in range(len(net.modes)):
        w(f"qm{m} = y[{24 + nc + npipe + 2 * m}]; pm{m} = y[{24 + nc + npipe + 2 * m + 1}]")
    for n in range(len(net.names)):
        terms = [f"{w.c(net.g[n, i])} * xsd{i}" for i in range(4) if net.g[n, i] != 0]
        terms += [f"-qp{j}" for j, (_, a, _, _, _) in enumerate(net.pipes) if a == n]
        terms += [f"qp{j}" for j, (_, _, b, _, _) in enumerate(net.pipes) if b == n]
        terms += [f"-qm{m}" for m, mode in enumerate(net.modes) if mode[1] == n]
        terms += [f"{w.c(float(mode[3]))} * qm{m}" for m, mode in enumerate(net.modes)
                  if mode[2] == n]
        w(f"in{n} = {_sum(terms)}")
    for j, (valve, child, parent, _) in enumerate(net.order):  # leaf to root: conservation
        w(f"qv{j} = in{child}  # {valve.name}")
        w(f"in{parent} = in{parent} + in{child}")
    for j, (valve, child, parent, sign) in reversed(list(enumerate(net.order))):  # pressures
        q = f"{sign} * qv{j}"
        w(f"pn{child} = pn{parent} + {sign} * {_pressure_drop(w, valve, q)}")
    for valve, a, b in net.between:
        w(f"qb = {_flow(w, valve, f'pn{a} - pn{b}')}")
        w(f"in{a} = in{a} - qb")
        w(f"in{b} = in{b} + qb")
    for k, i in enumerate(net.compliant):
        vap = w.c(VAPOUR)
        w(f"pc = pn{i} if pn{i} > {vap} else {vap}")
        w(f"cm = {w.c(net.oil[i])}")
        for _, pre, v_pre, gamma in net.gases[i]:
            w(f"if pc > {w.c(pre)}:")
            w(f"    cm += {w.c(v_pre)} * ({w.c(pre)} / pc) ** {w.c(1 / gamma)} / "
              f"({w.c(gamma)} * pc)")
        floor = 1e-3 * sum(v_pre / (gamma * pre) for _, pre, v_pre, gamma in net.gases[i])
        w("if cm <= 0:")
        w(f"    cm = {w.c(floor)}")
        w(f"dy{24 + k} = in{i} / cm")
    for j, (_, a, b, res, inert) in enumerate(net.pipes):
        w(f"dy{24 + nc + j} = (pn{a} - pn{b} - {w.c(res)} * qp{j}) / {w.c(inert)}")
    for m, (_, a, b, sign, res, inert, comp) in enumerate(net.modes):
        k = 24 + nc + npipe + 2 * m
        w(f"dy{k} = (pn{a} - {w.c(net.p_static[a])} - {w.c(float(sign))} * (pn{b} - "
          f"{w.c(net.p_static[b])}) - pm{m} - {w.c(res)} * qm{m}) / {w.c(inert)}")
        w(f"dy{k + 1} = qm{m} / {w.c(comp)}")
    # --- mechanical elements and strut forces
    for i in range(4):
        terms = [f"{w.c(net.k_bars[i, j])} * xs{j}" for j in range(4) if net.k_bars[i, j] != 0]
        terms += [f"{w.c(net.g[n, i])} * (pn{n} - {w.c(net.p_static[n])})"
                  for n in range(len(net.names)) if net.g[n, i] != 0]
        w(f"fs{i} = {_sum(terms)}")
    for comp, idx, quantity in net.corner_elements:
        for i in idx:
            x = f"xsd{i}" if quantity == "damping" else f"xs{i}"
            w(f"fs{i} += {_element_force(w, comp, x)}")
    # --- tyres
    for i in range(4):
        damping = (f" + {w.c(v.tyre_damping)} * (u[{13 + i}] - y[{16 + i}])"
                   if v.tyre_damping else "")
        w(f"fz{i} = {w.c(vehicle.fz_static[i])} + {w.c(v.tyre_rate)} * (u[{9 + i}] - y[{12 + i}])"
          + damping)
        w(f"if fz{i} < 0.0:")  # the wheel has left the road
        w(f"    fz{i} = 0.0")
    angles: dict[float, tuple] = {}  # steer gain -> (delta, cos, sin, tan or None)
    for gain in dict.fromkeys(float(g) for g in vehicle.steer_gain):
        if gain == 0.0:  # an unsteered axle: constants, no trigonometry
            angles[gain] = ("0.0", "1.0", "0.0", None)
            continue
        k = len(angles)
        w(f"dl{k} = {w.c(gain)} * steer; cd{k} = cos(dl{k}); sd{k} = sin(dl{k}); "
          f"td{k} = sd{k} / cd{k}")
        angles[gain] = (f"dl{k}", f"cd{k}", f"sd{k}", f"td{k}")
    o = len(w.p)
    w.p.extend(vehicle.tyre.kernel_parameters())
    for i in range(4):
        w(f"vxb = u_ - {w.c(vehicle.y[i])} * r; vyb = vy + {w.c(vehicle.x[i])} * r")
        delta, c, s, t = angles[float(vehicle.steer_gain[i])]
        w(f"vxw = vxb * {c} + vyb * {s}")
        w("av = abs(vxw)")
        w(f"kappa{i} = ({w.c(v.wheel_radius)} * y[{20 + i}] - vxw) / (av if av > 0.5 else 0.5)")
        w.output(f"alpha{i} = {delta} - atan2(vyb, vxb if vxb > 0.5 else 0.5)")
        # tan(alpha) = tan(delta - atan(q)) without the trigonometry (vx > 0: no quadrant)
        w("q = vyb / (vxb if vxb > 0.5 else 0.5)")
        if t is None:
            w(f"ta{i} = -q")
        else:   # a slip angle of exactly 90 degrees: tan's large finite value, no exception
            w(f"d = 1.0 + {t} * q")
            w(f"ta{i} = ({t} - q) / (d if d != 0.0 else 1e-300)")
        ta = f"ta{i}"
        if vehicle.n_lag:   # the tyre sees the lagged slip; the lag relaxes over sigma
            lag = 24 + vehicle.n_net + i
            w(f"dy{lag} = (ta{i} - y[{lag}]) * av / {_relaxation(w, vehicle, f'fz{i}')}")
            ta = f"y[{lag}]"
        w(f"fxw{i}, fyw{i} = tyre(kappa{i}, {ta}, fz{i}, {w.c(vehicle.mu)}, p, {o})")
        w(f"fx{i} = fxw{i} * {c} - fyw{i} * {s}; fy{i} = fxw{i} * {s} + fyw{i} * {c}")
    # --- body and wheels: the mass matrix's inverse times the forces (vehicle14's f)
    g, ms, hs, hg = v.gravity, v.sprung_mass, vehicle.h_s, vehicle.h_g
    sx, sy = float(vehicle.m_u @ vehicle.x), float(vehicle.m_u @ vehicle.y)
    w("sfx = fx0 + fx1 + fx2 + fx3; sfy = fy0 + fy1 + fy2 + fy3")
    geometry = vehicle.geometry   # without roll centres no jacking or overturning terms
    on_body = [f"(fs{i} + jk{i})" if geometry else f"fs{i}" for i in range(4)]
    if geometry:
        for i in range(4):
            w(f"jk{i} = {w.c(-vehicle.h_rc[i] / vehicle.y[i])} * fy{i}")
    w(f"f0 = sfx + {w.c(vehicle.mass)} * vy * r + {w.c(sx)} * r * r")
    w(f"f1 = sfy - {w.c(vehicle.mass)} * u_ * r + {w.c(sy)} * r * r")
    w(f"f2 = {_sum([f'{w.c(vehicle.x[i])} * fy{i} - {w.c(vehicle.y[i])} * fx{i}' for i in range(4)])}"
      f" - {w.c(sx)} * u_ * r - {w.c(sy)} * vy * r")
    w(f"f3 = {_sum([f'{w.c(vehicle.y[i])} * fs{i}' for i in range(4)])} + "
      f"{w.c(ms * g * hs)} * phi + {w.c(ms * hs)} * u_ * r")
    w(f"f4 = -({_sum([f'{w.c(vehicle.x[i])} * {on_body[i]}' for i in range(4)])}) + "
      f"{w.c(ms * g * hg)} * th + {w.c(ms * hg)} * vy * r")
    for row, name in enumerate(("dy3", "dy4", "dy5", "dy9", "dy11")):
        w(f"{name} = " + _sum([f"{w.c(vehicle.mass_inv[row, j])} * f{j}" for j in range(5)
                               if vehicle.mass_inv[row, j] != 0]))
    w(f"dy7 = ({' + '.join(on_body)}) / {w.c(ms)}")
    for i in range(4):
        load = f"-fs{i} + fz{i}"
        if geometry:   # the wheel's own side inertia at its centre loads the tyres
            arm = v.wheel_radius - vehicle.h_rc[i]
            w(f"ov = {w.c(-vehicle.m_u[i] * arm / vehicle.y[i])} * (dy4 + u_ * r + "
              f"{w.c(vehicle.x[i])} * dy5)")
            load = f"-fs{i} - jk{i} - ov + fz{i}"
        w(f"dy{16 + i} = ({load} - {w.c(vehicle.fz_static[i])}) / {w.c(vehicle.m_u[i])}")
        brake = f"(u[{5 + i}] * tanh(y[{20 + i}] / 0.5) if u[{5 + i}] else 0.0)"
        w(f"dy{20 + i} = (u[{1 + i}] + dq{i} - {brake} - "
          f"{w.c(v.wheel_radius)} * fxw{i}) / {w.c(v.wheel_spin_inertia)}")
        w(f"dy{12 + i} = y[{16 + i}]")
    w("dy0 = u_ * cos(psi) - vy * sin(psi); dy1 = u_ * sin(psi) + vy * cos(psi)")
    w("dy2 = r; dy6 = zd; dy8 = phid; dy10 = thd")
    return w


def _relaxation(w: _Writer, vehicle, fz: str) -> str:
    """Expression of a tyre's relaxation length (m) at load ``fz`` (matches
    ``FourteenDOF.relaxation_length``)."""
    kind, *c = vehicle.relaxation
    if kind == "constant":
        return w.c(c[0])
    a, b, r0 = c
    x = f"(({fz}) / {w.c(b)})"
    return (f"max({w.c(2 * a * r0)} * {x} / (1.0 + {x} * {x}), {w.c(vehicle.RELAXATION_FLOOR)})")


def _element_force(w: _Writer, comp, x: str) -> str:
    """Expression of a spring, damper or bump-stop force at ``x`` (matches their ``force``)."""
    v = comp.values
    if comp.type_name == "bump_stop":
        expr = f"{w.c(v['rate'])} * max({x} - {w.c(v['bump_clearance'])}, 0.0)"
        if "rebound_clearance" in v:
            expr += f" + {w.c(v['rate'])} * min({x} + {w.c(v['rebound_clearance'])}, 0.0)"
        return expr
    if comp.rate_key in v:
        return f"{w.c(v[comp.rate_key])} * {x}"
    xs, fs = np.asarray(v[comp.table_key], float), np.asarray(v["force"], float)
    return f"({_table(w, x, xs, fs, extend=True)} - {w.c(np.interp(0.0, xs, fs))})"


def source(vehicle, target: str = "python") -> tuple[str, np.ndarray]:
    """``(module source, parameter vector)`` of the kernel of ``vehicle`` (a FourteenDOF).

    ``target`` is ``"python"`` (functions return lists) or ``"numba"`` (njit-decorated,
    returning arrays).

    Parameters
    ----------
    vehicle : FourteenDOF
        The vehicle and design.
    target : {"python", "numba"}
        ``python`` writes every number as a literal; ``numba`` reads them from ``p``, so the
        source depends only on the structure.

    Returns
    -------
    tuple
        ``(text, p)``: the module's source, defining ``rhs(y, u, p)`` and
        ``outputs(y, u, p)`` (and, for numba, the Jacobian functions), and the parameter
        vector ``p`` (numpy.ndarray, each entry in its own SI unit).
    """
    w = _body(vehicle)
    n = vehicle.size
    n_out = sum(k for _, k in OUTPUTS) + len(vehicle.network.names)
    outs = ([f"{name}{i}" for name in ("fz", "fs", "xs", "kappa", "alpha", "fx", "fy")
             for i in range(4)] + ["dy4 + u_ * r", "dy3 - vy * r", "dy7", "dy9", "dy11",
                                 "steer"]
            + [f"pn{i}" for i in range(len(vehicle.network.names))])
    assert len(outs) == n_out
    body, out_body = w.body(outputs=False), w.body(outputs=True)
    numba = target == "numba"
    if not numba:  # plain Python: numbers as literals (an index costs more than the arithmetic)
        import re
        values = w.p

        def literal(text):   # the driver's slots stay entries of p (set per run)
            return re.sub(r"\bp\[(\d+)\]", lambda m: repr(values[int(m.group(1))])
                          if int(m.group(1)) >= driving.SLOTS else m.group(0), text)
        body, out_body = literal(body), literal(out_body)
    deco = "@njit(cache=True)\n" if numba else ""
    head = ("from math import sin, cos, tan, atan, atan2, exp, sqrt, tanh, copysign, degrees\n"
            "import numpy as np\n")
    helpers = vehicle.tyre.kernel_source(numba)
    if numba:
        head += "from numba import njit\n"
        helpers = helpers.replace("\ndef ", "\n@njit(cache=True)\ndef ")

    def ending(names, size):
        if not numba:
            return f"    return [{', '.join(names)}]\n"
        lines = [f"    out = np.empty({size})"]
        lines += [f"    out[{k}] = {e}" for k, e in enumerate(names)]
        return "\n".join(lines) + "\n    return out\n"
    text = (head + helpers + f"\n\n{deco}def rhs(y, u, p):\n" + body + "\n"
            + ending([f"dy{i}" for i in range(n)], n)
            + f"\n\n{deco}def outputs(y, u, p):\n" + out_body + "\n" + ending(outs, n_out))
    if numba:
        from hydronet.timedomain.integrator_source import SOURCE
        into = "\n".join(f"    out[{k}] = dy{k}" for k in range(n))
        out_into = "\n".join(f"    out[{k}] = {e}" for k, e in enumerate(outs))
        text += (f"\n\n{deco}def rhs_into(y, u, p, out):\n    \"\"\"rhs() written into out (no "
                 f"allocation).\"\"\"\n" + body + "\n" + into + "\n"
                 + f"\n\n{deco}def outputs_into(y, u, p, out):\n    \"\"\"outputs() written into "
                 f"out.\"\"\"\n" + out_body + "\n" + out_into + "\n" + NUMBA_JACOBIAN + SOURCE)
    return text, np.array(w.p)


class Kernel:
    """A compiled right-hand side: ``rhs(y, u)``, ``outputs(y, u)`` and, with numba,
    ``jacobian(y, u)`` and the compiled integrator.

    Parameters
    ----------
    vehicle : FourteenDOF
        The vehicle and design.
    engine : {"auto", "numba", "generated", "python"}
        ``numba``: the data kernel (:mod:`hydronet.timedomain.datakernel`), compiled once per
        installation, the topology given as data; ``generated``: this module's straight-line
        source of the topology compiled by numba (once per topology); ``python``: that
        source as plain Python; ``auto``: numba when it is installed and its kernel is built
        (:func:`compiled_ready`), else python.
    """

    def __init__(self, vehicle, engine: str = "auto"):
        engine = resolve_engine(engine)
        if engine in ("numba", "generated") and not numba_available():
            from hydronet.errors import HydronetError
            raise HydronetError(f"engine {engine} needs the optional fast extra: pip install "
                                "'hydronet[fast]' (or use engine python)")
        self.engine = engine
        self._index = range(vehicle.size)
        self.n_outputs = sum(k for _, k in OUTPUTS) + len(vehicle.network.names)
        if engine == "numba":
            from hydronet.timedomain.packing import pack
            module, p = data_module(), pack(vehicle)
        else:
            text, p = source(vehicle, "numba" if engine == "generated" else "python")
            module = _load(text, engine)
        if engine in ("numba", "generated"):
            self.p = p
            self._rhs, self._out, self._jac = module.rhs, module.outputs, module.jacobian
            self._batch = module.outputs_batch
            self._columns = module.jacobian_columns
            self.integrate = module.integrate
            self.sample_outputs = module.sample_outputs
        else:
            self.p = p.tolist()
            self._rhs, self._out, self._jac = module.rhs, module.outputs, None
            self.integrate = self.sample_outputs = None

    def set_driver(self, driver: np.ndarray | None) -> None:
        """Put a run's driver into the parameter vector's first slots (zero: none).

        Parameters
        ----------
        driver : numpy.ndarray or None
            :func:`hydronet.timedomain.driver.parameters` of the run, or None.
        """
        values = np.zeros(driving.SLOTS) if driver is None else np.asarray(driver, float)
        for k, value in enumerate(values):
            self.p[k] = float(value)

    def integrand(self, inputs):
        """``(f(y, t), jac(y, t))`` for :func:`scipy.integrate.odeint`, with the
        N_INPUTS inputs ``u`` from ``inputs(t)`` (an array).

        Parameters
        ----------
        inputs : callable
            ``inputs(t)`` with ``t`` in s: the N_INPUTS inputs as an array (vehicle14.INPUTS): steer (rad), drive
            torques FL..RR (N m), brake torques FL..RR (N m, >= 0), road heights FL..RR (m).

        Returns
        -------
        tuple
            ``(f, jac)``: the right-hand side ``f(y, t)`` and an inexact Jacobian
            ``jac(y, t)`` that differences only the stiff columns (:class:`_StiffColumns`;
            its ``stiff`` holds their indices after the first call).
        """
        rhs, p = self._rhs, self.p
        if self.engine == "python":
            def f(y, t):
                return rhs(y.tolist(), inputs(t).tolist(), p)
            return f, _StiffColumns(_differences(f, len(self._index)))
        full, part = self._jac, self._columns

        def columns(y, t, cols):  # compiled: one call for the whole Jacobian
            u = inputs(t)
            return full(y, u, p) if cols is None else part(y, u, p, cols)
        return (lambda y, t: rhs(y, inputs(t), p)), _StiffColumns(columns)

    def rhs(self, y: np.ndarray, u) -> np.ndarray:
        """d y / d t at state ``y`` and inputs ``u``.

        Parameters
        ----------
        y : numpy.ndarray
            State, ordered as :meth:`FourteenDOF.initial_state
            <hydronet.timedomain.vehicle14.FourteenDOF.initial_state>` (SI units).
        u : array_like, shape (N_INPUTS,)
            Inputs: steer (rad), drive torques (N m), brake torques (N m), road heights (m).

        Returns
        -------
        numpy.ndarray
            The state rates (SI units per s).
        """
        if self.engine != "python":
            return self._rhs(y, np.asarray(u, float), self.p)
        return np.array(self._rhs(y.tolist(), list(u), self.p))

    def outputs(self, y: np.ndarray, u) -> np.ndarray:
        """Outputs (:data:`OUTPUTS`, then net pressures) at one state (``y`` 1-D) or at each
        row of ``y`` and ``u`` (2-D).

        Parameters
        ----------
        y : numpy.ndarray, shape (size,) or (samples, size)
            State or states (SI units, as for :meth:`rhs`).
        u : array_like, shape (N_INPUTS,) or (samples, N_INPUTS)
            Inputs (rad, N m, N m, m, as for :meth:`rhs`).

        Returns
        -------
        numpy.ndarray, shape (outputs,) or (samples, outputs)
            The outputs flattened in :data:`OUTPUTS` order (N, m, rad, m/s^2, rad/s^2),
            then every net's absolute pressure (Pa).
        """
        y, u = np.asarray(y, float), np.asarray(u, float)
        if y.ndim == 2 and self.engine != "python" and len(y):
            return self._batch(np.ascontiguousarray(y), np.ascontiguousarray(u), self.p)
        if y.ndim == 2 and len(y):  # plain Python: one conversion for all samples
            out, p = self._out, self.p
            return np.array([out(yk, uk, p) for yk, uk in zip(y.tolist(), u.tolist(),
                                                               strict=True)])
        if y.ndim == 2:
            return np.array([self.outputs(yk, uk) for yk, uk in zip(y, u)]).reshape(len(y), -1)
        if self.engine != "python":
            return self._out(y, u, self.p)
        return np.array(self._out(y.tolist(), u.tolist(), self.p))

    def jacobian(self, y: np.ndarray, u) -> np.ndarray | None:
        """d rhs / d y by compiled forward differences (numba), or None.

        Parameters
        ----------
        y : numpy.ndarray
            State (SI units, as for :meth:`rhs`).
        u : array_like, shape (N_INPUTS,)
            Inputs (rad, N m, N m, m, as for :meth:`rhs`).

        Returns
        -------
        numpy.ndarray, shape (size, size), or None
            Every column of the Jacobian; None with the python engine.
        """
        if self._jac is None:
            return None
        return self._jac(y, np.asarray(u, float), self.p)


class _StiffColumns:
    """An inexact Newton Jacobian for LSODA's stiff mode: every column at the first call,
    then forward differences of only the *stiff* columns (those whose own rate ``|J_jj|``
    exceeded ``FAST`` 1/s there: the wheel spins under tyre slip, oil-only pressures), the
    others zero. A Jacobian then costs a few right-hand sides instead of one per state. The
    Newton iteration converges to the same corrector solution, so the accuracy is the
    integrator's tolerance (tested against the reference); LSODA takes smaller steps if
    convergence slows.

    ``columns(y, t, cols)`` returns the Jacobian with the listed columns (all of them when
    ``cols`` is None).
    """

    FAST = 100.0

    def __init__(self, columns):
        self._columns, self.stiff = columns, None

    def __call__(self, y, t):
        if self.stiff is None:
            jac = self._columns(y, t, None)
            self.stiff = np.array([j for j in range(len(y)) if abs(jac[j, j]) > self.FAST],
                                  dtype=np.int64)
            return jac
        return self._columns(y, t, self.stiff)


def _differences(f, n: int):
    """``columns(y, t, cols)`` by forward differences of ``f`` in plain Python."""
    def columns(y, t, cols):
        f0 = np.asarray(f(y, t))
        jac = np.zeros((n, n))
        for j in range(n) if cols is None else cols:
            h = 1.4901161193847656e-08 * max(abs(y[j]), 1e-3 if j < 24 else 1.0)
            yy = y.copy()
            yy[j] += h
            jac[:, j] = (np.asarray(f(yy, t)) - f0) / h
        return jac
    return columns
