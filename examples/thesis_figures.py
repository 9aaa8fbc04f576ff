"""The numbers of docs/validation.md's "Thesis figures, one by one" that no other example prints.

1. The single-side bump of thesis 5.3.2 (figures 5.10-5.12): the bump's spectrum, the linear
   7-DOF roll mode and roll FRF of each configuration, the linear model's peak roll against the
   nonlinear 14-DOF's, and what makes RPITIS-half roll most (its ride valves' blow-off).
2. Figure 4.9: the fishhook amplitude at which the ARB car (arb-14dof) first lifts a wheel
   at 70 km/h and not at 60 km/h.
3. Figures 4.4, 4.5, 4.10, 5.14, 5.15, 6.6, 6.7, 6.9.

Run: ``python examples/thesis_figures.py [--quick]`` (about two minutes on one core; --quick,
for the tests, runs a coarser amplitude search and shorter runs). Every number is printed with
its unit.
"""
import re

import numpy as np
from _common import CIRCUITS, arguments, model
from scipy.signal import lsim

import hydronet
from hydronet.linear.coupler import couple
from hydronet.linear.modal import modal_analysis
from hydronet.linear.response import frequency_response
from hydronet.ride.roads import bump
from hydronet.timedomain.inputs import NHTSA_FACTOR, nhtsa_angle
from hydronet.timedomain.simulate import (
    fishhook,
    profile,
    simulate,
    straight,
    warp_sine,
)
from hydronet.timedomain.tyres import BAKKER_1987
from hydronet.timedomain.vehicle14 import FourteenDOF

args = arguments("thesis_figures", __doc__)
quick = args.quick

# ---------------------------------------------------------------- 1. single-side bump
H, LENGTH, SPEED, START = 0.08, 0.5, 5.0, 2.0   # m, m, m/s, m (thesis 5.3.2: h, l, v)
T = LENGTH / SPEED                                # s, the bump's duration under one wheel
NAMES = ("sd-14dof", "arb-14dof", "arb-half", "rpitis-half")


def spectrum(f):
    """|D(f)| of d = h/2 (1 - cos(2 pi t / T)) on 0 <= t <= T (m s)."""
    x = np.asarray(f, float) * T
    return H * T / 2 * np.abs(np.sinc(x) / np.where(np.isclose(x, 1.0), np.nan, 1 - x**2))


def pulse(t):
    """The bump under one wheel against time (m)."""
    return np.where((t >= 0) & (t <= T), H / 2 * (1 - np.cos(2 * np.pi * t / T)), 0.0)


def airborne(load):
    """How many separate times a tyre leaves the ground (load falls to zero)."""
    off = load <= 0.0
    return int(np.count_nonzero(off[1:] & ~off[:-1]) + off[0])


def bump_run(m, height=H, duration=4.0):
    road = profile(bump(height, LENGTH, start=START, side="left"))
    return simulate(m, straight(), road, speed=SPEED, duration=duration, dt=0.002)


def linear_ride_valves(name, scale):
    """The circuit with its ride valves at their low-flow resistance, no blow-off, and its
    roll accumulators at ``scale`` times Table 5.1's pressures and gas volume (the same
    linear stiffness gamma p / V, a margin above vapour pressure for the ride valves)."""
    text = (CIRCUITS / f"{name}.toml").read_text()

    def linear(match):
        flow = [float(x) for x in match.group(2).split(",")]
        drop = [float(x) for x in match.group(3).split(",")]
        i = flow.index(0.0) + 1
        return f'{match.group(1)}model = "linear"\nresistance = {drop[i] / flow[i]!r}\n'
    text = re.sub(r'(\[components\.ride_\w+\]\ntype = "valve"\n)model = "table".*\n'
                  r'flow = \[([^\]]*)\].*\npressure_drop = \[([^\]]*)\].*\n', linear, text)
    circuit = hydronet.parse_circuit(text, where=f"{name} (linear ride valves)",
                                     folder=CIRCUITS)
    from hydronet.circuit.parameters import with_parameters
    values = {}
    for acc in ("acc_A", "acc_B"):
        c = circuit.components[acc]
        values |= {f"{acc}.volume": c.values["volume"] * scale,
                   f"{acc}.precharge": c.values["precharge"] * scale,
                   f"{acc}.working_pressure": c.values["working_pressure"] * scale}
    return hydronet.SuspensionModel(with_parameters(circuit, values))


freqs = np.array([0.0, 1.0, 1.5, 2.0, 5.0, 10.0, 13.0, 20.0])
print(f"Single-side bump, h = {H} m, l = {LENGTH} m, v = {SPEED} m/s (thesis 5.3.2): "
      f"{T:.2f} s under each wheel")
print("  spectrum |D(f)| (mm s): " + "  ".join(
    f"{f:g} Hz {1e3 * (H * T / 2 if f == 0 else spectrum(f)):.2f}"
    if f != 10.0 else f"{f:g} Hz {1e3 * H * T / 4:.2f}" for f in freqs))
grid_f = np.linspace(0.01, 9.0, 900)
flat = grid_f[np.argmax(spectrum(grid_f) < 0.97 * H * T / 2)]
print(f"  flat within 3 % to {flat:.1f} Hz, "
      f"half its low-frequency value at {1 / T:.0f} Hz, zero at {2 / T:.0f} Hz: the bump "
      f"excites the body modes (1-2 Hz) and the wheel hop (12-14 Hz) alike")
t = np.arange(0.0, 6.0, 0.001)
m7 = {n: model(n) for n in NAMES}
print("Linear 7-DOF: body roll mode frequency (Hz) and damping ratio (-); roll per metre of "
      "left-side road input (front, and rear delayed by wheelbase / speed) at 1, 1.5, 2 and 13 "
      "Hz (deg/m); peak roll over the 8 cm bump (deg)")
linear_peak = {}
for n, m in m7.items():
    system = couple(m)
    roll = next(md for md in modal_analysis(system).modes if md.name == "body roll")
    delay = m.circuit.vehicle.wheelbase / SPEED
    fr = frequency_response(system, np.array([1.0, 1.5, 2.0, 13.0]),
                            inputs=["road_FL", "road_RL"], outputs=["roll"])
    left = fr.response("roll", "road_FL") + fr.response("roll", "road_RL") * np.exp(
        -2j * np.pi * fr.frequency_hz * delay)
    sub = system.select(["road_FL", "road_RL"], ["roll"])
    u = np.stack([pulse(t - START / SPEED), pulse(t - START / SPEED - delay)], axis=1)
    _, y, _ = lsim(sub.to_scipy(), u, t)
    linear_peak[n] = np.degrees(np.abs(y)).max()
    print(f"  {n:12s} {roll.frequency_hz:6.3f} Hz  zeta {roll.damping_ratio:5.3f}  |H| "
          + " ".join(f"{np.degrees(abs(x)):6.1f}" for x in left)
          + f"   peak roll {linear_peak[n]:5.2f} deg")
print("Nonlinear 14-DOF over the same bump: peak roll (deg), 2 mm bump's peak roll scaled to "
      "8 cm (deg), times the FL tyre leaves the ground, smallest load per tyre FL FR RL RR (N); "
      "peak heave (mm), heave acceleration (m/s^2), pitch (deg)")
for n, m in m7.items():
    r = bump_run(m, duration=2.5 if quick else 4.0)
    small = bump_run(m, 0.002, duration=2.0)
    load = r.outputs["tyre_load"]
    print(f"  {n:12s} {np.degrees(np.abs(r.channel('phi'))).max():5.2f} deg  "
          f"{np.degrees(np.abs(small.channel('phi'))).max() * H / 0.002:5.2f} deg  "
          f"FL off {airborne(load[:, 0])}x  min load "
          + " ".join(f"{x:5.0f}" for x in load.min(axis=0))
          + f"  heave {1e3 * np.abs(r.channel('z')).max():4.1f} mm"
          f"  {np.abs(r.outputs['heave_acc']).max():5.2f} m/s^2"
          f"  pitch {r.metrics['max_pitch_deg']:4.2f} deg  {r.status}")
print("RPITIS-half with linear ride valves (no blow-off): at Table 5.1's 2 MPa; at 6 MPa with "
      "3x the roll gas volume (same linear roll stiffness, N m/rad)")
for scale in (1.0, 3.0):
    mv = linear_ride_valves("rpitis-half", scale)
    r = bump_run(mv, duration=2.5 if quick else 4.0)
    k = hydronet.mode_stiffness(mv).stiffness["roll"]
    print(f"  x{scale:g}: roll stiffness {float(k):8.0f}  peak roll "
          f"{np.degrees(np.abs(r.channel('phi'))).max():5.2f} deg  lowest pressure "
          f"{r.outputs['pressures'].min() / 1e6:6.3f} MPa  FL off "
          f"{airborne(r.outputs['tyre_load'][:, 0])}x  {r.status}")

# ---------------------------------------------------------------- 2. figure 4.9's amplitude
arb = model("arb-14dof")
a_unit = np.degrees(nhtsa_angle(FourteenDOF(arb))) * 18.0   # handwheel deg, ratio 18
six_a = NHTSA_FACTOR * a_unit


def lifts(amp, kmh):
    r = simulate(arb, fishhook(amp), speed=kmh / 3.6, duration=6.0, dt=0.01)
    return "lift-off" in r.outcome, r


def edge(lo, hi, test, tol=1.0):
    """The amplitude (deg) where ``test`` turns from ``test(lo)`` to ``test(hi)``."""
    want = test(hi)
    while hi - lo > tol:
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if test(mid) == want else (mid, hi)
    return hi


def window(amp):
    return lifts(amp, 70)[0] and not lifts(amp, 60)[0]


grid = np.arange(120.0, 301.0, 20.0 if quick else 5.0)
inside = [a for a in grid if window(a)]
print(f"Figure 4.9, arb-14dof fishhook (NHTSA's 6.5 A = {six_a:.1f} deg handwheel, A = "
      f"{a_unit:.2f} deg): handwheel amplitudes where a tyre lifts off at 70 km/h and not at 60")
if inside:
    first = edge(inside[0] - grid[1] + grid[0], inside[0], window)
    last = inside[-1]
    print(f"  from {first:.0f} deg ({first / a_unit:.2f} A) to {last:.0f} deg "
          f"({last / a_unit:.2f} A) on a {grid[1] - grid[0]:g} deg grid")
    for amp in (round(first), round((first + last) / 2)):
        cells = []
        for kmh in (50, 60, 70, 80, 90):
            r = lifts(amp, kmh)[1]
            load = r.outputs["tyre_load"]
            cells.append(f"{kmh} km/h min FR {load[:, 1].min():5.0f} RR {load[:, 3].min():5.0f} "
                         f"N {r.outcome.split(';')[0]}")
        print(f"  {amp} deg ({amp / a_unit:.2f} A): " + "; ".join(cells))
else:
    print("  none on this grid")
print("  at 6.5 A the first speed with lift-off: "
      + next((f"{k} km/h" for k in (50, 60, 70, 80, 90, 100) if lifts(six_a, k)[0]), "none"))

# ---------------------------------------------------------------- 3. the other figures
fz = np.array([2000.0, 4000.0, 6000.0, 8000.0])
kap = np.linspace(0.0, 1.0, 2001)
alp = np.radians(np.linspace(0.0, 30.0, 3001))
fx = BAKKER_1987.pure_fx(kap[:, None], fz[None, :])
fy = BAKKER_1987.pure_fy(alp[:, None], fz[None, :])
print("Figures 4.4, 4.5, Bakker 1987 tyre: at Fz (N) the peak Fx (N) and its slip ratio (%), "
      "the peak Fy (N) and its slip angle (deg), Fx at mu = 0.5 (N)")
for j, z in enumerate(fz):
    print(f"  {z:5.0f} N  Fx {fx[:, j].max():6.0f} N at {100 * kap[fx[:, j].argmax()]:4.1f} %  "
          f"Fy {fy[:, j].max():6.0f} N at {np.degrees(alp[fy[:, j].argmax()]):4.1f} deg  "
          f"Fx(mu 0.5) {BAKKER_1987.pure_fx(kap, z, mu=0.5).max():6.0f} N")

print("Figure 4.10, arb-14dof fishhook at 60 km/h with both bars at 40, 100, 140 %: peak roll "
      "(deg), yaw-rate RMS difference from 100 % (%), smallest tyre load (N), outcome")
runs = {s: simulate(model("arb-14dof", **{"arb_front.rate": 35e3 * s, "arb_rear.rate": 10e3 * s}),
                    fishhook(), speed=60 / 3.6, duration=6.0, dt=0.01) for s in (0.4, 1.0, 1.4)}
ref = runs[1.0].channel("r")
for s, r in runs.items():
    miss = 100 * np.sqrt(np.mean((r.channel("r") - ref) ** 2) / np.mean(ref ** 2))
    print(f"  {100 * s:3.0f} %  {r.metrics['max_roll_deg']:5.2f} deg  {miss:5.1f} %  "
          f"{r.metrics['min_tyre_load']:5.0f} N  {r.outcome}")

print("Figures 5.14, 5.15, 6.8, 6.9: warp road (FL and RR up, FR and RL down), 0.05 m, at 1 m/s: "
      "peak roll (deg), peak-to-peak FL and RR tyre load (N)")
for hz in (0.2, 1.0):
    for n, veh in (("sd-14dof", None), ("arb-14dof", None), ("arb-half", None),
                   ("rpitis-half", None), ("sd", "suv-14dof"), ("arb", "suv-14dof"),
                   ("zwhpis", "suv-14dof")):
        r = simulate(model(n, veh), straight(), warp_sine(hz, 0.05), speed=1.0,
                     duration=(3.0 if quick else 7.0) if hz < 0.5 else 4.0, dt=0.01)
        load = r.outputs["tyre_load"][r.time > 1.0]
        print(f"  {hz:g} Hz {n:12s} roll {r.metrics['max_roll_deg']:5.2f} deg  FL "
              f"{np.ptp(load[:, 0]):6.0f} N  RR {np.ptp(load[:, 3]):6.0f} N")

print("Figures 6.6, 6.7: bump under both sides, slow (0.08 m, 0.8 m, 1 m/s) and fast (0.08 m, "
      "0.4 m, 4 m/s): peak front deflection (mm), peak pitch (deg), peak heave and pitch "
      "acceleration (m/s^2, rad/s^2)")
for label, length, v in (("slow", 0.8, 1.0), ("fast", 0.4, 4.0)):
    for n in ("sd", "zwhpis"):
        r = simulate(model(n, "suv-14dof"), straight(),
                     profile(bump(0.08, length, start=1.0, side="both")), speed=v,
                     duration=(1.0 + 2.85) / v + 1.5, dt=0.002)
        o = r.outputs
        print(f"  {label} {n:7s} deflection {1e3 * np.abs(o['deflection'][:, :2]).max():5.1f} mm"
              f"  pitch {r.metrics['max_pitch_deg']:5.2f} deg  heave acc "
              f"{np.abs(o['heave_acc']).max():5.2f}  pitch acc {np.abs(o['pitch_acc']).max():5.2f}")
