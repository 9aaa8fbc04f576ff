"""Chapter 4: the 14-DOF vehicle in the NHTSA fishhook: speed and roll-stiffness sensitivity.

Figure 4.9's speed sweep (40-70 km/h) on the Table 4.1 SUV with anti-roll bars, and the same
fishhook with the bars' rates scaled, as peak roll, lateral acceleration and smallest tyre load.
Run: ``python examples/chapter4_fishhook.py [--out DIR] [--quick]``.
"""
import matplotlib.pyplot as plt
from _common import arguments, model, save

from hydronet.pictures.plots import plot_simulations
from hydronet.timedomain.simulate import fishhook, simulate

args = arguments("chapter4", __doc__)
duration = 2.5 if args.quick else 6.0
speeds = (50, 70) if args.quick else (40, 50, 60, 70)
scales = (0.5, 1.5) if args.quick else (0.5, 0.75, 1.0, 1.25, 1.5)
base = model("arb-14dof")
rates = {k: base.circuit.components[k].values["rate"] for k in ("arb_front", "arb_rear")}
by_speed = {v: simulate(base, fishhook(), speed=v / 3.6, duration=duration, dt=0.01)
            for v in speeds}
by_scale = {s: simulate(model("arb-14dof", **{f"{k}.rate": s * r for k, r in rates.items()}),
                        fishhook(), speed=60 / 3.6, duration=duration, dt=0.01)
            for s in scales}
for res, v in zip(by_speed.values(), speeds):
    res.name = f"ARB {v} km/h"
save(plot_simulations(list(by_speed.values())), args.out, "fishhook-speeds.png")
fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
for ax, (title, runs, xlabel) in zip(axes, (
        ("speed", by_speed, "entry speed (km/h)"),
        ("anti-roll bar rates", by_scale, "bar rate / Table 4.1 value (-)"))):
    x = list(runs)
    ax.plot(x, [r.metrics["max_roll_deg"] for r in runs.values()], "o-", label="peak roll (deg)")
    ax.plot(x, [r.metrics["max_lateral_accel"] for r in runs.values()], "s-",
            label="peak lateral acceleration (m/s^2)")
    ax2 = ax.twinx()
    ax2.plot(x, [r.metrics["min_tyre_load"] for r in runs.values()], "^--", color="#8c564b",
             label="smallest tyre load (N)")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("deg, m/s^2")
    ax2.set_ylabel("smallest tyre load (N)")
    ax.set_title(f"fishhook 1a: {title}")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    ax2.legend(fontsize=7, loc="lower right")
fig.tight_layout()
save(fig, args.out, "fishhook-sensitivity.png")
for v, r in by_speed.items():
    m = r.metrics
    print(f"{v} km/h: roll {m['max_roll_deg']:.2f} deg, lateral {m['max_lateral_accel']:.2f} "
          f"m/s^2, min tyre load {m['min_tyre_load']:.0f} N, lift-off {m['lift_off']}")
