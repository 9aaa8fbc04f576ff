"""The numba source of the compiled integrator (:mod:`hydronet.timedomain.integrator` says
what it does and wraps it): Dormand-Prince 5(4) with its dense output, ROS34PW2 with a
stiff-columns-only Jacobian, the input table's interpolation and the stop conditions;
``integrate`` and ``sample_outputs`` release the GIL, so a batch runs them on threads, one
design each (:mod:`hydronet.timedomain.batch`). It is text, appended to each topology's generated kernel module, whose
``rhs``, ``rhs_into`` and numba imports it uses.

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

SOURCE = '''

G_ = 4.3586652150845900e-01
A21 = 8.7173304301691801e-01
A31 = 8.4457060015369423e-01
A32 = -1.1299064236484185e-01
C21 = -8.7173304301691801e-01
C31 = -9.0338057013044082e-01
C32 = 5.4180672388095326e-02
C41 = 2.4212380706095346e-01
C42 = -1.2232505839045147e+00
C43 = 5.4526025533510214e-01
B1 = 2.4212380706095346e-01
B2 = -1.2232505839045147e+00
B3 = 1.5452602553351020e+00
B4 = 4.3586652150845900e-01
E1 = B1 - 3.7810903145819369e-01
E2 = B2 + 9.6042292212423178e-02
E3 = B3 - 0.5
E4 = B4 - 2.1793326075422950e-01


@njit(cache=True)
def inputs_at(t, tu, table, k, u):
    """Linear interpolation of the input table at t into u; returns the row index used."""
    n = tu.size
    while k < n - 2 and tu[k + 1] <= t:
        k += 1
    while k > 0 and tu[k] > t:
        k -= 1
    span = tu[k + 1] - tu[k]
    w = (t - tu[k]) / span if span > 0 else 0.0
    if w < 0.0:
        w = 0.0
    elif w > 1.0:
        w = 1.0
    for j in range(u.size):   # exact at both ends of the span (a padded table agrees)
        u[j] = (1.0 - w) * table[k, j] + w * table[k + 1, j]
    for j in range(4):        # road rates: the slope of the heights' span (none on a jump)
        u[13 + j] = (table[k + 1, 9 + j] - table[k, 9 + j]) / span if span > 1e-7 else 0.0
    return k


@njit(cache=True)
def stiff_columns(y, u, p, f0, cols, js):
    """Forward-difference columns cols of the Jacobian into js (n x m)."""
    yy = y.copy()
    for c in range(cols.size):
        j = cols[c]
        h = 1.4901161193847656e-08 * max(abs(y[j]), 1e-3 if j < 24 else 1.0)
        yy[j] = y[j] + h
        fj = rhs(yy, u, p)
        yy[j] = y[j]
        for i in range(y.size):
            js[i, c] = (fj[i] - f0[i]) / h


@njit(cache=True)
def find_stiff(y, u, p, f0, fast):
    """The states whose own rate exceeds fast (1/s)."""
    n = y.size
    yy = y.copy()
    keep = np.zeros(n, np.bool_)
    for j in range(n):
        h = 1.4901161193847656e-08 * max(abs(y[j]), 1e-3 if j < 24 else 1.0)
        yy[j] = y[j] + h
        fj = rhs(yy, u, p)
        yy[j] = y[j]
        keep[j] = abs((fj[j] - f0[j]) / h) > fast
    return np.flatnonzero(keep)


@njit(cache=True)
def invert(a, out, work):
    """out = inverse of the small square matrix a, by Gauss-Jordan with partial pivoting
    (work: an m x 2m scratch array); False when singular."""
    m = a.shape[0]
    for i in range(m):
        for j in range(m):
            work[i, j] = a[i, j]
            work[i, m + j] = 1.0 if i == j else 0.0
    for c in range(m):
        piv = c
        for i in range(c + 1, m):
            if abs(work[i, c]) > abs(work[piv, c]):
                piv = i
        if work[piv, c] == 0.0:
            return False
        if piv != c:
            for j in range(2 * m):
                tmp = work[c, j]
                work[c, j] = work[piv, j]
                work[piv, j] = tmp
        d = 1.0 / work[c, c]
        for j in range(2 * m):
            work[c, j] *= d
        for i in range(m):
            if i != c and work[i, c] != 0.0:
                g = work[i, c]
                for j in range(2 * m):
                    work[i, j] -= g * work[c, j]
    for i in range(m):
        for j in range(m):
            out[i, j] = work[i, m + j]
    return True


@njit(cache=True)
def w_solve(r, cols, js, minv, hg, out):
    """out = (I - hg J_S) ^-1 r with J_S the stiff columns: the stiff part by minv."""
    m = cols.size
    xs = np.zeros(m)
    for a in range(m):
        acc = 0.0
        for b in range(m):
            acc += minv[a, b] * r[cols[b]]
        xs[a] = acc
    for i in range(r.size):
        acc = r[i]
        for a in range(m):
            acc += hg * js[i, a] * xs[a]
        out[i] = acc


@njit(cache=True)
def j_times(v, cols, js, out):
    """out = J_S v (the stiff columns times v's stiff entries)."""
    for i in range(out.size):
        acc = 0.0
        for a in range(cols.size):
            acc += js[i, a] * v[cols[a]]
        out[i] = acc


@njit(cache=True)
def margins_stop(y, kinds, index, value, prev):
    """Whether a stop condition holds at y (prev: the margins at the previous sample,
    updated): kind 0 speed below value (a crossing only), 1 value - |y[i]|, 2 y[i] - value,
    3 value - y[i]."""
    stop = False
    for c in range(kinds.size):
        k = kinds[c]
        if k == 0:
            m = np.hypot(y[3], y[4]) - value[c]
            if m < 0.0 and prev[c] >= 0.0:
                stop = True
        elif k == 1:
            m = value[c] - abs(y[index[c]])
            if m < 0.0:
                stop = True
        elif k == 2:
            m = y[index[c]] - value[c]
            if m < 0.0:
                stop = True
        else:
            m = value[c] - y[index[c]]
            if m < 0.0:
                stop = True
        prev[c] = m
    return stop


@njit(cache=True)
def next_step(t, h, t_end, tb, kb):
    """The next step from t of at most h, ending on the next input kink (tb[kb], moved on
    past t) or at t_end; steps are not bounded by the output interval (the samples are the
    dense output's). Returns (step, kb, on_kink, t_left, h_free): t_left the time at which
    the step's end sees the inputs (their left limit at a kink: a jump belongs to the next
    step), h_free the step before it was shortened to a kink."""
    while tb[kb] <= t + 1e-12 * max(1.0, abs(t)):
        kb += 1
    h_free = h
    on_kink = False
    if t + h >= tb[kb]:
        h = tb[kb] - t
        on_kink = True
    if h > t_end - t:
        h = t_end - t
        on_kink = False
    t_left = t + h - 2e-9 if on_kink else t + h
    return h, kb, on_kink, t_left, h_free


@njit(cache=True)
def sample_status(ys, row, kinds, index, value, prev):
    """0, or why the run ends at output row: 4 a non-finite state, 1 a stop condition."""
    for i in range(ys.shape[1]):
        if not np.isfinite(ys[row, i]):
            return 4
    if margins_stop(ys[row], kinds, index, value, prev):
        return 1
    return 0


@njit(cache=True)
def rosw(y0, t0, rows, prev, p, tu, table, tb, tout, rtol, atol, kinds, index, value,
         max_steps, fast, ys, work, back, y_back, h0):
    """ROS34PW2 from (t0, y0), rows of ys already filled and prev the stop margins there;
    adds its effort to work. With back, it hands the run back (status 5, the state in
    y_back, the time in work[4]) once its steps have stayed well inside the explicit
    method's stability bound (h times the stiff block's Gershgorin bound below 1 for 15
    steps, after at least 50). h0: the first step to try. Returns (rows, status, the next
    step's size)."""
    n = y0.size
    u = np.empty(table.shape[1])
    y = y0.copy()
    t = t0
    t_end = tout[tout.size - 1]
    kb = 0
    ku = inputs_at(t, tu, table, 0, u)
    f0 = rhs(y, u, p)
    calls = 1
    cols = find_stiff(y, u, p, f0, fast)
    calls += n
    m = cols.size
    js = np.zeros((n, m))
    jss = np.zeros((m, m))
    rho = refresh(y, u, p, f0, cols, js, jss)
    calls += m
    h = min(h0, t_end - t) if t_end > t else 0.0
    steps, rejected, refreshes, since, calm = 0, 0, 0, 0, 0
    if work[0] + work[2] >= max_steps:
        work[1] += calls
        work[4] = t
        return rows, 3, h
    max_steps -= int(work[0] + work[2])
    mm = np.empty((m, m))
    minv = np.empty((m, m))
    scratch = np.empty((m, 2 * m))
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    r = np.empty(n)
    jv = np.empty(n)
    yi = np.empty(n)
    f = np.empty(n)
    f1 = np.empty(n)
    status = 0
    while t < t_end and rows < tout.size:
        if steps + rejected >= max_steps:
            status = 3
            break
        h, kb, on_kink, t_left, h_free = next_step(t, h, t_end, tb, kb)
        if h < 1e-12 * max(1.0, abs(t)):
            status = 2
            break
        hg = h * G_
        if mm.shape[0] != m:
            mm = np.empty((m, m))
            minv = np.empty((m, m))
            scratch = np.empty((m, 2 * m))
        for a in range(m):
            for b in range(m):
                mm[a, b] = (1.0 if a == b else 0.0) - hg * jss[a, b]
        if not invert(mm, minv, scratch):
            h *= 0.5
            rejected += 1
            continue
        # stage 1
        for i in range(n):
            r[i] = h * f0[i]
        w_solve(r, cols, js, minv, hg, k1)
        # stage 2
        for i in range(n):
            yi[i] = y[i] + A21 * k1[i]
        ku = inputs_at(t + A21 * h, tu, table, ku, u)
        rhs_into(yi, u, p, f)
        for i in range(n):
            yi[i] = C21 * k1[i]
        j_times(yi, cols, js, jv)
        for i in range(n):
            r[i] = h * (f[i] + jv[i])
        w_solve(r, cols, js, minv, hg, k2)
        # stage 3
        for i in range(n):
            yi[i] = y[i] + A31 * k1[i] + A32 * k2[i]
        ku = inputs_at(t + (A31 + A32) * h, tu, table, ku, u)
        rhs_into(yi, u, p, f)
        for i in range(n):
            yi[i] = C31 * k1[i] + C32 * k2[i]
        j_times(yi, cols, js, jv)
        for i in range(n):
            r[i] = h * (f[i] + jv[i])
        w_solve(r, cols, js, minv, hg, k3)
        # stage 4 (at t + h, from y + k3)
        for i in range(n):
            yi[i] = y[i] + k3[i]
        ku = inputs_at(t_left, tu, table, ku, u)
        rhs_into(yi, u, p, f)
        for i in range(n):
            yi[i] = C41 * k1[i] + C42 * k2[i] + C43 * k3[i]
        j_times(yi, cols, js, jv)
        for i in range(n):
            r[i] = h * (f[i] + jv[i])
        w_solve(r, cols, js, minv, hg, k4)
        calls += 3
        err = 0.0
        finite = True
        for i in range(n):
            yn = y[i] + B1 * k1[i] + B2 * k2[i] + B3 * k3[i] + B4 * k4[i]
            yi[i] = yn
            e = E1 * k1[i] + E2 * k2[i] + E3 * k3[i] + E4 * k4[i]
            sc = atol[i] + rtol * max(abs(y[i]), abs(yn))
            err = max(err, abs(e) / sc)
            if not np.isfinite(yn):
                finite = False
        err = err if finite else 1e300
        if err <= 1.0:
            t_new = t + h
            ku = inputs_at(t_left, tu, table, ku, u)
            rhs_into(yi, u, p, f1)
            calls += 1
            stop = False
            while rows < tout.size and tout[rows] <= t_new + 1e-12 * max(1.0, t_new):
                th = (tout[rows] - t) / h
                for i in range(n):
                    d = yi[i] - y[i]
                    ys[rows, i] = ((1 - th) * y[i] + th * yi[i] + th * (th - 1) * (
                        (1 - 2 * th) * d + (th - 1) * h * f0[i] + th * h * f1[i]))
                status = sample_status(ys, rows, kinds, index, value, prev)
                rows += 1
                if status != 0:
                    stop = True
                    break
            t = t_new
            for i in range(n):
                y[i] = yi[i]
                f0[i] = f1[i]
            if on_kink:   # the rates from the kink's right
                ku = inputs_at(t, tu, table, ku, u)
                rhs_into(y, u, p, f0)
                calls += 1
            steps += 1
            since += 1
            if stop:
                break
            if steps % 200 == 0:
                cols = find_stiff(y, u, p, f0, fast)
                calls += n
                m = cols.size
                js = np.zeros((n, m))
                jss = np.zeros((m, m))
                since = 10
            if since >= 10:
                rho = refresh(y, u, p, f0, cols, js, jss)
                calls += m
                refreshes += 1
                since = 0
            calm = calm + 1 if h * rho < 1.0 else 0
            grow = 0.9 * err ** (-1.0 / 3.0) if err > 0 else 4.0
            # after a step ended on a kink, the size before it (when the step was accurate)
            h = max(h * min(4.0, max(0.2, grow)), h_free if grow >= 1.0 else 0.0)
            if back and steps >= 50 and calm >= 15:
                status = 5   # back to the explicit method, with the next step's size
                break
        else:
            rejected += 1
            h *= max(0.1, 0.9 * err ** (-1.0 / 3.0)) if err < 1e300 else 0.25
            if since > 0:
                ku = inputs_at(t, tu, table, ku, u)
                rho = refresh(y, u, p, f0, cols, js, jss)
                calls += m
                refreshes += 1
                since = 0
    work[0] += steps
    work[1] += calls
    work[2] += rejected
    work[3] += refreshes
    work[4] = t
    for i in range(n):
        y_back[i] = y[i]
    return rows, status, h


@njit(cache=True)
def refresh(y, u, p, f0, cols, js, jss):
    """The stiff columns js at (y, u) (f0 the rates there), their stiff rows jss, and the
    Gershgorin bound of jss (1/s), which is returned."""
    stiff_columns(y, u, p, f0, cols, js)
    for a in range(cols.size):
        for b in range(cols.size):
            jss[a, b] = js[cols[a], b]
    return gershgorin(jss)


@njit(cache=True)
def gershgorin(a):
    """The largest absolute row sum of a (a bound on its spectral radius)."""
    bound = 0.0
    for i in range(a.shape[0]):
        acc = 0.0
        for j in range(a.shape[1]):
            acc += abs(a[i, j])
        bound = max(bound, acc)
    return bound


DP_C = (0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0)
D21 = 0.2
D31, D32 = 3.0 / 40.0, 9.0 / 40.0
D41, D42, D43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
D51, D52, D53, D54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
D61, D62, D63, D64, D65 = (9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0,
                           -5103.0 / 18656.0)
D71, D73, D74, D75, D76 = (35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0,
                           11.0 / 84.0)
F1, F3, F4, F5, F6, F7 = (71.0 / 57600.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
                          22.0 / 525.0, -1.0 / 40.0)
Q1, Q3, Q4, Q5, Q6, Q7 = (-12715105075.0 / 11282082432.0, 87487479700.0 / 32700410799.0,
                          -10690763975.0 / 1880347072.0, 701980252875.0 / 199316789632.0,
                          -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0)


@njit(cache=True, nogil=True)
def integrate(y0, p, tu, table, tb, tout, rtol, atol, kinds, index, value, max_steps, fast,
              method, ys, work):
    """One run: Dormand-Prince 5(4) with its dense output while the problem is not stiff;
    when Hairer's stiffness test (h times the local Lipschitz estimate beyond 3.25) holds for
    15 accepted steps (reset by six calm ones in a row), ROS34PW2 (rosw) until it hands the
    run back. States at tout into ys; work gets steps, rhs calls, rejected steps, Jacobian
    refreshes, the time reached, the time the stiff method first took over (-1 if never)
    and how often it did (work: zeros on entry; the loop adds to it). Returns (rows,
    status): 0 ok, 1 stopped at an event, 2 step underflow, 3 too many steps, 4 a non-finite
    state."""
    n = y0.size
    u = np.empty(table.shape[1])
    y = y0.copy()
    t = tout[0]
    t_end = tout[tout.size - 1]
    ys[0] = y
    rows = 1
    kb = 0
    prev = np.zeros(kinds.size)
    margins_stop(y, kinds, index, value, prev)
    work[5] = -1.0
    if method == 1:   # the stiff method throughout
        work[5] = t
        work[6] = 1
        r, s, h = rosw(y, t, rows, prev, p, tu, table, tb, tout, rtol, atol, kinds, index,
                       value, max_steps, fast, ys, work, False, y, 1e-3)
        return r, s
    ku = inputs_at(t, tu, table, 0, u)
    k1 = rhs(y, u, p)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    k5 = np.empty(n)
    k6 = np.empty(n)
    k7 = np.empty(n)
    calls = 1
    h = min(1e-3, t_end - t) if t_end > t else 0.0
    steps, rejected, stiff, calm = 0, 0, 0, 0
    yi = np.empty(n)
    y1 = np.empty(n)
    status = 0
    while t < t_end and rows < tout.size:
        if steps + rejected + work[0] + work[2] >= max_steps:
            status = 3
            break
        h, kb, on_kink, t_left, h_free = next_step(t, h, t_end, tb, kb)
        if h < 1e-12 * max(1.0, abs(t)):
            status = 2
            break
        for i in range(n):
            yi[i] = y[i] + h * D21 * k1[i]
        ku = inputs_at(t + DP_C[1] * h, tu, table, ku, u)
        rhs_into(yi, u, p, k2)
        for i in range(n):
            yi[i] = y[i] + h * (D31 * k1[i] + D32 * k2[i])
        ku = inputs_at(t + DP_C[2] * h, tu, table, ku, u)
        rhs_into(yi, u, p, k3)
        for i in range(n):
            yi[i] = y[i] + h * (D41 * k1[i] + D42 * k2[i] + D43 * k3[i])
        ku = inputs_at(t + DP_C[3] * h, tu, table, ku, u)
        rhs_into(yi, u, p, k4)
        for i in range(n):
            yi[i] = y[i] + h * (D51 * k1[i] + D52 * k2[i] + D53 * k3[i] + D54 * k4[i])
        ku = inputs_at(t + DP_C[4] * h, tu, table, ku, u)
        rhs_into(yi, u, p, k5)
        for i in range(n):
            yi[i] = y[i] + h * (D61 * k1[i] + D62 * k2[i] + D63 * k3[i] + D64 * k4[i]
                                + D65 * k5[i])
        ku = inputs_at(t_left, tu, table, ku, u)
        rhs_into(yi, u, p, k6)
        for i in range(n):
            y1[i] = y[i] + h * (D71 * k1[i] + D73 * k3[i] + D74 * k4[i] + D75 * k5[i]
                                + D76 * k6[i])
        rhs_into(y1, u, p, k7)
        calls += 6
        err = 0.0
        finite = True
        for i in range(n):
            e = h * (F1 * k1[i] + F3 * k3[i] + F4 * k4[i] + F5 * k5[i] + F6 * k6[i]
                     + F7 * k7[i])
            sc = atol[i] + rtol * max(abs(y[i]), abs(y1[i]))
            err = max(err, abs(e) / sc)
            if not (np.isfinite(y1[i]) and np.isfinite(k7[i])):
                finite = False
        err = err if finite else 1e300
        if err <= 1.0:
            # stiffness test on the last two stages (both at t + h)
            num, den = 0.0, 0.0
            for i in range(n):
                num += (k7[i] - k6[i]) ** 2
                den += (y1[i] - yi[i]) ** 2
            if den > 0.0 and h * sqrt(num / den) > 3.25:
                stiff += 1
                calm = 0
            else:
                calm += 1
                if calm >= 6:   # Hairer's DOPRI5: six steps in a row below, not one, reset
                    stiff = 0
            t_new = t + h
            stop = False
            while rows < tout.size and tout[rows] <= t_new + 1e-12 * max(1.0, t_new):
                th = (tout[rows] - t) / h
                th1 = 1.0 - th
                for i in range(n):
                    dy = y1[i] - y[i]
                    bs = h * k1[i] - dy
                    r4 = dy - h * k7[i] - bs
                    r5 = h * (Q1 * k1[i] + Q3 * k3[i] + Q4 * k4[i] + Q5 * k5[i]
                              + Q6 * k6[i] + Q7 * k7[i])
                    ys[rows, i] = y[i] + th * (dy + th1 * (bs + th * (r4 + th1 * r5)))
                status = sample_status(ys, rows, kinds, index, value, prev)
                rows += 1
                if status != 0:
                    stop = True
                    break
            t = t_new
            for i in range(n):
                y[i] = y1[i]
            k1, k7 = k7, k1   # the last stage is the next step's first (FSAL)
            if on_kink:   # the rates from the kink's right
                ku = inputs_at(t, tu, table, ku, u)
                rhs_into(y, u, p, k1)
                calls += 1
            steps += 1
            if stop:
                break
            grow = 0.9 * err ** (-0.2) if err > 0 else 5.0
            # after a step ended on a kink, the size before it (when the step was accurate)
            h = max(h * min(5.0, max(0.2, grow)), h_free if grow >= 1.0 else 0.0)
            if stiff >= 15:
                calls += n
                if find_stiff(y, u, p, k1, fast).size == 0:
                    stiff = -200   # stiff by the test but no stiff column: stay explicit a while
            if stiff >= 15:   # the stiff method, until it hands the run back
                work[0] += steps
                work[1] += calls
                work[2] += rejected
                steps, calls, rejected = 0, 0, 0
                if work[5] < 0:
                    work[5] = t
                work[6] += 1
                rows, status, h = rosw(y, t, rows, prev, p, tu, table, tb, tout, rtol, atol,
                                       kinds, index, value, max_steps, fast, ys, work, True,
                                       y1, 1e-3)
                if status != 5:
                    return rows, status
                status, stiff, calm = 0, 0, 0
                t = work[4]
                for i in range(n):
                    y[i] = y1[i]
                ku = inputs_at(t, tu, table, ku, u)
                rhs_into(y, u, p, k1)
                calls += 1
        else:
            rejected += 1
            h *= max(0.1, 0.9 * err ** (-0.2)) if err < 1e300 else 0.25
    work[0] += steps
    work[1] += calls
    work[2] += rejected
    work[4] = t
    return rows, status


@njit(cache=True, nogil=True)
def sample_outputs(ys, rows, p, tu, table, tout, us, outs):
    """The inputs (into us) and outputs() (into outs) at the first rows samples of a run."""
    k = 0
    for r in range(rows):
        k = inputs_at(tout[r], tu, table, k, us[r])
        outputs_into(ys[r], us[r], p, outs[r])
'''
"""The numba source of the compiled integrator, appended to a topology's kernel module (it
calls that module's ``rhs``)."""
