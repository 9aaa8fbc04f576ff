"""One compiled right-hand side for every topology: the network as data.

:mod:`hydronet.timedomain.kernel` writes a topology's equations as straight-line source;
compiled by numba, each new topology then costs a compilation (25-30 s on two cores). This
module writes the same equations once, as loops over the records of the data vector
(:mod:`hydronet.timedomain.packing`): the chamber incidence, the compliant nets and their
gas, the pipes, the valve trees (leaf to root for the flows, root to leaf for the
pressures), the valves between compliant nets, the bars and the corner elements, with
every valve and force law a tagged record. The body, wheels, tyres (the built-in Magic
Formula forms and ``.tir`` files) and driver are those of the generated kernel. The module's
text does not depend on the circuit, so numba compiles it once per installation (cached on
disk with the generated kernels); any topology then runs compiled at once.

The text ends with the generated kernel's Jacobian helpers and the compiled integrator
(:mod:`hydronet.timedomain.integrator_source`), which call ``rhs``/``rhs_into`` with the
data vector as their parameter vector ``p``. ``tests/test_datakernel.py`` checks it
against the numpy reference at random states to 1e-9 for circuits using every element.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

from hydronet.timedomain import packing
from hydronet.timedomain.network import VAPOUR

BODY = '''

@njit(cache=True, inline='always')
def valve_drop(p, at, q):
    """p_a - p_b (Pa) of the valve law at p[at] at flow q (m^3/s) a -> b."""
    tag = int(p[at])
    if tag == VALVE_LINEAR:
        return p[at + 1] * q
    if tag == VALVE_ORIFICE:
        k = p[at + 1] if q >= 0 else p[at + 2]
        return k * q * abs(q)
    n = int(p[at + 1])
    return held(q, p, at + 3, at + 3 + n, n, 0.0) - p[at + 2]


@njit(cache=True, inline='always')
def valve_flow(p, at, dp):
    """Flow a -> b (m^3/s) of the valve law at p[at] at the pressure drop dp (Pa)."""
    tag = int(p[at])
    if tag == VALVE_LINEAR:
        return dp / p[at + 1]
    if tag == VALVE_ORIFICE:
        if dp == 0.0:
            return 0.0
        k = p[at + 1] if dp >= 0 else p[at + 2]
        return copysign(sqrt(abs(dp) / k), dp)
    n = int(p[at + 1])
    return held(dp, p, at + 3 + n, at + 3, n, p[at + 2])


@njit(cache=True)
def held(x, p, xs, ys, n, shift):
    """np.interp(x, p[xs:xs+n] - shift, p[ys:ys+n]): linear, held at the ends (NaN stays
    NaN)."""
    if x != x:
        return x
    if x <= p[xs] - shift:
        return p[ys]
    for i in range(n - 1):
        if x < p[xs + i + 1] - shift:
            return p[ys + i] + (p[ys + i + 1] - p[ys + i]) / (p[xs + i + 1] - p[xs + i]) * (
                x - (p[xs + i] - shift))
    return p[ys + n - 1]


@njit(cache=True, inline='always')
def element_force(p, at, x):
    """Force (N) of the spring, damper or stop law at p[at] at deflection or rate x."""
    tag = int(p[at])
    if tag == FORCE_LINEAR:
        return p[at + 1] * x
    if tag == FORCE_STOP:
        f = p[at + 1] * max(x - p[at + 2], 0.0)
        if p[at + 3] != 0.0:
            f += p[at + 1] * min(x + p[at + 4], 0.0)
        return f
    n = int(p[at + 1])
    xs, fs = at + 3, at + 3 + n
    if x < p[xs]:    # continued with the end slopes
        return p[fs] - p[at + 2] + (p[fs + 1] - p[fs]) / (p[xs + 1] - p[xs]) * (x - p[xs])
    if x > p[xs + n - 1]:
        return p[fs + n - 1] - p[at + 2] + (p[fs + n - 1] - p[fs + n - 2]) / (
            p[xs + n - 1] - p[xs + n - 2]) * (x - p[xs + n - 1])
    return held(x, p, xs, fs, n, 0.0) - p[at + 2]


@njit(cache=True, inline='always')
def tyre(kappa, ta, fz, mu, p, kind, o):
    """(Fx, Fy) (N) of the vector's tyre (kind and coefficients' offset o from the head)."""
    if kind == TYRE_TIR:
        return tir_tyre(kappa, ta, fz, mu, p, o)
    if kind == TYRE_MF1987:
        return mf1987_tyre(kappa, ta, fz, mu, p, o)
    return mf1989_tyre(kappa, ta, fz, mu, p, o)


@njit(cache=True)
def network(y, p, dy, pn, xsd0, xsd1, xsd2, xsd3):
    """The network at the strut rates xsd (m/s): every net's pressure (Pa) into pn, the
    compliant nets' pressure rates and the pipes' flow rates into dy."""
    nn = int(p[N_NETS]); nc = int(p[N_COMPLIANT]); npipe = int(p[N_PIPES])
    ag = int(p[AT_G]); ac = int(p[AT_COMPLIANT]); ap = int(p[AT_PIPES])
    laws = int(p[AT_LAWS])
    inflow = np.zeros(nn)   # the oil flowing into each net (m^3/s)
    for k in range(nc):
        pn[int(p[ac + COMPLIANT_RECORD * k])] = y[24 + k]
    # each corner
    for k in range(int(p[INCIDENCE_SPAN + @]), int(p[INCIDENCE_SPAN + @ + 1])):   # G X'
        rec = ag + INCIDENCE_RECORD * k
        inflow[int(p[rec])] += p[rec + 1] * xsd@
    # end
    for j in range(npipe):
        a = int(p[ap + PIPE_RECORD * j]); b = int(p[ap + PIPE_RECORD * j + 1])
        qp = y[24 + nc + j]
        inflow[a] -= qp
        inflow[b] += qp
    am = int(p[AT_MODES]); nm = int(p[N_MODES])
    for m in range(nm):   # modes of distributed pipes: flow out of a, into (or out of) b
        rec = am + MODE_RECORD * m
        qm = y[24 + nc + npipe + 2 * m]
        inflow[int(p[rec])] -= qm
        inflow[int(p[rec + 1])] += p[rec + 2] * qm
    ao = int(p[AT_ORDER]); no = int(p[N_ORDER])
    for j in range(no):   # leaf to root: conservation (a child's inflow is its valve's flow)
        rec = ao + ORDER_RECORD * j
        inflow[int(p[rec + 2])] += inflow[int(p[rec + 1])]
    for j in range(no - 1, -1, -1):   # root to leaf: pressures through the valve laws
        rec = ao + ORDER_RECORD * j
        child = int(p[rec + 1]); sign = p[rec + 3]
        pn[child] = pn[int(p[rec + 2])] + sign * valve_drop(p, laws + int(p[rec]),
                                                            sign * inflow[child])
    ab = int(p[AT_BETWEEN])
    for j in range(int(p[N_BETWEEN])):
        rec = ab + BETWEEN_RECORD * j
        a = int(p[rec + 1]); b = int(p[rec + 2])
        qb = valve_flow(p, laws + int(p[rec]), pn[a] - pn[b])
        inflow[a] -= qb
        inflow[b] += qb
    gases = int(p[AT_GASES])
    for k in range(nc):
        rec = ac + COMPLIANT_RECORD * k
        i = int(p[rec])
        pc = pn[i] if pn[i] > VAPOUR else VAPOUR
        cm = p[rec + 3]
        for m in range(int(p[rec + 1])):
            g = gases + int(p[rec + 2]) + GAS_RECORD * m
            if pc > p[g]:
                cm += p[g + 1] * (p[g] / pc) ** p[g + 2] / (p[g + 3] * pc)
        if cm <= 0:
            cm = p[rec + 4]
        dy[24 + k] = inflow[i] / cm
    for j in range(npipe):
        rec = ap + PIPE_RECORD * j
        dy[24 + nc + j] = (pn[int(p[rec])] - pn[int(p[rec + 1])] - p[rec + 2]
                           * y[24 + nc + j]) / p[rec + 3]
    aps = int(p[AT_PSTATIC])
    for m in range(nm):
        rec = am + MODE_RECORD * m
        a = int(p[rec]); b = int(p[rec + 1])
        k = 24 + nc + npipe + 2 * m
        dy[k] = (pn[a] - p[aps + a] - p[rec + 2] * (pn[b] - p[aps + b]) - y[k + 1]
                 - p[rec + 3] * y[k]) / p[rec + 4]
        dy[k + 1] = y[k] / p[rec + 5]


@njit(cache=True)
def evaluate(y, u, p, dy, out):
    """The state rates into dy and the outputs into out. (Lines between 'each corner' and
    'end' are written once per corner, @ its index; the blocks under 'if outputs:' are left
    out of rates(), the same function without outputs.)"""
    outputs = True
    psi = y[2]; u_ = y[3]; vy = y[4]; r = y[5]; z = y[6]; zd = y[7]
    phi = y[8]; phid = y[9]; th = y[10]; thd = y[11]
    # --- driver (its slots p[0:SLOTS])
    steer = u[0]
    if p[0] != 0.0:
        ex = y[0] - p[1]; ey = y[1] - p[2]
        rho = sqrt(ex * ex + ey * ey)
        e = atan2(ey, ex) + p[4] * 1.5707963267948966 - (y[2] + atan2(y[4], y[3]))
        ec = p[4] * atan2(sin(e), cos(e))
        uu = y[3] if y[3] > 1.0 else 1.0
        wb = p[WHEELBASE]
        steer = p[DRIVER_GAIN] * p[4] * (wb / p[3] + wb * p[5] * p[5] / (uu * uu) * (rho - p[3])
                                         + 2.0 * p[6] * p[5] * wb / uu * ec)
    dq = p[7] * (u[17] - y[3]) if p[7] != 0.0 else 0.0
    # each corner
    xs@ = y[12 + @] - (z + p[CY + @] * phi - p[CX + @] * th)
    xsd@ = y[16 + @] - (zd + p[CY + @] * phid - p[CX + @] * thd)
    # end
    # --- network: pressures (into pn), flows and their rates (into dy)
    nn = int(p[N_NETS]); nc = int(p[N_COMPLIANT]); npipe = int(p[N_PIPES])
    ag = int(p[AT_G]); laws = int(p[AT_LAWS])
    pn = np.empty(nn)
    network(y, p, dy, pn, xsd0, xsd1, xsd2, xsd3)
    # --- mechanical elements and strut forces
    akb = int(p[AT_KBARS]); aps = int(p[AT_PSTATIC])
    # each corner
    fs@ = (p[akb + 4 * @] * xs0 + p[akb + 4 * @ + 1] * xs1 + p[akb + 4 * @ + 2] * xs2
           + p[akb + 4 * @ + 3] * xs3)
    # end
    # each corner
    for k in range(int(p[INCIDENCE_SPAN + @]), int(p[INCIDENCE_SPAN + @ + 1])):   # G^T dp
        rec = ag + INCIDENCE_RECORD * k
        n = int(p[rec])
        fs@ += p[rec + 1] * (pn[n] - p[aps + n])
    # end
    ae = int(p[AT_ELEMENTS])
    for k in range(int(p[N_ELEMENTS])):
        rec = ae + ELEMENT_RECORD * k
        law = laws + int(p[rec])
        rate = p[rec + 1] != 0.0
        # each corner
        if p[rec + 2 + @] != 0.0:
            fs@ += element_force(p, law, xsd@ if rate else xs@)
        # end
    # --- tyres
    td = p[TYRE_DAMPING]
    # each corner
    fz@ = p[FZ_STATIC + @] + p[TYRE_RATE] * (u[9 + @] - y[12 + @])
    if td != 0.0:
        fz@ += td * (u[13 + @] - y[16 + @])
    if fz@ < 0.0:   # the wheel has left the road (NaN stays NaN)
        fz@ = 0.0
    # end
    lag = 24 + nc + npipe + 2 * int(p[N_MODES])
    n_lag = int(p[N_LAG])
    radius = p[WHEEL_RADIUS]
    mu = p[MU]
    tyre_kind = int(p[TYRE_KIND]); tyre_at = int(p[TYRE_AT])
    # each corner
    gain = p[STEER_GAIN + @]
    delta = gain * steer
    if gain == 0.0:
        c = 1.0; s = 0.0
    else:
        c = cos(delta); s = sin(delta)
    vxb = u_ - p[CY + @] * r; vyb = vy + p[CX + @] * r
    vxw = vxb * c + vyb * s
    av = abs(vxw)
    kappa = (radius * y[20 + @] - vxw) / (av if av > 0.5 else 0.5)
    q = vyb / (vxb if vxb > 0.5 else 0.5)
    if gain == 0.0:
        ta = -q
    else:
        t = s / c
        d = 1.0 + t * q
        ta = (t - q) / (d if d != 0.0 else 1e-300)
    if n_lag:   # the tyre sees the lagged slip; the lag relaxes over sigma
        dy[lag + @] = (ta - y[lag + @]) * av / relaxation(p, fz@)
        ta = y[lag + @]
    fxw@, fyw = tyre(kappa, ta, fz@, mu, p, tyre_kind, tyre_at)
    fx@ = fxw@ * c - fyw * s
    fy@ = fxw@ * s + fyw * c
    if outputs:
        out[12 + @] = kappa
        out[16 + @] = delta - atan2(vyb, vxb if vxb > 0.5 else 0.5)
    # end
    # --- body and wheels: the mass matrix's inverse times the forces (vehicle14's f)
    geometry = p[GEOMETRY] != 0.0
    mass = p[MASS]; sx = p[SX]; sy = p[SY]
    f0 = fx0 + fx1 + fx2 + fx3 + mass * vy * r + sx * r * r
    f1 = fy0 + fy1 + fy2 + fy3 - mass * u_ * r + sy * r * r
    f2 = (p[CX] * fy0 - p[CY] * fx0 + p[CX + 1] * fy1 - p[CY + 1] * fx1
          + p[CX + 2] * fy2 - p[CY + 2] * fx2 + p[CX + 3] * fy3 - p[CY + 3] * fx3
          - sx * u_ * r - sy * vy * r)
    # each corner
    jk@ = p[JACKING + @] * fy@ if geometry else 0.0
    # end
    f3 = (p[CY] * fs0 + p[CY + 1] * fs1 + p[CY + 2] * fs2 + p[CY + 3] * fs3
          + p[ROLL_G] * phi + p[ROLL_C] * u_ * r)
    f4 = (-(p[CX] * (fs0 + jk0) + p[CX + 1] * (fs1 + jk1) + p[CX + 2] * (fs2 + jk2)
            + p[CX + 3] * (fs3 + jk3)) + p[PITCH_G] * th + p[PITCH_C] * vy * r)
    mi = MASS_INV
    dy[3] = p[mi] * f0 + p[mi + 1] * f1 + p[mi + 2] * f2 + p[mi + 3] * f3 + p[mi + 4] * f4
    dy[4] = p[mi + 5] * f0 + p[mi + 6] * f1 + p[mi + 7] * f2 + p[mi + 8] * f3 + p[mi + 9] * f4
    dy[5] = p[mi + 10] * f0 + p[mi + 11] * f1 + p[mi + 12] * f2 + p[mi + 13] * f3 + p[mi + 14] * f4
    dy[9] = p[mi + 15] * f0 + p[mi + 16] * f1 + p[mi + 17] * f2 + p[mi + 18] * f3 + p[mi + 19] * f4
    dy[11] = p[mi + 20] * f0 + p[mi + 21] * f1 + p[mi + 22] * f2 + p[mi + 23] * f3 + p[mi + 24] * f4
    dy[7] = (fs0 + jk0 + fs1 + jk1 + fs2 + jk2 + fs3 + jk3) / p[SPRUNG]
    # each corner
    load = -fs@ + fz@
    if geometry:   # the wheel's own side inertia at its centre loads the tyres
        load -= jk@ + p[OVERTURN + @] * (dy[4] + u_ * r + p[CX + @] * dy[5])
    dy[16 + @] = (load - p[FZ_STATIC + @]) / p[UNSPRUNG + @]
    brake = u[5 + @] * tanh(y[20 + @] / 0.5) if u[5 + @] else 0.0
    dy[20 + @] = (u[1 + @] + p[8 + @] * dq - brake - radius * fxw@) / p[SPIN_INERTIA]
    dy[12 + @] = y[16 + @]
    # end
    dy[0] = u_ * cos(psi) - vy * sin(psi); dy[1] = u_ * sin(psi) + vy * cos(psi)
    dy[2] = r; dy[6] = zd; dy[8] = phid; dy[10] = thd
    if outputs:
        # each corner
        out[@] = fz@; out[4 + @] = fs@; out[8 + @] = xs@
        out[20 + @] = fx@; out[24 + @] = fy@
        # end
        out[28] = dy[4] + u_ * r; out[29] = dy[3] - vy * r; out[30] = dy[7]
        out[31] = dy[9]; out[32] = dy[11]; out[33] = steer
        for n in range(nn):
            out[34 + n] = pn[n]


@njit(cache=True)
def relaxation(p, fz):
    """A tyre's relaxation length (m) at load fz (N)."""
    if int(p[RELAX_KIND]) == RELAX_CONSTANT:
        return p[RELAX]
    x = fz / p[RELAX + 1]
    return max(p[RELAX] * x / (1.0 + x * x), p[RELAX + 2])


@njit(cache=True)
def size_of(p):
    """The number of states of the vector's vehicle."""
    return 24 + int(p[N_COMPLIANT]) + int(p[N_PIPES]) + 2 * int(p[N_MODES]) + int(p[N_LAG])


@njit(cache=True)
def n_outputs(p):
    """The number of outputs: OUTPUTS, then every net's pressure."""
    return 34 + int(p[N_NETS])


@njit(cache=True)
def rhs(y, u, p):
    """d y / d t."""
    dy = np.empty(y.size)
    rates(y, u, p, dy)
    return dy


@njit(cache=True)
def rhs_into(y, u, p, out):
    """rhs() written into out."""
    rates(y, u, p, out)


@njit(cache=True)
def outputs(y, u, p):
    """The outputs (OUTPUTS, then every net's pressure)."""
    dy = np.empty(y.size)
    out = np.empty(n_outputs(p))
    evaluate(y, u, p, dy, out)
    return out


@njit(cache=True)
def outputs_into(y, u, p, out):
    """outputs() written into out."""
    dy = np.empty(y.size)
    evaluate(y, u, p, dy, out)
'''


def source() -> str:
    """The data kernel module's whole text: constants, tyres, the generic right-hand side,
    the Jacobian helpers and the compiled integrator. It depends on no circuit.

    Returns
    -------
    str
    """
    from hydronet.timedomain.integrator_source import SOURCE
    from hydronet.timedomain.kernel_text import NUMBA_JACOBIAN, TYRE_HELPER
    from hydronet.timedomain.tir import data_source
    from hydronet.timedomain.tyres import lateral_source
    constants = dict(packing.OFFSET)
    for name in ("COMPLIANT_RECORD", "GAS_RECORD", "INCIDENCE_RECORD", "PIPE_RECORD",
                 "MODE_RECORD", "ORDER_RECORD",
                 "BETWEEN_RECORD", "ELEMENT_RECORD", "VALVE_LINEAR", "VALVE_ORIFICE",
                 "VALVE_TABLE", "FORCE_LINEAR", "FORCE_STOP", "FORCE_TABLE", "TYRE_MF1987",
                 "TYRE_MF1989", "TYRE_TIR", "RELAX_NONE", "RELAX_CONSTANT", "RELAX_TIR"):
        constants[name] = getattr(packing, name)
    head = ("from math import sin, cos, tan, atan, atan2, exp, sqrt, tanh, copysign, degrees\n"
            "import numpy as np\nfrom numba import njit\n\n"
            + "\n".join(f"{k} = {v}" for k, v in constants.items())
            + f"\nVAPOUR = {VAPOUR!r}\n")
    helpers = ""
    for form in ("1987", "1989"):
        helpers += (TYRE_HELPER.replace("{LATERAL}", lateral_source(form))
                    .replace("def tyre(", f"def mf{form}_tyre(", 1))
    helpers += data_source("tir_tyre")
    helpers = helpers.replace("\ndef ", "\n@njit(cache=True)\ndef ")
    body = _each_corner(BODY)
    return head + helpers + body + _without_outputs(body) + NUMBA_JACOBIAN + SOURCE


def _without_outputs(text: str) -> str:
    """``rates(y, u, p, dy)``: ``evaluate`` without its ``if outputs:`` blocks (no stores to
    ``out`` that the compiler would have to order against the loads of ``p``)."""
    start = text.index("@njit(cache=True)\ndef evaluate(")
    end = text.index("\n@njit", start + 10)
    out, skip = [], None
    for line in text[start:end].split("\n"):
        indent = len(line) - len(line.lstrip())
        if skip is not None and line.strip() and indent <= skip:
            skip = None
        if skip is not None:
            continue
        if line.strip() == "if outputs:":
            skip = indent
            continue
        if line.strip() != "outputs = True":
            out.append(line)
    text = "\n".join(out).replace("def evaluate(y, u, p, dy, out):", "def rates(y, u, p, dy):")
    doc_end = text.index('"""', text.index('"""') + 3) + 3
    doc = '"""The state rates into dy (evaluate() without its outputs)."""'
    return text[:text.index('"""')] + doc \
        + text[doc_end:] + "\n"


def _each_corner(text: str) -> str:
    """Write the lines between ``# each corner`` and ``# end`` once per corner, ``@`` its
    index: the corners' quantities are scalars, not arrays (no allocation per call)."""
    out, block = [], None
    for line in text.split("\n"):
        stripped = line.strip()
        if stripped == "# each corner":
            block = []
            continue
        if stripped == "# end" and block is not None:
            out += [row.replace("@", str(i)) for i in range(4) for row in block]
            block = None
            continue
        if block is not None:
            block.append(line)
        else:
            out.append(line)
    return "\n".join(out)
