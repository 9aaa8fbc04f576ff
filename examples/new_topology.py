"""Author a topology of your own, let the check classify it, and draw it.

Run: ``python examples/new_topology.py [--out DIR]``; writes its schematic there.
Write a topology of your own in Python (no file needed) and let the check classify it.

A front-axle-only roll circuit: two double-acting cylinders cross-connected across the front
axle. Like a front anti-roll bar, it stiffens roll and warp and couples them.
"""
from pathlib import Path

import hydronet

CIRCUIT = """
[suspension]
name = "front roll HIS"
vehicle = "suv-7dof"
[components.springs]
type = "spring"
corners = ["FL", "FR", "RL", "RR"]
rate = 40e3
[components.cyl_FL]
type = "cylinder"
corner = "FL"
bore = 0.032
rod = 0.014
[components.cyl_FR]
type = "cylinder"
corner = "FR"
bore = 0.032
rod = 0.014
[components.acc_A]
type = "accumulator"
volume = 3.2e-4
precharge = 1e6
working_pressure = 2e6
gamma = 1.4
[components.acc_B]
type = "accumulator"
volume = 3.2e-4
precharge = 1e6
working_pressure = 2e6
gamma = 1.4
[nets]
A = ["cyl_FL.top", "cyl_FR.bottom", "acc_A.port"]
B = ["cyl_FR.top", "cyl_FL.bottom", "acc_B.port"]
[expect]
stiffens = ["roll", "warp"]
coupled = ["roll-warp", "bounce-pitch"]
unchanged = []
"""

circuit = hydronet.parse_circuit(CIRCUIT, "front-roll.toml",
                                 folder=Path(__file__).resolve().parent)
result = hydronet.check(circuit)
print(result.report().split("stiffness coupling by pair")[1])
assert result.passed

# the same file, drawn: a schematic any reader of hydraulic diagrams can follow
import sys  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import arguments, save  # noqa: E402

from hydronet.pictures.schematic import draw_schematic  # noqa: E402

args = arguments("new_topology", __doc__)
save(draw_schematic(circuit), args.out, "front-roll-schematic.png")
