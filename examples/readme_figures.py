"""The pictures of the README's quick tour: RHIS's schematic, and RHIS next to ARB.

Run from the repository: ``python examples/readme_figures.py`` (writes ``docs/images/``).
"""
import sys
from pathlib import Path

from _common import CIRCUITS, model, save

from hydronet.pictures.plots import plot_mode_curves
from hydronet.pictures.schematic import draw_schematic
from hydronet.statics.curves import static_curves
from hydronet.timedomain.damping import damping_curves

quick = "--quick" in sys.argv
out = Path(sys.argv[sys.argv.index("--out") + 1]) if "--out" in sys.argv else \
    CIRCUITS.parent / "docs" / "images"
out.mkdir(parents=True, exist_ok=True)
rhis, arb = model("rhis"), model("arb")
save(draw_schematic(rhis.circuit), out, "rhis-schematic.png")
save(draw_schematic(model("rpitis-half").circuit, values=True), out, "rpitis-schematic.png")
points = 9 if quick else 41
save(plot_mode_curves([static_curves(m, points=points) for m in (arb, rhis)],
                      [damping_curves(m, points=points) for m in (arb, rhis)]),
     out, "rhis-vs-arb.png")
