"""The ``hydronet edit`` verb: the circuit editor in the browser (the ``edit`` extra).

Stage: cli; may import every stage.
"""
from __future__ import annotations

from pathlib import Path

from hydronet.cli.common import command
from hydronet.errors import CircuitFileError, HydronetError

INSTALL = ("hydronet edit needs the edit extra (Panel and panel-reactflow): "
           "pip install -e \".[edit]\" in a source checkout, or pip install 'hydronet[edit]'")


def _opened(circuit: str | None) -> tuple[str | None, str, str]:
    """The text to open, its file, and why it cannot be drawn ("" when it can)."""
    from hydronet.circuit.library import resolve
    from hydronet.editor.document import CircuitDocument, template_text
    from hydronet.files import read_text

    if circuit is None:
        text, where = template_text("empty corner set")
        return text, where, ""
    path = Path(circuit)
    if path.suffix == ".toml" and not path.exists():
        if not path.parent.resolve().is_dir():
            raise HydronetError(f"{circuit}: its folder does not exist; create it first")
        text, _ = template_text("empty corner set")
        return text, str(path), ""
    path = resolve(circuit) if path.suffix != ".toml" else path
    text = read_text(path)
    try:
        CircuitDocument(text, str(path))
    except CircuitFileError as exc:
        return None, str(path), "; ".join(exc.lines())
    return text, str(path), ""


def cmd_edit(args) -> int:
    try:
        import panel  # noqa: F401
        import panel_reactflow  # noqa: F401
    except ImportError:
        raise HydronetError(INSTALL) from None
    from hydronet.editor.app import Editor
    from hydronet.editor.live import Workers
    from hydronet.editor.server import editor_files, free_port, serve

    root = Path.cwd()
    text, where, error = _opened(args.file)
    target, allowed = editor_files(args.file, args.out, root)
    port = free_port(args.port)
    if error:
        print(f"error: {error}  (the editor shows it; the file is not written until you "
              "save)", flush=True)
    elif text is not None:
        from hydronet.editor.document import CircuitDocument
        problems = CircuitDocument(text, where).problems()
        for p in problems[:5]:
            print(f"note: {p.format(where)}", flush=True)
    import signal

    def stop(*_):
        raise KeyboardInterrupt
    signal.signal(signal.SIGTERM, stop)  # a kill stops the editor as Ctrl+C does
    workers = Workers()
    if text is not None:
        workers.warm(text, where)

    def page():
        return Editor(target, root, allowed, workers, text, where, error).view()

    try:
        serve(page, port, not args.no_browser,
              announce=lambda line: print(line + f"\nSave writes {target}", flush=True))
    except KeyboardInterrupt:
        print("hydronet edit: stopped", flush=True)
    finally:
        workers.close()
    return 0


def add_commands(sub) -> None:
    """Add this group's commands to the ``hydronet`` subparsers."""
    p = command(sub, "edit", "draw and edit a circuit in the browser, with a live decoupling "
                "certificate (local web app on 127.0.0.1 behind an access token; the edit "
                "extra)")
    p.add_argument("file", nargs="?", metavar="CIRCUIT", help="circuit file to edit (a new "
                   ".toml path starts from an empty corner set), or a shipped circuit's name "
                   "(saved as NAME.toml here); none: an empty corner set saved as "
                   "new-circuit.toml")
    p.add_argument("--port", type=int, default=5006, metavar="N",
                   help="port on 127.0.0.1 (0: any free port)")
    p.add_argument("--no-browser", action="store_true", help="print the URL, do not open a "
                   "browser")
    p.add_argument("--out", metavar="FILE.toml", help="the file Save writes (default: the "
                   "circuit file itself)")
    p.set_defaults(func=cmd_edit)
