"""Chapter 7: the four-post rig's warp tests (eqs 7.1-7.4) in simulation.

Slow sine and cosine axle articulation (0.2 Hz, 50 mm) and the 2.5 Hz impulses, on SD, ARB,
ZWHPIS and RPITIS-half: tyre loads and body motion.
Run: ``python examples/chapter7_four_post.py [--out DIR] [--quick]``.
"""
from _common import arguments, model, save

from hydronet.pictures.plots import plot_simulations
from hydronet.timedomain.simulate import four_post, simulate, straight

args = arguments("chapter7", __doc__)
configs = [("sd", "suv-14dof"), ("arb", "suv-14dof"), ("zwhpis", "suv-14dof"),
           ("rpitis-half", None)]
equations = ("7.1", "7.3") if args.quick else ("7.1", "7.2", "7.3", "7.4")
for eq in equations:
    duration = 1.0 if args.quick else (6.0 if eq in ("7.1", "7.2") else 2.0)
    runs = [simulate(model(n, v), straight(), four_post(eq), speed=0.5, duration=duration,
                     dt=0.01) for n, v in configs[:2 if args.quick else 4]]
    save(plot_simulations(runs), args.out, f"four-post-eq{eq}.png")
    for r in runs:
        print(f"eq {eq} {r.name}: tyre load variation {r.metrics['max_tyre_load_variation']:.0f}"
              f" N, peak roll {r.metrics['max_roll_deg']:.2f} deg")
