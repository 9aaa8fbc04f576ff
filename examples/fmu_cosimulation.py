"""The RPITIS-half network as an FMU, checked against hydronet itself.

Exports the circuit as an FMI 2.0 co-simulation FMU, drives it with hydronet's roll rig
through FMPy beside hydronet's own rig, then runs the NHTSA fishhook with the FMU as the
suspension of hydronet's 14-DOF vehicle (strut motion and force exchanged every 1 ms) beside
``hydronet simulate``. Needs FMPy (the fmu extra) and a C compiler.
Run: ``python examples/fmu_cosimulation.py [--out DIR] [--quick]``.
"""
import matplotlib.pyplot as plt
import numpy as np
from _common import arguments, model, save

from hydronet.export.cmodel import network_source
from hydronet.export.cosim import cosimulate
from hydronet.export.drive import fmu_rig
from hydronet.export.fmu import build_fmu
from hydronet.timedomain.rig import run_rig, strut_motion
from hydronet.timedomain.simulate import fishhook, simulate

args = arguments("fmu", __doc__)
m = model("rpitis-half")
fmu = build_fmu(network_source(m), m.circuit.name, "RPITIS-half network", args.out /
                "rpitis-half.fmu", fmi=2, kind="cs").path
print(f"wrote {fmu}")

motion = strut_motion("roll", 0.03, 1.0)
rig_time = 1.0 if args.quick else 3.0
ours = run_rig(m, motion, rig_time, rtol=1e-10)
theirs = fmu_rig(fmu, motion, rig_time)
rig_error = np.abs(theirs.force - ours.force).max() / np.abs(ours.force).max()

run_time = 2.0 if args.quick else 6.0
reference = simulate(m, fishhook(), speed=60 / 3.6, duration=run_time)
co = cosimulate(fmu, m, fishhook(), 60 / 3.6, run_time)
peak_ref = np.degrees(np.abs(reference.states[:, 8]).max())
peak_co = np.degrees(np.abs(co.roll).max())

colour = m.circuit.colour
fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6.5), constrained_layout=True)
top.plot(ours.time, ours.force[:, 0] / 1e3, color=colour, lw=2.5, alpha=0.5,
         label="hydronet rig (LSODA)")
top.plot(theirs.time, theirs.force[:, 0] / 1e3, color="k", lw=1, ls="--",
         label="FMU through FMPy (1 ms steps)")
top.set(xlabel="time (s)", ylabel="FL strut force change (kN)",
        title=f"Roll rig, 30 mm at 1 Hz: largest difference {rig_error:.1e} of the peak")
top.set_ylim(top.get_ylim()[0], 1.45 * top.get_ylim()[1])   # room for the legend
top.legend(loc="upper left", ncol=2)
bottom.plot(reference.time, np.degrees(reference.states[:, 8]), color=colour, lw=2.5,
            alpha=0.5, label=f"hydronet simulate (peak {peak_ref:.3f} deg)")
bottom.plot(co.time, np.degrees(co.roll), color="k", lw=1, ls="--",
            label=f"14-DOF body + FMU, co-simulated (peak {peak_co:.3f} deg)")
bottom.set(xlabel="time (s)", ylabel="body roll angle (deg)",
           title="NHTSA fishhook at 60 km/h, RPITIS-half")
low, high = bottom.get_ylim()
bottom.set_ylim(low, high + 0.45 * (high - low))
bottom.legend(loc="upper right")
save(fig, args.out, "fmu-cosimulation.png")
print(f"roll rig: FMU against hydronet, largest force difference {rig_error:.2e} of the peak")
print(f"fishhook: peak roll {peak_co:.4f} deg co-simulated, {peak_ref:.4f} deg simulate "
      f"({100 * (peak_co - peak_ref) / peak_ref:+.3f} %)")
