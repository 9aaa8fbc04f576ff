/* hydronet FMU core: one model instance, its variables by value reference, and the
 * internal integrator of the co-simulation interfaces.
 *
 * The generated model.c (included first) defines the sizes HN_NP, HN_NK, HN_NX, HN_NU,
 * HN_NY, the start values and the functions hn_constants, hn_start, hn_rates and hn_fault.
 * Every real variable lives in inst->v at its value reference:
 *   [0, HN_NP)             parameters (fixed: set before initialisation)
 *   [HN_U0, +HN_NU)        inputs: strut displacements FL..RR (m), velocities FL..RR (m/s)
 *   [HN_X0, +HN_NX)        continuous states (net pressures Pa, pipe flows m^3/s, modes'
 *                          flows m^3/s and series pressures Pa)
 *   [HN_D0, +HN_NX)        their derivatives
 *   [HN_Y0, +HN_NY)        the other outputs
 *   [HN_S0, +3)            the co-simulation solver's relative tolerance, largest step (s, 0: none) and
 *                          input extrapolation (1 on, 0 off)
 *   HN_S0 + 3              time (s), FMI 3's independent variable (read only)
 * This file is hydronet's own; the FMI types it declares follow the FMI 2.0 and 3.0
 * standards' headers (2-Clause BSD, Modelica Association) in name, layout and meaning.
 */
#ifndef HN_CORE_H
#define HN_CORE_H

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define HN_U0 (HN_NP)
#define HN_X0 (HN_U0 + HN_NU)
#define HN_D0 (HN_X0 + HN_NX)
#define HN_Y0 (HN_D0 + HN_NX)
#define HN_S0 (HN_Y0 + HN_NY)
#define HN_TIME (HN_S0 + 3)
#define HN_NV (HN_S0 + 4)
#define HN_NXA (HN_NX > 0 ? HN_NX : 1)

#if defined(_WIN32)
#define HN_EXPORT __declspec(dllexport)
#else
#define HN_EXPORT __attribute__((visibility("default")))
#endif

enum { HN_INSTANTIATED, HN_INITIALISING, HN_RUNNING, HN_TERMINATED, HN_FAILED };

typedef void (*hn_log_fn)(void *env, const char *instance, int status, const char *category,
                          const char *message);

typedef struct {
    double v[HN_NV];
    double K[HN_NK > 0 ? HN_NK : 1];
    double du[HN_NU];        /* input rates over a communication step */
    double u_prev[HN_NU];    /* the inputs at the previous communication point */
    double t_prev;
    int have_prev, du_set[HN_NU];   /* du_set: the master gave that input's rate */
    double jac[HN_NXA * HN_NXA];   /* the integrator's Jacobian (kept for a few steps) */
    int jac_age;
    double lu[HN_NXA * HN_NXA], lu_h;   /* I - h gamma J factored, for the step h */
    int piv[HN_NXA], lu_age;
    double time;
    double h;                /* the integrator's next step (s) */
    long steps, rejected;
    int phase, dirty, cs, logging;
    char name[256];
    char message[512];
    void *env;
    hn_log_fn log;
} hn_instance;

static void hn_say(hn_instance *m, int status, const char *category, const char *format, ...) {
    va_list args;
    va_start(args, format);
    vsnprintf(m->message, sizeof m->message, format, args);
    va_end(args);
    if (m->log && (m->logging || status >= 3)) m->log(m->env, m->name, status, category, m->message);
}

static void hn_reset(hn_instance *m) {
    int i;
    memset(m->v, 0, sizeof m->v);
    for (i = 0; i < HN_NP; i++) m->v[i] = hn_start_parameters[i];
    m->v[HN_S0] = 1e-6;
    m->v[HN_S0 + 1] = 0.0;
    m->jac_age = -1;
    m->lu_age = -2;
    m->v[HN_S0 + 2] = 1.0;
    memset(m->du, 0, sizeof m->du);
    m->have_prev = 0;
    memset(m->du_set, 0, sizeof m->du_set);
    m->time = 0.0;
    m->h = 1e-4;
    m->steps = m->rejected = 0;
    m->phase = HN_INSTANTIATED;
    m->dirty = 1;
}

/* the model at the instance's time, states and inputs: derivatives and outputs */
static void hn_update(hn_instance *m) {
    if (!m->dirty) return;
    hn_rates(m->v, m->K, m->v + HN_X0, m->v + HN_U0, m->v + HN_D0, m->v + HN_Y0);
    m->dirty = 0;
}

static void hn_initialise(hn_instance *m) {
    hn_constants(m->v, m->K);
    hn_start(m->v, m->K, m->v + HN_X0);
    m->dirty = 1;
    hn_update(m);
}

/* value references a caller may set in the current phase (states go through
 * SetContinuousStates, never SetReal) */
static int hn_settable(hn_instance *m, unsigned int vr) {
    if (vr < HN_NP) return m->phase <= HN_INITIALISING;
    if (vr >= HN_U0 && vr < HN_U0 + HN_NU) return m->phase <= HN_RUNNING;
    if (vr >= HN_S0 && vr < HN_S0 + 3) return m->cs && m->phase <= HN_INITIALISING;
    return 0;
}

/* the range of a settable variable: the loader's physical range for a parameter */
static const char *hn_out_of_range(unsigned int vr, double x) {
    static const double solver_lo[3] = {1e-14, 0.0, 0.0}, solver_hi[3] = {0.1, 1e6, 1.0};
    if (vr < HN_NP) {
        if (x < hn_param_lo[vr] || (hn_param_open[vr] && x == hn_param_lo[vr]) || x > hn_param_hi[vr])
            return hn_param_range[vr];
        return NULL;
    }
    if (vr >= HN_S0 && vr < HN_S0 + 3) {
        int k = (int)(vr - HN_S0);
        if (x < solver_lo[k] || x > solver_hi[k] || (k == 2 && x != 0.0 && x != 1.0))
            return k == 0 ? "[1e-14, 0.1]" : k == 1 ? "[0, 1e6] s (0: no limit)" : "0 or 1";
    }
    return NULL;
}

static const char *hn_name(unsigned int vr) {
    if (vr < HN_NP) return hn_param_names[vr];
    if (vr >= HN_S0 && vr < HN_S0 + 3)
        return vr == HN_S0 ? "solver.relative_tolerance" : vr == HN_S0 + 1 ? "solver.max_step"
                                                                           : "solver.input_extrapolation";
    return "an input";
}

static int hn_set(hn_instance *m, const unsigned int *vr, size_t n, const double *value) {
    size_t i;
    for (i = 0; i < n; i++) {
        const char *range;
        if (vr[i] >= HN_NV || !hn_settable(m, vr[i])) {
            hn_say(m, 3, "logStatusError", "variable %u cannot be set now (parameters before "
                   "initialisation ends, inputs while running, states by SetContinuousStates)", vr[i]);
            return 3;
        }
        if (!isfinite(value[i])) {
            hn_say(m, 3, "logStatusError", "%s (variable %u): %g is not a finite number", hn_name(vr[i]), vr[i], value[i]);
            return 3;
        }
        range = hn_out_of_range(vr[i], value[i]);
        if (range) {
            hn_say(m, 3, "logStatusError", "%s: %g is outside its range %s", hn_name(vr[i]), value[i], range);
            return 3;
        }
    }
    for (i = 0; i < n; i++) m->v[vr[i]] = value[i];
    if (m->phase == HN_INITIALISING) {
        hn_constants(m->v, m->K);
        hn_start(m->v, m->K, m->v + HN_X0);
    }
    m->dirty = 1;
    return 0;
}

/* a call made in a phase that does not allow it: refused, naming the call */
static int hn_phase(hn_instance *m, int lo, int hi, const char *call) {
    if (m->phase >= lo && m->phase <= hi) return 0;
    hn_say(m, 3, "logStatusError", "%s is not allowed %s", call,
           m->phase == HN_INSTANTIATED ? "before initialisation" :
           m->phase == HN_INITIALISING ? "during initialisation" :
           m->phase == HN_FAILED ? "after a fault (reset the instance)" :
           m->phase == HN_TERMINATED ? "after terminate" : "now");
    return 1;
}

static int hn_get(hn_instance *m, const unsigned int *vr, size_t n, double *value) {
    size_t i;
    if (m->phase >= HN_INITIALISING) hn_update(m);
    for (i = 0; i < n; i++) {
        if (vr[i] >= HN_NV) {
            hn_say(m, 3, "logStatusError", "no variable has value reference %u", vr[i]);
            return 3;
        }
        value[i] = vr[i] == HN_TIME ? m->time : m->v[vr[i]];
    }
    return 0;
}

/* ---- model exchange: the states, their derivatives and nominals, the accepted-step check
 * (both interfaces call these; each returns 0 done, 3 refused with a log line) */
static int hn_state_count(hn_instance *m, size_t nx) {
    if (nx == HN_NX) return 0;
    hn_say(m, 3, "logStatusError", "this FMU has %d states, not %d", HN_NX, (int)nx);
    return 3;
}

static int hn_set_states(hn_instance *m, const double *x, size_t nx, const char *call) {
    size_t i;
    if (hn_phase(m, HN_RUNNING, HN_RUNNING, call) || hn_state_count(m, nx)) return 3;
    for (i = 0; i < nx; i++) m->v[HN_X0 + i] = x[i];
    m->dirty = 1;
    return 0;
}

static int hn_get_states(hn_instance *m, double *x, size_t nx) {
    size_t i;
    if (hn_state_count(m, nx)) return 3;
    for (i = 0; i < nx; i++) x[i] = m->v[HN_X0 + i];
    return 0;
}

static int hn_get_derivatives(hn_instance *m, double *dx, size_t nx, const char *call) {
    size_t i;
    if (hn_phase(m, HN_INITIALISING, HN_RUNNING, call) || hn_state_count(m, nx)) return 3;
    hn_update(m);
    for (i = 0; i < nx; i++) dx[i] = m->v[HN_D0 + i];
    return 0;
}

static int hn_get_nominals(hn_instance *m, double *nominal, size_t nx) {
    double scale[HN_NXA];
    size_t i;
    if (hn_state_count(m, nx)) return 3;
    hn_nominal(m->v, scale);
    for (i = 0; i < nx; i++) nominal[i] = scale[i];
    return 0;
}

/* an accepted model-exchange step: 1 (logged, naming the net and time) when it is a fault */
static int hn_step_fault(hn_instance *m) {
    char where[600];
    if (!hn_fault(m->v, m->K, m->v + HN_X0, m->message, sizeof m->message)) return 0;
    snprintf(where, sizeof where, "%s at t = %.6g s", m->message, m->time);
    hn_say(m, 3, "logStatusError", "%s", where);
    return 1;
}

/* ---- the co-simulation integrator: ROS34PW2 (Rang and Angermann 2005), an L-stable
 * Rosenbrock-W method of order 3 with an embedded order-2 solution for the step size; being
 * a W-method it keeps its order with an approximate Jacobian, so the Jacobian (forward
 * differences: the states are few) is refreshed every HN_JAC_AGE steps and after a rejected
 * step. Inputs change
 * linearly over a communication step at the rates du: those the master gave (FMI 2), else
 * the slope from the previous communication point (input extrapolation, on unless
 * solver.input_extrapolation is 0), else zero (held). */

#define HN_JAC_AGE 10
#define G_ 4.3586652150845900e-01
#define A21 8.7173304301691801e-01
#define A31 8.4457060015369423e-01
#define A32 -1.1299064236484185e-01
#define C21 -8.7173304301691801e-01
#define C31 -9.0338057013044082e-01
#define C32 5.4180672388095326e-02
#define C41 2.4212380706095346e-01
#define C42 -1.2232505839045147e+00
#define C43 5.4526025533510214e-01
#define B1 2.4212380706095346e-01
#define B2 -1.2232505839045147e+00
#define B3 1.5452602553351020e+00
#define B4 4.3586652150845900e-01
#define E1 (B1 - 3.7810903145819369e-01)
#define E2 (B2 + 9.6042292212423178e-02)
#define E3 (B3 - 0.5)
#define E4 (B4 - 2.1793326075422950e-01)

static void hn_f(hn_instance *m, const double *x, const double *u0, double s, double *dx) {
    double u[HN_NU];
    int i;
    for (i = 0; i < HN_NU; i++) u[i] = u0[i] + m->du[i] * s;
    hn_rates(m->v, m->K, x, u, dx, NULL);   /* the rates only, no outputs */
}

/* LU with partial pivoting in place; 0 when singular */
static int hn_lu(double *a, int *piv, int n) {
    int i, j, k, p;
    for (k = 0; k < n; k++) {
        double big = 0.0;
        p = k;
        for (i = k; i < n; i++) if (fabs(a[i * n + k]) > big) { big = fabs(a[i * n + k]); p = i; }
        if (big == 0.0 || !isfinite(big)) return 0;
        piv[k] = p;
        if (p != k) for (j = 0; j < n; j++) { double t = a[k * n + j]; a[k * n + j] = a[p * n + j]; a[p * n + j] = t; }
        for (i = k + 1; i < n; i++) {
            double f = a[i * n + k] /= a[k * n + k];
            for (j = k + 1; j < n; j++) a[i * n + j] -= f * a[k * n + j];
        }
    }
    return 1;
}

static void hn_lu_solve(const double *a, const int *piv, int n, double *b) {
    int i, j;
    for (i = 0; i < n; i++) { double t = b[piv[i]]; b[piv[i]] = b[i]; b[i] = t;
        for (j = 0; j < i; j++) b[i] -= a[i * n + j] * b[j]; }
    for (i = n - 1; i >= 0; i--) { for (j = i + 1; j < n; j++) b[i] -= a[i * n + j] * b[j]; b[i] /= a[i * n + i]; }
}

/* integrate the states from the instance's time over h; 0 done, 1 a fault (message set) */
static int hn_advance(hn_instance *m, double h_total) {
    enum { N = HN_NXA };
    double *x = m->v + HN_X0;
    double u0[HN_NU], *jac = m->jac, *w = m->lu, f0[N], f[N], k1[N], k2[N], k3[N], k4[N];
    double yi[N], r[N], xn[N], scale[N];
    int *piv = m->piv, i, j, n = HN_NX;
    double t0 = m->time, s = 0.0, rtol = m->v[HN_S0], hmax = m->v[HN_S0 + 1];
    int fresh = !m->dirty;   /* the derivatives in v are those at this state and these inputs */
    for (i = 0; i < HN_NU; i++) {   /* the inputs as the master set them (never overwritten) */
        u0[i] = m->v[HN_U0 + i];
        if (!m->du_set[i])
            m->du[i] = m->v[HN_S0 + 2] > 0.5 && m->have_prev && t0 > m->t_prev
                       ? (u0[i] - m->u_prev[i]) / (t0 - m->t_prev) : 0.0;
    }
    memcpy(m->u_prev, u0, sizeof u0);
    m->t_prev = t0;
    m->have_prev = 1;
    memset(m->du_set, 0, sizeof m->du_set);
    if (n == 0) { m->time = t0 + h_total; memset(m->du, 0, sizeof m->du); m->dirty = 1; return 0; }
    hn_nominal(m->v, scale);
    while (h_total - s > 1e-10 * h_total) {
        double h = m->h, err = 0.0, left = h_total - s;
        int finite = 1;
        if (h < 1e-14 * (1.0 + fabs(t0 + s))) {
            hn_say(m, 3, "logStatusError", "the integrator's step fell below %g s at t = %.6g s", h, t0 + s);
            return 1;
        }
        if (hmax > 0 && h > hmax) h = hmax;
        if (h >= left * (1.0 - 1e-6)) h = left;          /* end exactly on the point */
        else if (h > 0.5 * left) h = 0.5 * left;         /* no sliver of a last step */
        if (s == 0.0 && fresh) memcpy(f0, m->v + HN_D0, n * sizeof(double));
        else hn_f(m, x, u0, s, f0);
        if (m->jac_age < 0 || m->jac_age >= HN_JAC_AGE) {
            for (j = 0; j < n; j++) {   /* forward-difference Jacobian, column j */
                double keep = x[j], d = 1.4901161193847656e-08 * fmax(fabs(keep), scale[j]);
                x[j] = keep + d;
                hn_f(m, x, u0, s, f);
                x[j] = keep;
                for (i = 0; i < n; i++) jac[i * n + j] = (f[i] - f0[i]) / d;
            }
            m->jac_age = 0;
        }
        m->jac_age++;
        if (m->lu_age != m->jac_age - 1 || h != m->lu_h) {   /* a new Jacobian or step: factor */
            for (i = 0; i < n * n; i++) w[i] = -h * G_ * jac[i];
            for (i = 0; i < n; i++) w[i * n + i] += 1.0;
            if (!hn_lu(w, piv, n)) { m->h = 0.5 * h; m->rejected++; m->jac_age = -1; m->lu_age = -2; continue; }
            m->lu_h = h;
        }
        m->lu_age = m->jac_age;
#define HN_JV(c) for (i = 0; i < n; i++) { double a_ = 0.0; for (j = 0; j < n; j++) a_ += jac[i * n + j] * (c)[j]; r[i] = h * (f[i] + a_); }
        for (i = 0; i < n; i++) r[i] = h * f0[i];
        hn_lu_solve(w, piv, n, r); memcpy(k1, r, sizeof k1);
        for (i = 0; i < n; i++) yi[i] = x[i] + A21 * k1[i];
        hn_f(m, yi, u0, s + A21 * h, f);
        for (i = 0; i < n; i++) yi[i] = C21 * k1[i];
        HN_JV(yi) hn_lu_solve(w, piv, n, r); memcpy(k2, r, sizeof k2);
        for (i = 0; i < n; i++) yi[i] = x[i] + A31 * k1[i] + A32 * k2[i];
        hn_f(m, yi, u0, s + (A31 + A32) * h, f);
        for (i = 0; i < n; i++) yi[i] = C31 * k1[i] + C32 * k2[i];
        HN_JV(yi) hn_lu_solve(w, piv, n, r); memcpy(k3, r, sizeof k3);
        for (i = 0; i < n; i++) yi[i] = x[i] + k3[i];
        hn_f(m, yi, u0, s + h, f);
        for (i = 0; i < n; i++) yi[i] = C41 * k1[i] + C42 * k2[i] + C43 * k3[i];
        HN_JV(yi) hn_lu_solve(w, piv, n, r); memcpy(k4, r, sizeof k4);
#undef HN_JV
        for (i = 0; i < n; i++) {
            double e = E1 * k1[i] + E2 * k2[i] + E3 * k3[i] + E4 * k4[i];
            xn[i] = x[i] + B1 * k1[i] + B2 * k2[i] + B3 * k3[i] + B4 * k4[i];
            if (!isfinite(xn[i])) finite = 0;
            e = fabs(e) / (rtol * scale[i] + rtol * fmax(fabs(x[i]), fabs(xn[i])));
            if (e > err) err = e;
        }
        if (!finite) err = 1e300;
        if (err <= 1.0) {
            if (hn_fault(m->v, m->K, xn, m->message, sizeof m->message)) {
                char where[600];   /* keep the last accepted state, name the fault's time */
                snprintf(where, sizeof where, "%s at t = %.6g s", m->message, t0 + s + h);
                hn_say(m, 3, "logStatusError", "%s", where);
                m->time = t0 + s;
                m->dirty = 1;
                return 1;
            }
            memcpy(x, xn, n * sizeof(double));
            s += h;
            m->steps++;
        } else {
            m->rejected++;
            m->jac_age = -1;
        }
        m->h = h * fmin(5.0, fmax(0.2, 0.9 / cbrt(err > 1e-10 ? err : 1e-10)));
    }
    m->time = t0 + h_total;
    memset(m->du, 0, sizeof m->du);
    m->dirty = 1;
    return 0;
}

#endif
