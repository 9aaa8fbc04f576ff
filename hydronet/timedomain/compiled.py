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
    """Whether numba works here and the data kernel has been built on this machine: its build
    record names this numba and Python, the kernel's source as it is now (modification time
    and size, which numba's own cache checks) and numba's cache index, which exists.

    Returns
    -------
    bool
    """
    name, folder = _data_name(), kernel_folder(create=False)
    try:
        record = (folder / f"{name}.ready").read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return False
    if not numba_available():   # a broken install counts as absent
        return False
    expected = _stamp(folder / f"{name}.py")
    if expected is None or record.splitlines()[:1] != expected.splitlines()[:1]:
        return False
    index = record.splitlines()[1:2]
    return bool(index) and Path(index[0]).is_file()


def mark_ready(module) -> None:
    """Record that the data kernel is built (:func:`hydronet.timedomain.build.build` calls it
    once every path is compiled), with where numba keeps its cache index.

    Parameters
    ----------
    module : module
        The data kernel's module, compiled.
    """
    from hydronet.files import write_text
    folder = kernel_folder()
    source = folder / f"{_data_name()}.py"
    stamp = _stamp(source)
    if stamp is None:
        return
    write_text(folder / f"{_data_name()}.ready", stamp + _index_of(module.integrate, folder) + "\n")


def _index_of(dispatcher, folder: Path) -> str:
    """The file where numba indexes a compiled function's cache (numba's cache locator; the
    kernel folder's ``__pycache__`` where numba does not say)."""
    try:
        cache = dispatcher._cache
        return str(Path(cache._cache_path) / cache._index_name)
    except AttributeError:   # another numba: its usual place
        found = sorted((folder / "__pycache__").glob(f"{_data_name()}.integrate-*.nbi"))
        return str(found[0]) if found else ""


def _stamp(source: Path) -> str | None:
    """``numba X, python Y, source mtime size`` on one line, or None where numba's version or
    the source cannot be read."""
    from importlib.metadata import PackageNotFoundError, version
    try:
        stat = source.stat()
        return (f"numba {version('numba')}, python {sys.version.split()[0]}, source "
                f"{stat.st_mtime_ns} {stat.st_size}\n")
    except (PackageNotFoundError, OSError):
        return None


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
    :func:`hydronet.files.cache_folder`, or where that cannot be written (a read-only home) a
    folder of this user's own in the temporary folder (mode 0700, owner checked).

    Parameters
    ----------
    create : bool
        Make the folder if it is missing; without it, the folder in use (the cache folder's
        if it exists, else the temporary one if that exists).

    Returns
    -------
    Path

    Raises
    ------
    HydronetError
        When neither folder can be written (set ``HYDRONET_CACHE`` to a writable one).
    """
    import os
    import tempfile

    from hydronet.files import cache_folder
    folder = cache_folder() / "kernels"
    uid = os.getuid() if hasattr(os, "getuid") else 0
    fallback = Path(tempfile.gettempdir()) / f"hydronet-kernels-{uid}"
    if not create:
        return folder if folder.is_dir() or not fallback.is_dir() else fallback
    try:
        folder.mkdir(parents=True, exist_ok=True)
        if os.access(folder, os.W_OK):
            return folder
    except OSError:
        pass
    try:   # a read-only home: this user's own folder in the temporary one
        fallback.mkdir(mode=0o700, exist_ok=True)
        if (not hasattr(os, "getuid") or fallback.stat().st_uid == uid) and \
                os.access(fallback, os.W_OK):
            return fallback
    except OSError:
        pass
    from hydronet.errors import HydronetError
    raise HydronetError(f"cannot write compiled kernels to {folder} or {fallback}; set "
                        "HYDRONET_CACHE to a writable folder (or use --engine python)")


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
