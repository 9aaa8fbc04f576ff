"""Chapter 5: the roll-plane and pitch-plane independently tuned HIS (RPITIS).

Its schematic and mode curves against SD-half and ARB-half (figures 5.2, 5.3), the fishhook
(figure 5.6), hard braking (figure 5.8) and ISO 8608 ride (figure 5.9).
Run: ``python examples/chapter5_rpitis.py [--out DIR] [--quick]``.
"""
import matplotlib.pyplot as plt
from _common import arguments, model, save, save_mode_curves

from hydronet.linear.coupler import couple
from hydronet.pictures.plots import plot_simulations
from hydronet.pictures.schematic import draw_schematic
from hydronet.ride.spectral import ride_batch
from hydronet.timedomain.simulate import braking, fishhook, simulate

args = arguments("chapter5", __doc__)
names = ("sd-14dof", "arb-half", "sd-half", "rpitis-half")
models = {n: model(n) for n in names}
save(draw_schematic(models["rpitis-half"].circuit), args.out, "rpitis-schematic.png")
save_mode_curves(list(models.values()), args.out, args.quick)
duration = 2.5 if args.quick else 6.0
hooks = [simulate(models[n], fishhook(), speed=60 / 3.6, duration=duration, dt=0.01)
         for n in ("arb-half", "rpitis-half")]
save(plot_simulations(hooks), args.out, "fishhook.png")
stops = [simulate(models[n], braking(), speed=60 / 3.6, duration=duration, dt=0.01)
         for n in ("sd-14dof", "sd-half", "rpitis-half")]
save(plot_simulations(stops), args.out, "braking.png")
speeds = (30, 90) if args.quick else (30, 60, 90, 120, 150)
runs = 5 if args.quick else 50
fig, ax = plt.subplots(figsize=(5.6, 3.8))
for n in ("sd-14dof", "sd-half", "rpitis-half"):
    system = couple(models[n])
    rms = [ride_batch(system, "C", v / 3.6, runs=runs, duration=5.0 if args.quick else 10.0,
                      dt=0.005)["rms"].mean() for v in speeds]
    ax.plot(speeds, rms, "o-", label=models[n].circuit.name, color=models[n].circuit.colour)
ax.set_xlabel("speed (km/h)")
ax.set_ylabel("RMS heave acceleration (m/s^2)")
ax.set_title("ISO 8608 class C ride (linear model)")
ax.grid(True, alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
save(fig, args.out, "ride.png")
for r in hooks + stops:
    print(f"{r.name}: {r.status}; roll {r.metrics['max_roll_deg']:.2f} deg, pitch "
          f"{r.metrics['max_pitch_deg']:.2f} deg")
