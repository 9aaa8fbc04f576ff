"""The symbolic derivation equals the thesis's closed forms (Xu, eqs 3.1-3.4, 3.18-3.19,
3.42-3.43, 5.2-5.4, 6.2-6.4): each test asserts that a difference simplifies to exactly 0.

Where a printed formula is dimensionally wrong, the test asserts the correct physics and its
comment cites the equation; docs/validation.md lists every such discrepancy.
"""
from __future__ import annotations

import pytest
import sympy as sp

from hydronet import derive

Kf, Kr, w, lf, lr, AT, AB, P0, V0, g = sp.symbols("K_f K_r w l_f l_r A_T A_B P_0 V_0 gamma",
                                                  positive=True)
x = sp.Symbol("x", real=True)


def thesis_subs(der, areas=None, volumes=None):
    """Map the derivation's per-component symbols onto the thesis's shared symbols."""
    subs = {}
    for name, sym in der.symbols.items():
        if name == "spring_F.rate":
            subs[sym] = Kf
        elif name == "spring_R.rate":
            subs[sym] = Kr
        elif name in ("w_f", "w_r"):
            subs[sym] = w
        elif name == "l_f":
            subs[sym] = lf
        elif name == "l_r":
            subs[sym] = lr
        elif areas and name.endswith((".A_top", ".A_bottom", ".A")):
            for prefix, (top, bottom) in areas.items():
                if name.startswith(prefix):
                    subs[sym] = top if name.endswith(".A_top") or name.endswith(".A") else bottom
        elif volumes and name.split("_", 1)[0] in ("P", "V", "gamma"):
            kind, vol = name.split("_", 1)
            if vol in volumes:
                subs[sym] = volumes[vol][("P", "V", "gamma").index(kind)]
    return subs


def zero(expr) -> bool:
    return sp.simplify(sp.expand(expr)) == 0


def gas(p, v, gamma, dv):
    """Thesis eq 3.16: pressure after dv entered a volume at (p, v)."""
    return p * v**gamma / (v - dv) ** gamma


# -- SD, eqs 3.1-3.4 ---------------------------------------------------------------------
def test_sd_mode_stiffness_equals_eqs_3_1_to_3_4(load):
    der = derive(load("sd"))
    k = {m: e.xreplace(thesis_subs(der)) for m, e in der.stiffness.items()}
    assert zero(k["bounce"] - 2 * (Kf + Kr))                                 # eq 3.1
    assert zero(k["roll"] - (Kf + Kr) * w**2 / 2)                            # eq 3.2
    assert zero(k["pitch"] - (Kf * lf + Kr * lr) * (lf + lr))                # eq 3.3
    assert zero(k["warp"] - Kf * Kr / (Kf + Kr) * w**2 / 2)                  # eq 3.4


def test_arb_warp_is_series_of_axle_roll_stiffnesses(load):
    """Eq 3.4 with each axle's roll stiffness including its bar (k_af, k_ar)."""
    der = derive(load("arb"))
    kaf, kar = der.symbols["arb_front.rate"], der.symbols["arb_rear.rate"]
    k = {m: e.xreplace(thesis_subs(der)) for m, e in der.stiffness.items()}
    front, rear = Kf * w**2 / 2 + kaf, Kr * w**2 / 2 + kar
    assert zero(k["roll"] - (front + rear))
    assert zero(k["warp"] - front * rear / (front + rear))
    assert zero(k["bounce"] - 2 * (Kf + Kr)) and zero(k["pitch"] - (Kf * lf + Kr * lr) * (lf + lr))


# -- RHIS, eqs 3.15-3.19 -----------------------------------------------------------------
def rhis_forces(der, mode):
    coord, force = der.static_force(mode)
    subs = thesis_subs(der, {"cyl_": (AT, AB)}, {"A": (P0, V0, g), "B": (P0, V0, g)})
    return coord, force.xreplace(subs)


def test_rhis_bounce_force_eq_3_18(load):
    """Eq 3.18 adds the spring rate (N/m) to the hydraulic bounce *force* (N): dimensionally
    inconsistent. Its second term is the hydraulic force; ours is the change from the static
    state, so the two differ by the preload 4 (A_T - A_B) P_0."""
    der = derive(load("rhis"))
    coord, force = rhis_forces(der, "bounce")
    thesis_hydraulic = 4 * (AT - AB) * gas(P0, V0, g, 2 * x * (AT - AB))
    assert zero(force.subs(coord, x) - 2 * (Kf + Kr) * x
                - (thesis_hydraulic - 4 * (AT - AB) * P0))
    # the stiffness is the derivative: at the working point it is the linear K_B
    k0 = sp.diff(force, coord).subs(coord, 0)
    lin = der.stiffness["bounce"].xreplace(thesis_subs(der, {"cyl_": (AT, AB)}))
    lin = lin.xreplace({der.symbols["k_A"]: g * P0 / V0, der.symbols["k_B"]: g * P0 / V0})
    assert zero(k0 - lin)


def test_rhis_roll_moment_eq_3_19(load):
    """Eq 3.19's hydraulic term w (A_T + A_B)(p_A - p_B) is the hydraulic roll *moment*
    (N m) at strut deflection x = w phi / 2, added to a stiffness (N m/rad): the secant
    stiffness is that moment divided by the roll angle."""
    der = derive(load("rhis"))
    phi, moment = rhis_forces(der, "roll")
    xs = w * phi / 2
    p_a = gas(P0, V0, g, 2 * xs * (AT + AB))
    p_b = gas(P0, V0, g, -2 * xs * (AT + AB))
    assert zero(moment - (Kf + Kr) * w**2 / 2 * phi - w * (AT + AB) * (p_a - p_b))


def test_rhis_pitch_and_warp_unchanged(load):
    """Thesis 3.3.2: RHIS pitch stiffness equals eq 3.3 (no volume responds to pitch)."""
    der = derive(load("rhis"))
    subs = thesis_subs(der, {"cyl_": (AT, AB)})
    subs.update({der.symbols["k_A"]: sp.Symbol("k"), der.symbols["k_B"]: sp.Symbol("k")})
    assert zero(der.stiffness["pitch"].xreplace(subs) - (Kf * lf + Kr * lr) * (lf + lr))
    assert all(zero(e) for e in der.volume_response[:, 2].xreplace(subs))
    assert all(zero(e) for e in der.volume_response[:, 3].xreplace(subs))


def test_rhis_warp_with_zero_roll_moment_differs_when_kf_ne_kr(load):
    """Not in the thesis (it assumes x = y): with K_f != K_r a zero-roll-moment warp moves
    the axles unequally, so the roll circuits add warp stiffness. Closed form with
    h = k (A_T + A_B)^2: K_w = w^2/2 (K_f K_r + h (K_f + K_r)) / (K_f + K_r + 4 h)."""
    der = derive(load("rhis"))
    k = sp.Symbol("k", positive=True)
    subs = thesis_subs(der, {"cyl_": (AT, AB)})
    subs.update({der.symbols["k_A"]: k, der.symbols["k_B"]: k})
    h = k * (AT + AB) ** 2
    expected = w**2 / 2 * (Kf * Kr + h * (Kf + Kr)) / (Kf + Kr + 4 * h)
    assert zero(der.stiffness["warp"].xreplace(subs) - expected)
    assert zero(expected.subs(Kr, Kf) - Kf * w**2 / 4)  # equal rates: unchanged, as printed


# -- PHIS, eqs 3.40-3.43 -----------------------------------------------------------------
def phis_forces(der, mode):
    coord, force = der.static_force(mode)
    subs = thesis_subs(der, {"cyl_": (AT, AB)}, {"A": (P0, V0, g), "B": (P0, V0, g)})
    return coord, force.xreplace(subs)


def test_phis_bounce_force_eq_3_42(load):
    """Eq 3.42 = eq 3.18 (same dimensional slip): the hydraulic term is a force."""
    der = derive(load("phis"))
    coord, force = phis_forces(der, "bounce")
    thesis_hydraulic = 4 * (AT - AB) * gas(P0, V0, g, 2 * x * (AT - AB))
    assert zero(force.subs(coord, x) - 2 * (Kf + Kr) * x
                - (thesis_hydraulic - 4 * (AT - AB) * P0))


def test_phis_pitch_moment_correct_physics_eq_3_43(load):
    """Eq 3.43's hydraulic term (l_f + l_r)(A_T + A_B)/x (p_A' - p_B') has units of N, not
    N m/rad: it lacks the moment arm. The correct secant stiffness, with x = (l_f + l_r)
    theta / 2 the front deflection, is (l_f + l_r)/(2x) * M_hyd, M_hyd = 2 l_f (dp_A A_T -
    dp_B A_B) - 2 l_r (dp_B A_T - dp_A A_B); with l_f = l_r it is the printed term times
    (l_f + l_r)/2."""
    der = derive(load("phis"))
    theta, moment = phis_forces(der, "pitch")
    xs = (lf + lr) * theta / 2
    dpa = gas(P0, V0, g, 2 * xs * (AT + AB)) - P0
    dpb = gas(P0, V0, g, -2 * xs * (AT + AB)) - P0
    m_hyd = 2 * lf * (dpa * AT - dpb * AB) - 2 * lr * (dpb * AT - dpa * AB)
    assert zero(moment - (Kf * lf + Kr * lr) * (lf + lr) * theta - m_hyd)
    printed = (lf + lr) * (AT + AB) / xs * (dpa - dpb)
    secant_hyd = m_hyd / theta
    assert zero((secant_hyd - printed * (lf + lr) / 2).subs(lr, lf))


# -- RPITIS, eqs 5.1-5.4 -----------------------------------------------------------------
ATp, ABp, Pp, Vp = sp.symbols("A_Tp A_Bp P_p V_p", positive=True)


def rpitis_forces(der, mode):
    coord, force = der.static_force(mode)
    subs = thesis_subs(der, {"roll_": (AT, AB), "pitch_": (ATp, ABp)},
                       {"A": (P0, V0, g), "B": (P0, V0, g), "C": (Pp, Vp, g), "D": (Pp, Vp, g)})
    return coord, force.xreplace(subs)


def test_rpitis_bounce_force_eq_5_2(load):
    """Eq 5.2's hydraulic sums are the absolute hydraulic bounce force (N) of both
    sub-systems; ours is its change from the static state."""
    der = derive(load("rpitis"))
    coord, force = rpitis_forces(der, "bounce")

    def thesis(xx):
        return (4 * (AT - AB) * gas(P0, V0, g, 2 * xx * (AT - AB))
                + 4 * (ATp - ABp) * gas(Pp, Vp, g, 2 * xx * (ATp - ABp)))
    assert zero(force.subs(coord, x) - 2 * (Kf + Kr) * x - (thesis(x) - thesis(0)))


def test_rpitis_roll_secant_eq_5_3(load):
    """Eq 5.3 is dimensionally sound: the secant roll stiffness, exactly."""
    der = derive(load("rpitis"))
    phi, moment = rpitis_forces(der, "roll")
    xs = w * phi / 2
    s = 2 * (AT + AB)  # A_R1^T + A_R2^B + A_R3^B + A_R4^T for identical cylinders
    printed = (w**2 / 2 * (Kf + Kr) + w**2 / (4 * xs)
               * (s * gas(P0, V0, g, xs * s) - s * gas(P0, V0, g, -xs * s)))
    assert zero(moment / phi - printed)


def test_rpitis_pitch_correct_physics_eq_5_4(load):
    """Eq 5.4 prints (l_f + l_r)/(2x) (A_P1^T + A_P2^T - A_P3^B - A_P4^B)(p_C - p_D): units
    of N (no moment arms) and area sums that nearly cancel. Correct physics: the moment
    about the CG is l_f (front forces) - l_r (rear forces) with circuit C = FL, FR tops and
    RL, RR annuli."""
    der = derive(load("rpitis"))
    theta, moment = rpitis_forces(der, "pitch")
    xs = (lf + lr) * theta / 2
    dpc = gas(Pp, Vp, g, 2 * xs * (ATp + ABp)) - Pp
    dpd = gas(Pp, Vp, g, -2 * xs * (ATp + ABp)) - Pp
    m_hyd = 2 * lf * (dpc * ATp - dpd * ABp) - 2 * lr * (dpd * ATp - dpc * ABp)
    assert zero(moment - (Kf * lf + Kr * lr) * (lf + lr) * theta - m_hyd)


def test_rpitis_warp_unaffected_by_pitch_subsystem(load):
    """Thesis 5.2.2: no accumulator volume changes in (pure) warp."""
    der = derive(load("rpitis"))
    rel = {s: sp.Symbol(n.split(".")[0].split("_")[0] + n.split(".")[1])
           for n, s in der.symbols.items() if "." in n and n.split(".")[1].startswith("A_")}
    assert all(zero(e) for e in der.volume_response[:, 3].xreplace(rel))


# -- ZWHPIS, eqs 6.1-6.4 -----------------------------------------------------------------
Aw, PC, VC, PD, VD = sp.symbols("A_w P_C0 V_C0 P_D0 V_D0", positive=True)


def zwhpis_subs(der):
    return thesis_subs(der, {"cyl_": (AT, AB), "strut_": (Aw, Aw)},
                       {"A": (P0, V0, g), "B": (P0, V0, g), "C": (PC, VC, g), "D": (PD, VD, g)})


def test_zwhpis_axle_bounce_forces_eq_6_2(load):
    """Eq 6.2: F_Bf = 2 A_wf (p_C - P_C0) + sum_{i=1,2} (A_Ri^T - A_Ri^B) p_A (absolute for
    the roll cylinders), F_Br likewise; ours are changes from the static state."""
    der = derive(load("zwhpis"))
    f = der.static_strut_forces(sp.Matrix([x] * 4)).xreplace(zwhpis_subs(der))

    def front(xx):
        return 2 * Aw * (gas(PC, VC, g, 2 * Aw * xx) - PC) + 2 * (AT - AB) * gas(
            P0, V0, g, 2 * xx * (AT - AB))

    def rear(xx):
        return 2 * Aw * (gas(PD, VD, g, 2 * Aw * xx) - PD) + 2 * (AT - AB) * gas(
            P0, V0, g, 2 * xx * (AT - AB))
    assert zero(f[0] + f[1] - (front(x) - front(0)))
    assert zero(f[2] + f[3] - (rear(x) - rear(0)))


def test_zwhpis_roll_secant_eq_6_3(load):
    der = derive(load("zwhpis"))
    phi, moment = der.static_force("roll")
    moment = moment.xreplace(zwhpis_subs(der))
    xs = w * phi / 2
    s = 2 * (AT + AB)
    printed = w**2 / (4 * xs) * (s * gas(P0, V0, g, xs * s) - s * gas(P0, V0, g, -xs * s))
    assert zero(moment / phi - printed)


def test_zwhpis_pitch_correct_sign_eq_6_4(load):
    """Eq 6.4 adds the rear strut term; with Delta V_D = A_wr (X_3 + X_4) = -2 A_wr x in
    pitch the rear pressure falls, so the rear term enters with a minus sign (both ends then
    resist pitch)."""
    der = derive(load("zwhpis"))
    theta, moment = der.static_force("pitch")
    moment = moment.xreplace(zwhpis_subs(der))
    xs = (lf + lr) * theta / 2
    correct = (lf + lr) / xs * (Aw * lf * (gas(PC, VC, g, 2 * Aw * xs) - PC)
                                - Aw * lr * (gas(PD, VD, g, -2 * Aw * xs) - PD))
    assert zero(moment / theta - correct)


def test_zwhpis_zero_warp_stiffness(load):
    """Thesis 6.2.2: zero warp suspension stiffness, exactly (equal roll circuits)."""
    der = derive(load("zwhpis"))
    k = sp.Symbol("k", positive=True)
    subs = zwhpis_subs(der)
    subs.update({der.symbols["k_A"]: k, der.symbols["k_B"]: k})
    assert zero(sp.numer(sp.together(der.stiffness["warp"].xreplace(subs))))


@pytest.mark.parametrize("name", ["rhis", "phis", "rpitis", "zwhpis", "x-struts"])
def test_static_curve_slope_at_zero_is_linear_stiffness(model, name):
    """The nonlinear static curves (numeric layer) start with the linear mode stiffness."""
    import numpy as np

    from hydronet import mode_stiffness
    from hydronet.statics.curves import static_curves

    m = model(name)
    lin = mode_stiffness(m).stiffness
    small = {"bounce": 1e-5, "roll": 1e-5, "pitch": 1e-5, "warp": 1e-5}
    curves = static_curves(m, points=3, ranges=small)
    for mode, c in curves.curves.items():
        secant = (c.force[2] - c.force[0]) / (c.coordinate[2] - c.coordinate[0])
        assert np.isclose(secant, lin[mode], rtol=1e-4, atol=1e-6 * max(lin.values())), mode
