"""The compiled engine's state on this machine: whether numba is there, whether the data kernel
is built, which engine ``auto`` means, and the cache of compiled kernel modules (their
sources in :func:`kernel_folder`, numba's compiled code beside them; a damaged file is
rebuilt).

Stage: timedomain; may import hydronet.ride and the stages below.
"""
from __future__ import annotations

import hashlib
import importlib.util
import sys
from pathlib import Path


def numba_available() -> bool:
    """True when the optional ``fast`` extra (numba) imports (a broken install counts as
    absent, so ``auto`` falls back to plain Python).

    Returns
    -------
    bool
        Whether numba is installed and imports.
    """
    if importlib.util.find_spec("numba") is None:
        return False
    try:
        import numba  # noqa: F401
    except Exception:  # noqa: BLE001 - any failure to import means no accelerator
        return False
    return True


def resolve_engine(engine: str) -> str:
    """The engine ``engine`` names: ``auto`` is ``numba`` when numba is installed and the data
    kernel is built (:func:`compiled_ready`), else ``python`` (so that no single run waits for
    a compilation).

    Parameters
    ----------
    engine : {"auto", "numba", "generated", "python"}

    Returns
    -------
    str

    Raises
    ------
    ValueError
        For an unknown engine.
    """
    if engine == "auto":
        return "numba" if compiled_ready() else "python"
    if engine not in ("numba", "generated", "python"):
        raise ValueError(f"unknown engine {engine!r}; use auto, numba, generated or python")
    return engine


def data_module():
    """The data kernel's module, shared by every topology (numba compiles each function at its
    first call, or loads it from its cache; :func:`hydronet.timedomain.build.build` compiles
    them all with progress shown).

    Returns
    -------
    module
    """
    return _load(_data_source(), "numba", "the compiled engine for every topology")


def compiled_ready() -> bool:
    """Whether numba is installed and the data kernel has been built on this machine (its
    stamp matches this numba and Python, and numba's cache index is present).

    Returns
    -------
    bool
    """
    if importlib.util.find_spec("numba") is None:
        return False
    name, folder = _data_name(), kernel_folder(create=False)
    try:
        stamp = (folder / f"{name}.ready").read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return False
    return stamp == _stamp() and any((folder / "__pycache__").glob(f"{name}.integrate-*.nbi"))


def mark_ready() -> None:
    """Record that the data kernel is built (:func:`hydronet.timedomain.build.build` calls it
    once every path is compiled)."""
    from hydronet.files import write_text
    write_text(kernel_folder() / f"{_data_name()}.ready", _stamp())


def _stamp() -> str:
    from importlib.metadata import version
    return f"numba {version('numba')}, python {sys.version.split()[0]}\n"


_DATA_TEXT: list[str] = []


def _data_source() -> str:
    if not _DATA_TEXT:
        from hydronet.timedomain.datakernel import source as data_text
        _DATA_TEXT.append(data_text())
    return _DATA_TEXT[0]


def _data_name() -> str:
    return _module_name(_data_source())


def _module_name(text: str) -> str:
    return f"hydronet_kernel_{hashlib.sha1(text.encode()).hexdigest()[:16]}"


def kernel_folder(create: bool = True) -> Path:
    """The folder of the compiled kernels' sources and numba's cache of them: ``kernels`` in
    :func:`hydronet.files.cache_folder`, or the temporary folder where that cannot be made
    (a read-only home).

    Parameters
    ----------
    create : bool
        Make the folder if it is missing; without it, the folder in use (the cache folder's
        if it exists, else the temporary one if that exists).

    Returns
    -------
    Path
    """
    import tempfile

    from hydronet.files import cache_folder
    folder = cache_folder() / "kernels"
    fallback = Path(tempfile.gettempdir()) / "hydronet-kernels"
    if not create:
        return folder if folder.is_dir() or not fallback.is_dir() else fallback
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:  # a read-only home: compile in the temporary folder instead
        folder = fallback
        folder.mkdir(parents=True, exist_ok=True)
    return folder


def _load(text: str, engine: str, what: str = "the numba kernel of this topology"):
    """Import the generated module; numba kernels live in a cache folder keyed by the text,
    so their compiled code is reused across runs and designs of one topology (and, for the
    data kernel, of every topology)."""
    name = _module_name(text)
    if name in sys.modules:  # designs of one topology share their kernel
        return sys.modules[name]
    if engine == "python":   # plain Python: no compilation, no files
        import types
        module = types.ModuleType(name)
        exec(compile(text, f"<{name}>", "exec"), module.__dict__)
        sys.modules[name] = module
        return module
    from hydronet.files import write_text
    folder = kernel_folder()
    path = folder / f"{name}.py"
    if not _holds(path, text):  # missing, truncated or altered: write it anew
        if sys.stderr.isatty():
            print(f"hydronet: compiling {what} (once; cached in {folder})", file=sys.stderr)
        write_text(path, text)
    try:
        return _import(name, path)
    except Exception:  # noqa: BLE001 - a damaged compiled cache: drop it and compile anew
        sys.modules.pop(name, None)
        for stale in (folder / "__pycache__").glob(f"{name}*"):
            stale.unlink(missing_ok=True)
        write_text(path, text)
        return _import(name, path)


def _holds(path: Path, text: str) -> bool:
    """Whether the cached kernel source at ``path`` is exactly ``text``."""
    try:
        return path.read_text(encoding="utf-8") == text
    except (OSError, UnicodeDecodeError):
        return False


def _import(name: str, path: Path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # numba's cache rebuilds the module's environment by name
    spec.loader.exec_module(module)
    return module
