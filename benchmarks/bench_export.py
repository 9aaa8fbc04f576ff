"""FMU export benchmark (issue 24).

Run: ``python benchmarks/bench_export.py``. Prints figures; the aims are every shipped circuit
exported in <= 10 s (each export in a fresh process, imports, derivation and compilation
included) and the RPITIS-half FMU running a 10 s rig input at >= 1,000x real time inside
FMPy. FMPy's own overhead is measured beside it: the same calls on the ARB circuit's FMU,
which has no states (its model is a few multiplications), cost what FMPy and ctypes cost;
and the FMU's own time is measured by a small C master (dlopen, setReal, doStep, getReal)
with no Python in the loop.
"""
from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

DURATION = 10.0


def export_times(folder: Path) -> dict[str, float]:
    """Wall time of ``hydronet export NAME --fmu`` per shipped circuit, fresh processes."""
    out = {}
    for path in sorted((ROOT / "circuits").glob("*.toml")):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "hydronet", "export", str(path), "--fmu",
                        str(folder / f"{path.stem}.fmu")], check=True, capture_output=True)
        out[path.stem] = time.perf_counter() - t0
    return out


def rig_inputs(motion, step: float):
    """FMPy's input table: time and the eight strut inputs at every step."""
    from hydronet.circuit.components import CORNERS
    t = np.arange(0.0, DURATION + step / 2, step)
    x, v = motion.displacement(t), motion.velocity(t)
    names = [f"{c}.displacement" for c in CORNERS] + [f"{c}.velocity" for c in CORNERS]
    table = np.zeros(t.size, dtype=[("time", float)] + [(n, float) for n in names])
    table["time"] = t
    for k, n in enumerate(names):
        table[n] = (x if k < 4 else v)[:, k % 4]
    return table


def simulate_seconds(path: Path, table, step: float, repeat: int = 5) -> float:
    """Best wall time of ``fmpy.simulate_fmu`` over the 10 s input (co-simulation, the
    communication step ``step``; the FMU extrapolates the inputs over a step)."""
    import fmpy
    best = np.inf
    unzipped = fmpy.extract(str(path))
    md = fmpy.read_model_description(str(path))
    for _ in range(repeat):
        t0 = time.perf_counter()
        fmpy.simulate_fmu(unzipped, model_description=md, stop_time=DURATION, step_size=step,
                          output_interval=step, input=table, output=["FL.force"])
        best = min(best, time.perf_counter() - t0)
    return best


def loop_seconds(path: Path, motion, step: float, repeat: int = 5) -> float:
    """Best wall time of a bare loop over FMPy's FMU2Slave (set inputs, doStep, get one
    output): the least a Python master can spend."""
    from hydronet.export.drive import FmuRunner
    best = np.inf
    t = np.arange(0.0, DURATION, step)
    u = np.hstack([motion.displacement(t), motion.velocity(t)])
    for _ in range(repeat):
        runner = FmuRunner(path)
        runner.start()
        refs_in = runner.refs([f"{c}.{q}" for q in ("displacement", "velocity")
                               for c in ("FL", "FR", "RL", "RR")])
        ref_out = runner.refs(["FL.force"])
        f = runner.fmu
        t0 = time.perf_counter()
        for k in range(t.size):
            f.setReal(refs_in, list(u[k]))
            f.doStep(currentCommunicationPoint=float(t[k]), communicationStepSize=step)
            f.getReal(ref_out)
        best = min(best, time.perf_counter() - t0)
        runner.close()
    return best


C_MASTER = r"""
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
typedef void *(*inst_t)(const char *, int, const char *, const char *, const void *, int, int);
typedef int (*call_t)(void *);
typedef int (*setup_t)(void *, int, double, double, int, double);
typedef int (*real_t)(void *, const unsigned *, size_t, double *);
typedef int (*step_t)(void *, double, double, int);
static void logger(void *e, const char *i, int s, const char *c, const char *m, ...) { (void)e; (void)i; (void)s; (void)c; puts(m); }
int main(int argc, char **argv) {
    void *lib = dlopen(argv[1], RTLD_NOW);
    struct { void *l, *a, *f, *s, *e; } cb = {(void *)logger, 0, 0, 0, 0};
    inst_t inst = (inst_t)dlsym(lib, "fmi2Instantiate");
    setup_t setup = (setup_t)dlsym(lib, "fmi2SetupExperiment");
    call_t enter = (call_t)dlsym(lib, "fmi2EnterInitializationMode"), leave = (call_t)dlsym(lib, "fmi2ExitInitializationMode");
    real_t set = (real_t)dlsym(lib, "fmi2SetReal"), get = (real_t)dlsym(lib, "fmi2GetReal");
    step_t step = (step_t)dlsym(lib, "fmi2DoStep");
    unsigned in[8], out[1];
    double h = atof(argv[3]), w = 2 * M_PI, best = 1e9, sink = 0;
    int i, k, r, n = (int)(10.0 / h + 0.5);
    for (i = 0; i < 8; i++) in[i] = (unsigned)atoi(argv[4 + i]);
    out[0] = (unsigned)atoi(argv[12]);
    for (r = 0; r < 15; r++) {
        void *c = inst("bench", 1, argv[2], "", &cb, 0, 0);
        struct timespec t0, t1;
        setup(c, 0, 0, 0, 0, 0); enter(c); leave(c);
        clock_gettime(CLOCK_MONOTONIC, &t0);
        for (k = 0; k < n; k++) {
            double t = k * h, u[8], f;
            for (i = 0; i < 4; i++) {
                double side = (i % 2 == 0) ? 1.0 : -1.0;
                u[i] = side * 0.015 * (1 - cos(w * t));
                u[4 + i] = side * 0.015 * w * sin(w * t);
            }
            set(c, in, 8, u);
            step(c, t, h, 1);
            get(c, out, 1, &f);
            sink += f;
        }
        clock_gettime(CLOCK_MONOTONIC, &t1);
        if ((t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec) < best)
            best = (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec);
    }
    printf("%.9f %g\n", best, sink);
    return 0;
}
"""


def c_master_seconds(path: Path, step: float, folder: Path) -> float:
    """The FMU's own time for the 10 s rig: a C master (dlopen, setReal, doStep, getReal),
    best of fifteen; no Python in the loop."""
    import shutil
    import zipfile
    import fmpy
    cc = shutil.which("cc") or shutil.which("gcc")
    src = folder / "master.c"
    exe = folder / "master"
    if not exe.exists():
        src.write_text(C_MASTER)
        subprocess.run([cc, "-O2", "-o", str(exe), str(src), "-ldl", "-lm"], check=True)
    md = fmpy.read_model_description(str(path))
    unpacked = folder / path.stem
    with zipfile.ZipFile(path) as zf:
        zf.extractall(unpacked)
    lib = next((unpacked / "binaries").rglob("*.so"))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    refs = [str(vr[f"{c}.{q}"]) for q in ("displacement", "velocity") for c in ("FL", "FR", "RL", "RR")]
    out = subprocess.run([str(exe), str(lib), md.guid, repr(step), *refs, str(vr["FL.force"])],
                         check=True, capture_output=True, text=True).stdout.split()
    return float(out[0])


def main() -> None:
    from hydronet.timedomain.rig import strut_motion
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        times = export_times(folder)
        print("export of every shipped circuit (hydronet export NAME --fmu, FMI 2 CS, fresh "
              "process: imports, derivation, C generation and compilation)")
        for name, s in times.items():
            print(f"  {name:20s} {s:5.2f} s")
        print(f"  slowest {max(times.values()):.2f} s, median {statistics.median(times.values()):.2f} "
              "s (aim <= 10 s)")
        motion = strut_motion("roll", 0.03, 1.0)
        rp, arb = folder / "rpitis-half.fmu", folder / "arb.fmu"
        print(f"RPITIS-half FMU, a {DURATION:g} s roll rig input (30 mm at 1 Hz) inside FMPy, "
              "co-simulation (internal ROS34PW2 at rtol 1e-6, inputs extrapolated over a step):")
        from hydronet.circuit.loader import load_circuit
        from hydronet.export.drive import fmu_rig
        from hydronet.statics.model import SuspensionModel
        from hydronet.timedomain.rig import run_rig
        ref = run_rig(SuspensionModel(load_circuit(ROOT / "circuits" / "rpitis-half.toml")),
                      motion, 4.0, dt=0.1, rtol=1e-10)
        for step in (1e-3, 1e-2, 1e-1):
            r = fmu_rig(rp, motion, 4.0, dt=0.1, step=step, input_derivatives=False)
            error = np.abs(r.force - ref.force).max() / np.abs(ref.force).max()
            print(f"  accuracy at {step * 1e3:3.0f} ms communication steps: strut forces within "
                  f"{error:.1e} of their peak against hydronet's rig (aim 1e-3)")
        for step in (1e-3, 1e-2, 1e-1):
            table = rig_inputs(motion, step)
            s_rp = simulate_seconds(rp, table, step)
            s_arb = simulate_seconds(arb, table, step)
            print(f"  simulate_fmu, communication step {step * 1e3:5.0f} ms: {s_rp * 1e3:7.1f} ms "
                  f"= {DURATION / s_rp:7.0f}x real time; FMPy's own overhead (the same call "
                  f"on the stateless ARB FMU) {s_arb * 1e3:7.1f} ms")
        for step in (1e-3, 1e-2, 1e-1):
            s_c = c_master_seconds(rp, step, folder)
            print(f"  the FMU itself (a C master: setReal, doStep, getReal), step {step * 1e3:3.0f} "
                  f"ms: {s_c * 1e3:7.2f} ms = {DURATION / s_c:8.0f}x real time (aim 1,000x)")
        for step in (1e-3, 1e-2):
            s_rp = loop_seconds(rp, motion, step)
            s_arb = loop_seconds(arb, motion, step)
            print(f"  bare FMPy loop (setReal, doStep, getReal), step {step * 1e3:3.0f} ms: "
                  f"{s_rp * 1e3:7.1f} ms = {DURATION / s_rp:7.0f}x real time; the same loop on "
                  f"ARB {s_arb * 1e3:6.1f} ms (FMPy and ctypes)")


if __name__ == "__main__":
    main()
