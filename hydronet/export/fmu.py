"""Build an FMU (FMI 2.0 or 3.0, co-simulation or model exchange) of a circuit's network.

The model is C source written from hydronet's derivation (:mod:`hydronet.export.cmodel`,
or :mod:`hydronet.export.linear` for the linearised network), with hydronet's FMI
interface (``hydronet/export/c``). The system C compiler builds the platform binary at
export time; the sources go into the FMU's ``sources/`` too, so it can be rebuilt elsewhere.
The FMU needs no Python. The archive is written next to its destination and moved into
place only when complete, so a failed export leaves no file behind.

Stage: export; may import hydronet.design and the stages below.
"""
from __future__ import annotations

import hashlib
import os
import platform
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import uuid
import zipfile
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from hydronet.errors import HydronetError
from hydronet.files import atomic_path, writable_file
from hydronet.export.cmodel import ModelSource
from hydronet.export.description import model_description
from hydronet.export.variables import number

FMI_VERSIONS = (2, 3)
KINDS = ("cs", "me")
C_FILES = ("hn_core.h", "fmi2.c", "fmi3.c")

C_FORMS = {
    "cylinder": "chamber areas in G (both chambers)",
    "strut": "chamber area in G",
    "accumulator": "polytropic gas on its net",
    "valve": "linear, orifice or table law",
    "pipe": "resistance and inertance (a flow state), half its oil on each net; segmented "
            "or distributed: its realisation's nodes, branches and modes",
    "spring": "rate or table",
    "damper": "coefficient or table",
    "bump_stop": "stop law",
    "antiroll_bar": "its strut-space stiffness",
}
"""Every component type that has a C form (``tests/test_export.py`` holds it equal to the
loader's registry)."""

SOLVER_NOTE = ("Co-simulation: the FMU integrates internally with ROS34PW2, an L-stable "
               "Rosenbrock-W method of order 3 with an adaptive step (embedded order-2 error "
               "estimate; Jacobian by differences, refreshed every 10 steps and after a "
               "rejection) that suits stiff hydraulics; parameters solver.relative_tolerance "
               "(default 1e-6) and solver.max_step (default 0: no limit but the "
               "communication step). Over a communication step the inputs change at the rates the master "
               "gives (FMI 2 input derivatives), else at the slope from the previous "
               "communication point (solver.input_extrapolation = 1, the default), else they "
               "are held.")


class ExportError(HydronetError):
    """An export refused: bad input or a missing tool, with what to do."""


@dataclass
class Exported:
    """What an export wrote.

    Attributes
    ----------
    path : Path
        The FMU.
    identifier : str
        Its ``modelIdentifier``.
    variables : int
        Number of its variables.
    states : int
        Number of continuous states.
    compiler : str
        The compiler command used.
    """

    path: Path
    identifier: str
    variables: int
    states: int
    compiler: str


def check_exportable(circuit) -> None:
    """Refuse a circuit with an element that has no C form, naming it.

    Parameters
    ----------
    circuit : Circuit

    Raises
    ------
    ExportError
    """
    for comp in circuit.components.values():
        if comp.type_name not in C_FORMS:
            raise ExportError(f"component {comp.name}: type {comp.type_name!r} has no C form, "
                              "so the circuit cannot be exported; remove it or export a "
                              "circuit without it")


def identifier_of(name: str) -> str:
    """A C identifier from a circuit name (``RPITIS-half`` -> ``RPITIS_half``).

    Parameters
    ----------
    name : str

    Returns
    -------
    str
    """
    ident = re.sub(r"[^A-Za-z0-9_]", "_", name.strip()) or "hydronet"
    return ident if not ident[0].isdigit() else f"hn_{ident}"


def platform_folder(fmi: int) -> tuple[str, str]:
    """The binaries folder name of this platform and the shared library's extension.

    Parameters
    ----------
    fmi : {2, 3}

    Returns
    -------
    (str, str)

    Raises
    ------
    ExportError
        On a platform the FMI standard names no folder for.
    """
    machine = platform.machine().lower()
    arch = {"amd64": "x86_64", "x86_64": "x86_64", "arm64": "aarch64", "aarch64": "aarch64",
            "i386": "x86", "i686": "x86"}.get(machine)
    system = ("linux" if sys.platform.startswith("linux") else
              "darwin" if sys.platform == "darwin" else
              "windows" if sys.platform in ("win32", "cygwin") else None)
    ext = {"linux": ".so", "darwin": ".dylib", "windows": ".dll"}.get(system)
    if arch is None or system is None:
        raise ExportError(f"this platform ({sys.platform}, {machine}) has no FMI binaries "
                          "folder; export the sources on a supported platform")
    if fmi == 3:
        return f"{arch}-{system}", ext
    fmi2 = {("x86_64", "linux"): "linux64", ("x86", "linux"): "linux32",
            ("x86_64", "darwin"): "darwin64", ("x86_64", "windows"): "win64",
            ("x86", "windows"): "win32"}.get((arch, system))
    if fmi2 is None:  # FMI 2.0 names no folder here: the FMI 3 name, as tools use
        fmi2 = f"{arch}-{system}"
    return fmi2, ext


def find_compiler() -> list[str]:
    """The C compiler command: ``$CC``, else ``cc``, ``gcc`` or ``clang`` on the path.

    Returns
    -------
    list of str

    Raises
    ------
    ExportError
        When there is none, with how to install one.
    """
    if os.environ.get("CC"):
        cmd = shlex.split(os.environ["CC"])
        if shutil.which(cmd[0]):
            return cmd
        raise ExportError(f"the C compiler CC={os.environ['CC']!r} is not on the path; fix CC "
                          "or unset it to use cc, gcc or clang")
    for name in ("cc", "gcc", "clang"):
        if shutil.which(name):
            return [name]
    raise ExportError("no C compiler found (cc, gcc or clang), and an FMU's binary is "
                      "compiled at export; install one (Debian/Ubuntu: sudo apt install gcc; "
                      "Fedora: sudo dnf install gcc; macOS: xcode-select --install; Windows: "
                      "MinGW-w64 gcc) or set CC")


def check_destination(path: Path) -> Path:
    """Refuse an FMU path that cannot be written, before any work
    (:func:`hydronet.files.writable_file`).

    Parameters
    ----------
    path : Path
        The FMU to write.

    Returns
    -------
    Path

    Raises
    ------
    HydronetError
    """
    writable_file("--fmu", path, (".fmu",))
    return Path(path)

def build_fmu(source: ModelSource, name: str, description: str, path: Path, fmi: int = 2,
              kind: str = "cs", version: str = "0") -> Exported:
    """Write the FMU of ``source`` to ``path``.

    Parameters
    ----------
    source : ModelSource
        The model's C text and variables.
    name : str
        The model's name (the circuit's).
    description : str
        One line about it.
    path : Path
        The ``.fmu`` to write (replaced only once the new one is complete).
    fmi : {2, 3}
        FMI version.
    kind : {"cs", "me"}
        Co-simulation or model exchange.
    version : str
        hydronet's version, recorded as the generation tool.

    Returns
    -------
    Exported

    Raises
    ------
    ExportError
        For a bad version, kind or path, a missing compiler, or a failed compilation.
    """
    if fmi not in FMI_VERSIONS:
        raise ExportError(f"--fmi {fmi}: unsupported FMI version; use 2 or 3")
    if kind not in KINDS:
        raise ExportError(f"--kind {kind}: unsupported interface; use cs or me")
    path = check_destination(path)
    compiler = find_compiler()
    identifier = identifier_of(name)
    variables = number(source.variables)
    digest = hashlib.sha256((source.text + repr([(v.name, v.vr) for v in variables])
                             + f"{fmi}{kind}").encode()).hexdigest()
    guid = "{" + str(uuid.UUID(digest[:32])) + "}"
    folder, ext = platform_folder(fmi)
    xml = model_description(name, identifier, guid, description, variables, fmi, kind,
                            SOLVER_NOTE, version)
    if fmi == 2:
        tag = "CoSimulation" if kind == "cs" else "ModelExchange"
        xml = re.sub(rf'(<{tag} [^>]*)/>', r'\1>\n    <SourceFiles><File name="fmu.c"/>'
                     rf'</SourceFiles>\n  </{tag}>', xml, count=1)
    with tempfile.TemporaryDirectory(prefix="hydronet-fmu-") as tmp:
        tmp = Path(tmp)
        src = tmp / "sources"
        src.mkdir()
        (src / "model.c").write_text(source.text, encoding="utf-8")
        for f in C_FILES:
            (src / f).write_text(resources.files("hydronet.export").joinpath("c", f)
                                 .read_text(encoding="utf-8"), encoding="utf-8")
        n_states = sum(v.kind == "state" for v in variables)
        (src / "fmu.c").write_text(
            f"/* {name}: FMI {fmi}.0 {'co-simulation' if kind == 'cs' else 'model exchange'}"
            " FMU written by hydronet. Build: cc -shared -fPIC -O2 fmu.c -lm */\n"
            f'#define HN_GUID "{guid}"\n#define HN_CS {1 if kind == "cs" else 0}\n#include "model.c"\n#include "hn_core.h"\n'
            f'#include "fmi{fmi}.c"\n', encoding="utf-8")
        if fmi == 3:
            (src / "buildDescription.xml").write_text(
                '<?xml version="1.0" encoding="UTF-8"?>\n<fmiBuildDescription fmiVersion="3.0">'
                f'\n  <BuildConfiguration modelIdentifier="{identifier}">\n    <SourceFileSet '
                'language="C99">\n      <SourceFile name="fmu.c"/>\n    </SourceFileSet>\n  '
                '</BuildConfiguration>\n</fmiBuildDescription>\n', encoding="utf-8")
        binary = tmp / "binaries" / folder / f"{identifier}{ext}"
        binary.parent.mkdir(parents=True)
        cmd = compiler + ["-shared", "-O2", "-std=c99", "-fvisibility=hidden"] + (
            [] if sys.platform in ("win32", "cygwin") else ["-fPIC"]) + [
            "-o", str(binary), str(src / "fmu.c"), "-lm"]
        try:
            done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        except (OSError, subprocess.TimeoutExpired) as exc:
            raise ExportError(f"the C compiler {compiler[0]} could not run ({exc}); check "
                              "the installation or set CC") from None
        if done.returncode != 0:
            first = (done.stderr.strip().splitlines() or ["no message"])[:3]
            raise RuntimeError(f"the C compiler {compiler[0]} failed on the generated model "
                               f"(a bug in hydronet): {' | '.join(first)}")
        (tmp / "modelDescription.xml").write_text(xml, encoding="utf-8")
        with atomic_path(path) as partial:   # moved into place only when complete
            with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as zf:
                for f in sorted(tmp.rglob("*")):
                    if f.is_file():
                        zf.write(f, f.relative_to(tmp).as_posix())
    return Exported(path, identifier, len(variables), n_states, " ".join(compiler))
