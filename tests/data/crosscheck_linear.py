#!/usr/bin/env python3
"""Independent hand computation of linear suspension mode stiffnesses
(fixed body, small deflection) for SD, ARB, RHIS, PHIS, RPITIS, ZWHPIS
configurations of Xu, "interconnected suspensions" thesis.

Corner order used internally everywhere: FL, FR, RL, RR  (index 0..3).
Thesis eqs 3.27/3.28, 5.1, 6.1, 6.14, 6.18-6.21 number wheels 1..4 as
FL, FR, RR, RL; they are mapped to internal order via NUM_FL_FR_RR_RL.
"""
import json

import numpy as np

FL, FR, RL, RR = 0, 1, 2, 3
# thesis wheel number (1..4) -> internal index, for the FL,FR,RR,RL numbering
NUM_FL_FR_RR_RL = {1: FL, 2: FR, 3: RR, 4: RL}
G_ACC = 9.81

# ---------------------------------------------------------------- helpers
def area_top(bore):
    return np.pi * bore ** 2 / 4.0


def area_bot(bore, rod):
    return np.pi * (bore ** 2 - rod ** 2) / 4.0


def gas_stiffness(V_pre, p_pre, p_w, gamma):
    """dp/dV (Pa/m^3) of a polytropic accumulator at working pressure p_w."""
    V_w = V_pre * (p_pre / p_w) ** (1.0 / gamma)
    return gamma * p_w / V_w, V_w


def circuit_row(chambers):
    """chambers: list of (corner_index, sign, area). sign +1 = top / single
    acting strut (squeezed in bump), -1 = bottom annulus (grows in bump)."""
    row = np.zeros(4)
    for c, s, a in chambers:
        row[c] += s * a
    return row


def hydraulic_K(circuits):
    """circuits: list of (row, k_gas). K_h = G^T diag(k) G."""
    G = np.array([r for r, _ in circuits])
    k = np.array([kv for _, kv in circuits])
    return G.T @ np.diag(k) @ G, G


def springs_K(Kf, Kr):
    return np.diag([Kf, Kf, Kr, Kr]).astype(float)


def arb_K(k_front, k_rear, w):
    K = np.zeros((4, 4))
    B = np.array([[1.0, -1.0], [-1.0, 1.0]])
    K[np.ix_([FL, FR], [FL, FR])] += k_front / w ** 2 * B
    K[np.ix_([RL, RR], [RL, RR])] += k_rear / w ** 2 * B
    return K


def warp_stiffness(Ks, w):
    """Zero net roll moment (Mf + Mr = 0), warp angle = phi_f - phi_r,
    torsional moment Mt = Mf.  With K2 = [[a,b],[b,c]] (front/rear roll):
      Mf = a pf + b pr, Mr = b pf + c pr; Mf+Mr=0 -> pf=(b+c)t, pr=-(a+b)t
      theta_w = (a+2b+c)t, Mt = (ac-b^2)t  => K_W = det(K2)/sum(K2)."""
    uf = (w / 2) * np.array([1.0, -1.0, 0.0, 0.0])
    ur = (w / 2) * np.array([0.0, 0.0, 1.0, -1.0])
    U = np.column_stack([uf, ur])
    K2 = U.T @ Ks @ U
    a, b, c = K2[0, 0], K2[0, 1], K2[1, 1]
    # explicit solve route (independent of the closed form) as a check
    pf, pr = (b + c), -(a + b)
    Mf = a * pf + b * pr
    Mr = b * pf + c * pr
    scale = max(abs(a), abs(c)) * max(abs(pf), abs(pr), 1.0)
    assert abs(Mf + Mr) <= 1e-9 * scale
    theta = pf - pr
    Kw_solve = Mf / theta if theta != 0 else float("nan")
    Kw_formula = np.linalg.det(K2) / K2.sum()
    assert abs(Kw_solve - Kw_formula) <= 1e-9 * max(abs(a), abs(c))
    return Kw_formula, K2


def modes(Ks, w, lf, lr):
    L = lf + lr
    one = np.ones(4)
    g = np.array([w / 2, -w / 2, w / 2, -w / 2])
    u = (L / 2) * np.array([1.0, 1.0, -1.0, -1.0])
    gp = np.array([lf, lf, -lr, -lr])
    KB = one @ Ks @ one
    KR = g @ Ks @ g
    KP = gp @ Ks @ u
    KW, K2 = warp_stiffness(Ks, w)
    return dict(K_B=float(KB), K_R=float(KR), K_P=float(KP), K_W=float(KW),
                K2_warp=K2.tolist())


PHI = np.column_stack([[1, 1, 1, 1],     # bounce
                       [1, -1, 1, -1],   # roll
                       [1, 1, -1, -1],   # pitch
                       [1, -1, -1, 1]]).astype(float)  # warp


def snap(M, rel=1e-12):
    """zero out float round-off entries (|x| < rel * max|M|)."""
    M = np.array(M, dtype=float)
    tol = rel * max(np.abs(M).max(), 1.0)
    M[np.abs(M) < tol] = 0.0
    return M


def report(name, Ks, Kint, w, lf, lr, extra=None):
    d = modes(Ks, w, lf, lr)
    if abs(d["K_W"]) < 1e-9 * max(abs(d["K_R"]), 1.0):
        d["K_W"] = 0.0  # round-off of an exactly singular K2
    d["PhiT_Kint_Phi"] = snap(PHI.T @ Kint @ PHI).tolist()
    d["K_strut_4x4"] = Ks.tolist()
    if extra:
        d.update(extra)
    return d


# ---------------------------------------------------------------- data
# Table 3.1
ms, lf, lr, w = 1800.0, 1.37, 1.48, 1.15
Kf, Kr = 40e3, 44e3
kaf, kar = 32e3, 8e3
# Table 4.1 springs (track 2*0.575 = 1.15, a=1.37, b=1.48)
Kf4, Kr4 = 42e3, 46e3

results = {"conventions": {
    "corner_order": "FL,FR,RL,RR",
    "thesis_numbering_ch3_eq3.27-3.28_ch5_eq5.1_ch6_eq6.1/6.14/6.18-6.21":
        "1=FL,2=FR,3=RR,4=RL",
    "gas_stiffness": "gamma*p_w/V_w, V_w=V_pre*(p_pre/p_w)^(1/gamma)",
    "units": "K_B N/m, K_R,K_P,K_W N m/rad, PhiT_Kint_Phi N/m, pressures Pa"}}

# 1. SD
Ks_sd = springs_K(Kf, Kr)
results["SD"] = report("SD", Ks_sd, np.zeros((4, 4)), w, lf, lr)

# 2. ARB
Ka = arb_K(kaf, kar, w)
results["ARB"] = report("ARB", Ks_sd + Ka, Ka, w, lf, lr)

# 3. RHIS  (eq 3.15 explicit corner names; = eq 3.28 with 1..4 = FL,FR,RR,RL)
g14 = 1.4
kg_r, Vw_r = gas_stiffness(3.2e-4, 1e6, 2e6, g14)
AT, AB = area_top(0.032), area_bot(0.032, 0.014)
rhis_A = circuit_row([(FL, +1, AT), (RL, +1, AT), (FR, -1, AB), (RR, -1, AB)])
rhis_B = circuit_row([(FR, +1, AT), (RR, +1, AT), (FL, -1, AB), (RL, -1, AB)])
# cross-check with eq 3.28 using numbering 1..4 = FL,FR,RR,RL
n = NUM_FL_FR_RR_RL
chk_A = circuit_row([(n[1], +1, AT), (n[2], -1, AB), (n[3], -1, AB), (n[4], +1, AT)])
chk_B = circuit_row([(n[1], -1, AB), (n[2], +1, AT), (n[3], +1, AT), (n[4], -1, AB)])
assert np.allclose(chk_A, rhis_A) and np.allclose(chk_B, rhis_B)
Kh, G = hydraulic_K([(rhis_A, kg_r), (rhis_B, kg_r)])
results["RHIS"] = report("RHIS", Ks_sd + Kh, Kh, w, lf, lr, dict(
    G=G.tolist(), k_gas=[kg_r, kg_r], V_w=Vw_r, A_T=AT, A_B=AB))

# 4. PHIS  (A' from eq 3.40 line 1, B' derived from eq 3.46 / 3.41)
ATp, ABp = area_top(0.025), area_bot(0.025, 0.012)
phis_A = circuit_row([(FL, +1, ATp), (FR, +1, ATp), (RL, -1, ABp), (RR, -1, ABp)])
phis_B = circuit_row([(RL, +1, ATp), (RR, +1, ATp), (FL, -1, ABp), (FR, -1, ABp)])
Kh, G = hydraulic_K([(phis_A, kg_r), (phis_B, kg_r)])
results["PHIS"] = report("PHIS", Ks_sd + Kh, Kh, w, lf, lr, dict(
    G=G.tolist(), k_gas=[kg_r, kg_r], V_w=Vw_r, A_T=ATp, A_B=ABp))

# 5. RPITIS (eq 5.1, numbering 1..4 = FL,FR,RR,RL stated explicitly there)
ATr, ABr = AT, AB
rp_A = circuit_row([(n[1], +1, ATr), (n[2], -1, ABr), (n[3], -1, ABr), (n[4], +1, ATr)])
rp_B = circuit_row([(n[1], -1, ABr), (n[2], +1, ATr), (n[3], +1, ATr), (n[4], -1, ABr)])
rp_C = circuit_row([(n[1], +1, ATp), (n[2], +1, ATp), (n[3], -1, ABp), (n[4], -1, ABp)])
rp_D = circuit_row([(n[1], -1, ABp), (n[2], -1, ABp), (n[3], +1, ATp), (n[4], +1, ATp)])
Kh, G = hydraulic_K([(rp_A, kg_r), (rp_B, kg_r), (rp_C, kg_r), (rp_D, kg_r)])
Ks_rp = springs_K(Kf4, Kr4)
results["RPITIS"] = report("RPITIS", Ks_rp + Kh, Kh, w, lf, lr, dict(
    G=G.tolist(), k_gas=[kg_r] * 4, V_w=Vw_r))

# 6. ZWHPIS (Table 6.1, Table 3.1 vehicle, no springs)
g13 = 1.3
ATz, ABz = area_top(0.032), area_bot(0.032, 0.014)
Aw = area_top(0.050)
p_roll = 2e6
L = lf + lr
W_f = ms * G_ACC * lr / L / 2
W_r = ms * G_ACC * lf / L / 2
F_roll_static = p_roll * (ATz - ABz)      # A and B both at 2 MPa
p_C = (W_f - F_roll_static) / Aw
p_D = (W_r - F_roll_static) / Aw
kA, VwA = gas_stiffness(2.4e-4, 1e6, p_roll, g13)
kC, VwC = gas_stiffness(1.2e-3, 1e6, p_C, g13)
kD, VwD = gas_stiffness(1.2e-3, 1e6, p_D, g13)
zw_A = circuit_row([(n[1], +1, ATz), (n[2], -1, ABz), (n[3], -1, ABz), (n[4], +1, ATz)])
zw_B = circuit_row([(n[1], -1, ABz), (n[2], +1, ATz), (n[3], +1, ATz), (n[4], -1, ABz)])
zw_C = circuit_row([(FL, +1, Aw), (FR, +1, Aw)])
zw_D = circuit_row([(RL, +1, Aw), (RR, +1, Aw)])
Kh, G = hydraulic_K([(zw_A, kA), (zw_B, kA), (zw_C, kC), (zw_D, kD)])
# static equilibrium check: G^T p = corner loads
p_vec = np.array([p_roll, p_roll, p_C, p_D])
F_static = G.T @ p_vec
assert np.allclose(F_static, [W_f, W_f, W_r, W_r])
# thesis-claim check: warp stiffness of RHIS/RPITIS vs plain springs
Kw_sd_t41, _ = warp_stiffness(springs_K(Kf4, Kr4), w)
results["RPITIS"]["K_W_springs_only_Table4.1"] = float(Kw_sd_t41)
results["ZWHPIS"] = report("ZWHPIS", Kh, Kh, w, lf, lr, dict(
    G=G.tolist(), k_gas=[kA, kA, kC, kD], V_w=[VwA, VwA, VwC, VwD],
    A_strut=Aw, A_T=ATz, A_B=ABz,
    corner_load_front=W_f, corner_load_rear=W_r,
    roll_cyl_static_force=F_roll_static,
    p_strut_front_C=p_C, p_strut_rear_D=p_D,
    static_strut_forces_check=F_static.tolist()))

if __name__ == "__main__":
    with open("/tmp/crosscheck/result.json", "w") as f:
        json.dump(results, f, indent=1)
    for k in ["SD", "ARB", "RHIS", "PHIS", "RPITIS", "ZWHPIS"]:
        r = results[k]
        print(f"{k:7s} KB={r['K_B']:.6g} KR={r['K_R']:.6g} "
              f"KP={r['K_P']:.6g} KW={r['K_W']:.6g}")
        print(np.array2string(np.array(r["PhiT_Kint_Phi"]), precision=6))
    z = results["ZWHPIS"]
    print("pC", z["p_strut_front_C"], "pD", z["p_strut_rear_D"])
