"""Lumped, segmented and distributed lines side by side: the roll response of RHIS with its
lines (circuits/rhis-lines.toml, assumed line lengths) from 0.1 to 50 Hz.

Top: the roll angle per unit roll moment with each pipe model (the distributed one exact: its
four-pole matrix). Bottom: each model's difference from the exact response, with the
distributed pipe's own time-domain form (its modes, without the exact correction).
Run: ``python examples/pipe_models.py [--out DIR] [--quick]``; writes ``pipe-models.png``.
"""
import dataclasses

import matplotlib.pyplot as plt
import numpy as np
from _common import arguments, model, save

from hydronet.circuit.parameters import with_pipe_model
from hydronet.linear.coupler import couple
from hydronet.linear.response import frequency_response
from hydronet.statics.model import SuspensionModel

args = arguments("pipes", __doc__)
circuit = model("rhis-lines").circuit
f = np.geomspace(0.1, 50.0, 80 if args.quick else 400)
systems = {m: couple(SuspensionModel(with_pipe_model(circuit, m)))
           for m in ("lumped", "segments", "distributed")}
systems["distributed, time-domain modes"] = dataclasses.replace(systems["distributed"], lines=[])
h = {m: frequency_response(s, f, ["roll_moment"], ["roll"]).H[:, 0, 0]
     for m, s in systems.items()}
styles = {"lumped": dict(color="#7f7f7f", ls="--"), "segments": dict(color="#1f77b4", ls=":"),
          "distributed": dict(color=circuit.colour, ls="-"),
          "distributed, time-domain modes": dict(color=circuit.colour, ls="-.")}
fig, (top, bottom) = plt.subplots(2, 1, figsize=(7.5, 6.5), sharex=True,
                                  constrained_layout=True)
for m in ("lumped", "segments", "distributed"):
    top.loglog(f, np.degrees(np.abs(h[m])) * 1e3, lw=1.6, label=m, **styles[m])
top.set_ylabel("roll angle per roll moment (deg/kN m)")
top.set_title("RHIS with its lines: roll response, each pipe model", fontsize=10)
top.legend(fontsize=8)
for m in ("lumped", "segments", "distributed, time-domain modes"):
    diff = 100 * np.abs(h[m] / h["distributed"] - 1)
    bottom.loglog(f, np.maximum(diff, 1e-7), lw=1.6, label=m, **styles[m])
    k = int(np.argmax(diff))
    print(f"{m}: largest difference from the exact response {diff[k]:.3g} % at {f[k]:.3g} Hz")
bottom.set_ylabel("difference from the exact line (%)")
bottom.set_xlabel("frequency (Hz)")
bottom.legend(fontsize=8)
for ax in (top, bottom):
    ax.grid(True, which="both", alpha=0.3)
save(fig, args.out, "pipe-models.png")
