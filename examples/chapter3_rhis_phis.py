"""Chapter 3: roll- and pitch-resistant HIS (RHIS, PHIS) against SD and ARB.

Schematics, the four mode stiffness and damping curves (figures 3.5, 3.10), the modes of the
7-DOF vehicle (tables 3.3-3.6) and the warp and roll frequency responses.
Run: ``python examples/chapter3_rhis_phis.py [--out DIR]``.
"""
import numpy as np
from _common import arguments, model, save, save_mode_curves

import hydronet
from hydronet.linear.coupler import couple
from hydronet.linear.modal import modal_analysis
from hydronet.linear.response import frequency_response
from hydronet.pictures.plots import plot_frf
from hydronet.pictures.schematic import draw_schematic

args = arguments("chapter3", __doc__)
names = ("sd", "arb", "rhis", "phis")
models = [model(n) for n in names]
for m in models[2:]:
    save(draw_schematic(m.circuit), args.out, f"{m.circuit.name.lower()}-schematic.png")
save_mode_curves(list(models), args.out, args.quick)
f = np.logspace(-1, 1.5, 60 if args.quick else 400)
systems = [couple(m) for m in models]
for inp, out in (("warp", "tyre_load_FL"), ("roll_moment", "roll"), ("pitch_moment", "pitch")):
    save(plot_frf([frequency_response(s, f, [inp], [out]) for s in systems], out, inp),
         args.out, f"frf-{out}-{inp}.png")
for m, s in zip(models, systems):
    k = hydronet.mode_stiffness(m).stiffness
    modes = modal_analysis(s).by_name()
    print(f"{m.circuit.name:5s} roll {k['roll']:8.0f} N m/rad, pitch {k['pitch']:8.0f} N m/rad,"
          f" warp {k['warp']:7.0f} N m/rad; body roll {modes['body roll'].frequency_hz:.2f} Hz")
