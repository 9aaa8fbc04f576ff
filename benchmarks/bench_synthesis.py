"""Synthesis benchmark (issue 5): classify every topology of two cylinder spaces.

Run: ``python benchmarks/bench_synthesis.py``. Prints raw assignments, classes up to
relabelling and up to symmetry, wall time and classes per second for 4 double-acting
cylinders in at most 2 circuits (aim: under 0.1 s) and 8 double-acting cylinders in at most
4 circuits (4^16 raw; aim: minutes on this 2-core machine), with the number of matches of
the thesis's specifications.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from hydronet.design.synthesis import Spec, synthesize  # noqa: E402
from hydronet.design.topology import ChamberSpace, CylinderSet  # noqa: E402

FOUR = "double:FL,FR,RL,RR"
CASES = [
    ("4 double-acting cylinders, <= 2 circuits, roll only (RHIS)", [FOUR], 2,
     "roll=stiff,bounce=unchanged,pitch=unchanged,warp=unchanged,decoupled"),
    ("8 double-acting cylinders, <= 4 circuits, roll and pitch (RPITIS)", [FOUR, FOUR], 4,
     "roll=stiff,pitch=stiff,bounce=unchanged,warp=unchanged,decoupled"),
]


def main() -> None:
    for title, sets, circuits, want in CASES:
        space = ChamberSpace([CylinderSet.parse(s) for s in sets])
        best, result = float("inf"), None
        for _ in range(3 if space.size <= 8 else 1):
            t = time.perf_counter()
            result = synthesize(space, circuits, Spec.parse(want))
            best = min(best, time.perf_counter() - t)
        print(f"{title}: {result.raw:,} raw, {result.relabelled:,} up to relabelling, "
              f"{result.classes:,} classes up to symmetry in {best:.3f} s "
              f"({result.classes / best:,.0f} classes per second, "
              f"{result.relabelled / best:,.0f} assignments per second); "
              f"{len(result.found)} match {want}")


if __name__ == "__main__":
    main()
