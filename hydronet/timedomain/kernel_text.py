"""Source texts shared by the generated kernels (:mod:`hydronet.timedomain.kernel`) and the data
kernel (:mod:`hydronet.timedomain.datakernel`): the built-in Magic Formula sets' ``tyre``
helper and the numba Jacobian helpers.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

TYRE_HELPER = '''
def tyre(kappa, ta, fz, mu, p, o):
    """Magic Formula under combined slip (thesis eqs 4.25-4.28), a = p[o:o+11], b after;
    ta is the tangent of the slip angle."""
    if kappa < -0.999:
        kappa = -0.999
    sx = kappa / (1 + kappa)
    sy = ta / (1 + kappa)
    s = sqrt(sx * sx + sy * sy)
    if s <= 1e-12:
        return 0.0, 0.0
    f = fz / 1000.0 if fz > 0 else 0.0
    ff = f * f
    k = s / (1 - s) if s < 0.999 else s / (1 - 0.999)
    c = p[o]
    d = mu * (p[o + 1] * ff + p[o + 2] * f)
    cd = c * d
    bb = (p[o + 3] * ff + p[o + 4] * f) * exp(-p[o + 5] * f) / cd if cd != 0 else 0.0
    e = p[o + 6] * ff + p[o + 7] * f + p[o + 8]
    bx = bb * (100.0 * k + p[o + 9] * f + p[o + 10])
    fx0 = d * sin(c * atan(bx - e * (bx - atan(bx))))
    q = o + 11
    c = p[q]
    d = mu * (p[q + 1] * ff + p[q + 2] * f)
    cd = c * d
{LATERAL}    return sx / s * fx0, sy / s * fy0
'''
"""The combined-slip ``tyre`` helper of the built-in Magic Formula sets (thesis eqs
4.25-4.28); each set writes its own lateral part (:meth:`MagicFormula.kernel_source`)."""

NUMBA_JACOBIAN = '''
@njit(cache=True)
def outputs_batch(y, u, p):
    """outputs() at every row of y and u."""
    first = outputs(y[0], u[0], p)
    out = np.empty((y.shape[0], first.size))
    for k in range(y.shape[0]):
        out[k] = outputs(y[k], u[k], p)
    return out


@njit(cache=True)
def jacobian(y, u, p):
    """Forward-difference Jacobian d rhs / d y in one compiled call."""
    return jacobian_columns(y, u, p, np.arange(y.size))


@njit(cache=True)
def jacobian_columns(y, u, p, columns):
    """The same, for the listed columns only (the others zero)."""
    n = y.size
    f0 = rhs(y, u, p)
    jac = np.zeros((n, n))
    yy = y.copy()
    for j in columns:
        h = 1.4901161193847656e-08 * max(abs(y[j]), 1e-3 if j < 24 else 1.0)
        yy[j] = y[j] + h
        fj = rhs(yy, u, p)
        yy[j] = y[j]
        for i in range(n):
            jac[i, j] = (fj[i] - f0[i]) / h
    return jac
'''
