"""Serving the editor: on 127.0.0.1 only, behind a random access token.

``hydronet edit`` prints a URL with a token (``http://127.0.0.1:PORT/?token=...``). A
request that carries neither the token nor the cookie the first good request sets is
refused (HTTP 403), the page and its websocket alike, so another user of the machine, or a
web page in the browser trying to reach localhost, cannot drive the editor. Everything the
page loads comes from the installed packages (Bokeh, Panel, panel-reactflow); nothing is
fetched from the internet.

Stage: editor; may import the stages below.
"""
from __future__ import annotations

import errno
import hashlib
import hmac
import secrets
import socket
from pathlib import Path

from hydronet.errors import HydronetError

ADDRESS = "127.0.0.1"
"""The only address the editor listens on."""

COOKIE = "hydronet_edit_{port}"
"""The session cookie's name: one per port (cookies are not kept apart by port)."""

REFUSED = "/hydronet-token-required"


def free_port(port: int) -> int:
    """The port to serve on: ``port`` if it is free, any free port for 0.

    Parameters
    ----------
    port : int
        0 to 65535.

    Returns
    -------
    int

    Raises
    ------
    HydronetError
        When the port is out of range or in use.
    """
    if not 0 <= port <= 65535:
        raise HydronetError(f"--port {port}: give a port from 1 to 65535, or 0 for any free one")
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        try:
            s.bind((ADDRESS, port))
        except OSError as exc:
            if exc.errno in (errno.EADDRINUSE, errno.EACCES):
                raise HydronetError(f"--port {port}: {ADDRESS}:{port} is "
                                    + ("in use" if exc.errno == errno.EADDRINUSE else
                                       "not allowed")
                                    + "; choose another with --port N (0: any free port)") \
                    from None
            raise
        return s.getsockname()[1]


def token_auth(token: str, port: int):
    """A Bokeh auth provider that admits the token (in the URL) or its cookie only.

    The cookie holds a keyed hash of the token, not the token, and is named after the
    port, so that another service on 127.0.0.1 (which the browser also sends it to) learns
    nothing it could put in a URL, and two editors do not overwrite each other's cookie.

    Parameters
    ----------
    token : str
    port : int

    Returns
    -------
    bokeh.server.auth_provider.AuthProvider
    """
    from bokeh.server.auth_provider import AuthProvider
    from tornado.web import RequestHandler

    name = COOKIE.format(port=port)
    session = hmac.new(token.encode(), b"hydronet edit session", hashlib.sha256).hexdigest()

    def admitted(handler) -> str | None:
        cookie = handler.get_cookie(name) or ""
        if hmac.compare_digest(cookie.encode(), session.encode()):
            return "editor"
        given = handler.get_argument("token", None) or ""
        if not hmac.compare_digest(given.encode(), token.encode()):
            return None
        try:
            handler.set_cookie(name, session, httponly=True, samesite="Strict")
        except Exception:  # noqa: BLE001 - a websocket upgrade cannot set cookies
            pass
        return "editor"

    class Refused(RequestHandler):
        def get(self):
            self.set_status(403)
            self.finish("hydronet edit: this page needs its access token; open the URL "
                        "that hydronet edit printed")

    class TokenAuth(AuthProvider):
        @property
        def get_user(self):
            return admitted

        @property
        def login_url(self):
            return REFUSED

        @property
        def login_handler(self):
            return Refused

    return TokenAuth()


def serve(make_page, port: int, open_browser: bool, token: str | None = None,
          announce=print) -> None:
    """Serve the editor until interrupted.

    Parameters
    ----------
    make_page : callable
        Returns a new page (a Panel viewable) for each browser session.
    port : int
        0 for any free port.
    open_browser : bool
        Open the URL in the default browser.
    token : str, optional
        The access token (a new random one by default).
    announce : callable
        Called with the line that gives the URL.
    """
    import panel as pn

    token = token or secrets.token_urlsafe(24)
    port = free_port(port)
    url = f"http://{ADDRESS}:{port}/?token={token}"
    server = pn.serve(make_page, port=port, address=ADDRESS, show=False, start=False,
                      websocket_origin=[f"{ADDRESS}:{port}", f"localhost:{port}"],
                      auth_provider=token_auth(token, port), title="hydronet edit",
                      verbose=False)
    announce(f"hydronet edit: open {url}  (only this machine can reach it; Ctrl+C stops)")
    if open_browser:
        import webbrowser
        server.io_loop.add_callback(lambda: webbrowser.open(url))
    server.start()
    try:
        server.io_loop.start()
    finally:
        server.stop()


def editor_files(circuit: str | None, out: str | None, root: Path) -> tuple[Path, set[Path]]:
    """The file Save writes, and the files the command line named.

    Parameters
    ----------
    circuit : str or None
        The CIRCUIT argument: a path, a shipped circuit's name, or None.
    out : str or None
        ``--out``.
    root : Path
        The working folder.

    Returns
    -------
    (Path, set of Path)
        Without ``--out``: a circuit file given by path is saved in place; a shipped
        circuit is saved as ``NAME.toml`` in the working folder (the shipped file is never
        written); no circuit saves to ``new-circuit.toml``.
    """
    allowed: set[Path] = set()
    if circuit and Path(circuit).suffix == ".toml":
        allowed.add(Path(circuit).resolve())
    if out:
        if Path(out).suffix != ".toml":
            raise HydronetError(f"--out {out}: a circuit file ends in .toml")
        target = Path(out).resolve()
        allowed.add(target)
        if not target.parent.is_dir():
            raise HydronetError(f"--out {out}: its folder does not exist; create it first")
    elif circuit and Path(circuit).suffix == ".toml":
        target = Path(circuit).resolve()
    elif circuit:
        target = (root / f"{Path(circuit).name}.toml").resolve()
    else:
        target = (root / "new-circuit.toml").resolve()
    return target, allowed
