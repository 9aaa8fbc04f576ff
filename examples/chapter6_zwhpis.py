"""Chapter 6: the zero-warp hydro-pneumatic interconnected suspension (ZWHPIS).

Its schematic and mode curves against SD and ARB (figures 6.2, 6.3), and the tyre loads under
a slow 0.2 Hz warp input (figure 6.8) and over a speed bump (section 6.5.1), simulated on the
14-DOF vehicle.
Run: ``python examples/chapter6_zwhpis.py [--out DIR] [--quick]``.
"""
from _common import arguments, model, save, save_mode_curves

from hydronet.pictures.plots import plot_simulations
from hydronet.pictures.schematic import draw_schematic
from hydronet.ride.roads import bump
from hydronet.timedomain.simulate import profile, simulate, straight, warp_sine

args = arguments("chapter6", __doc__)
names = ("sd", "arb", "zwhpis")
models = {n: model(n, "suv-14dof") for n in names}
save(draw_schematic(models["zwhpis"].circuit), args.out, "zwhpis-schematic.png")
save_mode_curves(list(models.values()), args.out, args.quick)
duration = 3.0 if args.quick else 7.0
warp = [simulate(m, straight(), warp_sine(0.2, 0.05), speed=1.0, duration=duration, dt=0.01)
        for m in models.values()]
save(plot_simulations(warp), args.out, "warp-0.2Hz.png")
bumps = [simulate(m, straight(), profile(bump(0.08, 0.5, start=2.0, side="both")),
                  speed=5.0, duration=1.5 if args.quick else 3.0, dt=0.005)
         for m in models.values()]
save(plot_simulations(bumps), args.out, "speed-bump.png")
for r in warp:
    print(f"{r.name}: tyre load variation under 0.2 Hz warp "
          f"{r.metrics['max_tyre_load_variation']:.0f} N")
