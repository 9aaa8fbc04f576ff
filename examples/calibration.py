"""A worked calibration of RHIS on synthetic rig data with known parameters.

hydronet itself plays the test rig: an RHIS whose accumulators and dampers differ from the
circuit file by 15-35 % (the "truth") is measured on three rigs with 2 % Gaussian noise: a
static roll rig (strut forces and circuit pressures), a roll frequency response on the
7-DOF body, and a 4 s strut-rig record of roll and bounce. The measurement files are
written in hydronet's format, read back, and fitted all at once, starting from the circuit
file's values. The fit is then judged: each parameter against the truth with its 95 %
interval, the residuals against the noise, and a deliberately unidentifiable pair (the
precharge and volume of one accumulator, seen through static data alone).
Run: ``python examples/calibration.py [--out DIR] [--quick]``; the files it writes without
``--quick`` are the ones in ``examples/data/``.
"""
import matplotlib.pyplot as plt
import numpy as np
from _common import arguments, model, save

from hydronet.calibration.data import Measurement, read_measurement
from hydronet.calibration.fit import calibrate
from hydronet.calibration.synthetic import frf_rig, measure, save as save_measurement
from hydronet.calibration.synthetic import static_rig

args = arguments("calibration", __doc__)
TRUTH = {"acc_A.volume": 2.4e-4, "acc_A.gamma": 1.1, "acc_B.volume": 4.6e-4,
         "acc_B.gamma": 1.2, "damper_all.coefficient": 3600.0}
truth = model("rhis", **TRUTH)
start = model("rhis")  # the circuit file: 3.2e-4 m^3, gamma 1.4, 2500 N s/m

# the rigs, as a test lab would run them
forces = ["FL.force", "FR.force", "RL.force", "RR.force"]
roll = static_rig(forces + ["A.pressure", "B.pressure"], 0.02, 41, name="roll_static")
frf = frf_rig("roll", "roll_moment", "rad/N m", "7dof", name="roll_frf")
duration = 1.0 if args.quick else 4.0
t = np.arange(0.0, duration + 1e-9, 0.004)
ramp = np.minimum(t / 0.5, 1.0)[:, None]
x = ramp * (0.02 * np.sin(2 * np.pi * 0.8 * t)[:, None] * [1, -1, 1, -1]
            + 0.012 * np.sin(2 * np.pi * 2.3 * t)[:, None] * [1, 1, 1, 1])
record = Measurement("rig_record.csv", "rig_record", "time", {"time": t, "displacement": x},
                     {c: None for c in forces + ["A.pressure", "B.pressure"]}, {})
files = []
for k, rig in enumerate((roll, frf, record)):
    data = measure(truth, rig, 0.02, np.radians(1.0) if rig.rig == "frf" else None, seed=k)
    path = args.out / f"{rig.name}.csv"
    save_measurement(data, path)
    files.append(path)
    print(f"wrote {path}")

measurements = [read_measurement(p) for p in files]
fit = calibrate(start, measurements, list(TRUTH), {"acc_A.gamma": (1.0, 1.67),
                                                   "acc_B.gamma": (1.0, 1.67)})
print(fit.report())
for i, name in enumerate(fit.names):
    z = (fit.value[name] - TRUTH[name]) / fit.statistics.standard_error[i]
    print(f"  {name}: truth {TRUTH[name]:.5g}, fitted {fit.value[name]:.5g} ({z:+.2f} standard "
          "errors from the truth)")

# the pair that static data cannot tell apart
static_only = calibrate(start, measurements[:1], ["acc_A.volume", "acc_A.precharge"])
combo = static_only.statistics.combinations[0]
print(f"static data alone: {', '.join(combo['names'])} "
      f"{'identifiable' if all(static_only.statistics.identifiable) else 'UNIDENTIFIABLE'}; "
      f"determined: acc_A.volume * acc_A.precharge^{combo['exponents'][1]:.4f} (1/gamma = "
      f"{1 / start.circuit.components['acc_A'].get('gamma'):.4f})")

colour = start.circuit.colour
series = {s["name"]: s for s in fit.to_dict()["series"]}
fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), constrained_layout=True)
ax = axes[0, 0]
s = series["roll_static"]
d = np.asarray(s["x"]["values"]) * 1e3
for net, c in (("A.pressure", colour), ("B.pressure", "#1f77b4")):
    ch = s["channels"][net]
    ax.plot(d, np.asarray(ch["measured"]) / 1e5, "o", ms=3, color=c, alpha=0.5)
    ax.plot(d, np.asarray(ch["fitted"]) / 1e5, "-", color=c, label=f"net {net[0]} fitted")
    ax.plot(d, np.asarray(ch["start"]) / 1e5, ":", color=c, label=f"net {net[0]} start")
ax.set(xlabel="FL strut deflection in the roll rig (mm, bump positive)",
       ylabel="circuit pressure (bar, absolute)", title="static roll rig (dots: measured)")
ax.legend(fontsize=8, loc="upper left")
ax = axes[0, 1]
s = series["roll_frf"]
f = np.asarray(s["x"]["values"])
ch = s["channels"]["magnitude"]
ax.loglog(f, np.degrees(ch["measured"]), "o", ms=3, color=colour, alpha=0.5, label="measured")
ax.loglog(f, np.degrees(ch["fitted"]), "-", color=colour, label="fitted")
ax.loglog(f, np.degrees(ch["start"]), ":", color="k", label="start (circuit file)")
ax.set(xlabel="frequency (Hz)", ylabel="roll per roll moment (deg/N m)",
       title="roll frequency response, 7-DOF body")
ax.legend(fontsize=8, loc="lower left")
ax = axes[1, 0]
s = series["rig_record"]
tt = np.asarray(s["x"]["values"])
ch = s["channels"]["FL.force"]
ax.plot(tt, np.asarray(ch["fitted"]) / 1e3, "-", color=colour, label="fitted")
ax.plot(tt, np.asarray(ch["measured"]) / 1e3, ".", ms=1.5, color="#555555", label="measured")
ax.plot(tt, np.asarray(ch["start"]) / 1e3, ":", color="k", label="start")
ax.set(xlabel="time (s)", ylabel="FL strut force change (kN)",
       title="strut-rig record: roll 0.8 Hz + bounce 2.3 Hz")
low, high = ax.get_ylim()
ax.set_ylim(low, high + 0.35 * (high - low))
ax.legend(fontsize=8, loc="upper left", ncol=3)
ax = axes[1, 1]
y = np.arange(len(fit.names))[::-1]
ratio = np.array([fit.value[n] / TRUTH[n] for n in fit.names])
err = 1.959964 * fit.statistics.standard_error / np.array([TRUTH[n] for n in fit.names])
ax.errorbar(100 * (ratio - 1), y, xerr=100 * err, fmt="o", color=colour, capsize=4,
            label="fitted, 95 % interval")
ax.plot([100 * (fit.start[n] / TRUTH[n] - 1) for n in fit.names], y, "x", color="k",
        label="start (circuit file)")
ax.axvline(0, color="#444444", lw=0.8)
ax.set_yticks(y, fit.names)
ax.set(xlabel="difference from the truth (%)", title="recovered parameters")
ax.set_xlim(-60, 40)
ax.set_ylim(-0.6, len(fit.names) - 0.4 + 0.8)  # room above for the legend
ax.legend(fontsize=8, loc="upper left")
fig.suptitle(f"Calibrating RHIS to three synthetic rigs with 2 % noise: reduced chi-square "
             f"{fit.statistics.reduced_chi_square:.3f}", fontsize=11)
save(fig, args.out, "calibration.png")
