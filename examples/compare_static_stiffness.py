"""Compare SD, ARB and RHIS: linear mode stiffness, the certificate, and the static curves.

Run from anywhere: ``python examples/compare_static_stiffness.py``; writes
``static-stiffness.png`` and ``static-stiffness.csv`` in the current folder.
"""
from pathlib import Path

import hydronet
from hydronet.pictures.plots import plot_static_curves
from hydronet.statics.curves import static_curves, write_csv

CIRCUITS = Path(__file__).resolve().parent.parent / "circuits"

results = []
for name in ("sd", "arb", "rhis"):
    model = hydronet.SuspensionModel(hydronet.load_circuit(CIRCUITS / f"{name}.toml"))
    k = hydronet.mode_stiffness(model).stiffness
    cert = hydronet.check(model)
    coupled = [f"{a}-{b}" for (a, b) in (p.modes for p in cert.pairs if not p.decoupled)]
    print(f"{model.circuit.name:5s} roll {k['roll']:9.0f} N m/rad  warp {k['warp']:8.0f} N m/rad"
          f"  coupled: {', '.join(coupled) or 'nothing'}")
    results.append(static_curves(model, points=21))

write_csv(results, "static-stiffness.csv")
plot_static_curves(results, "static-stiffness.png")
print("wrote static-stiffness.png and static-stiffness.csv")
