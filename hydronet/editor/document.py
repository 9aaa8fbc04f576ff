"""The circuit being edited: its tables, every edit the canvas makes, undo and redo.

A :class:`CircuitDocument` holds the circuit as the nested tables of its TOML file and the
text it was read from. Each edit (add, delete, rename, connect, disconnect, set a value)
is one step on the undo stack; the text the editor saves and checks is always
:func:`hydronet.editor.tomltext.render` of the tables into the original text, so that a file
loaded and saved unchanged is written back byte for byte, and an edited one keeps its
comments and order.

A value typed into the side form is read as TOML (``0.032``, ``3.2e-4``, ``["FL", "FR"]``;
plain words for text fields) and is accepted only when the loader finds nothing new wrong
with that component: the form shows the loader's own message otherwise and the document is
unchanged.

Stage: editor; may import the stages below.
"""
from __future__ import annotations

import copy
import re
import tomllib
from pathlib import Path

from hydronet.circuit.components import CORNERS, REGISTRY
from hydronet.circuit.loader import Circuit, parse_circuit
from hydronet.editor.palette import new_component, next_letter
from hydronet.editor.tomltext import keeps_layout, render, rename_key, rename_table
from hydronet.errors import CircuitFileError, HydronetError, Problem

NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_\-]{0,63}$")
"""A component or net name: a letter, then letters, digits, ``_`` or ``-`` (64 at most)."""

MAX_COMPONENTS = 256
"""Most components (and most nets) one circuit may have in the editor."""

MAX_HISTORY = 500
"""Undo steps kept."""

TEMPLATES = Path(__file__).with_name("templates")
"""Folder of the editor's own starting points (``corners.toml``: an empty corner set)."""


class CircuitDocument:
    """A circuit file open in the editor.

    Parameters
    ----------
    text : str
        The file's text (TOML).
    where : str
        Its name in messages (the file path).

    Raises
    ------
    CircuitFileError
        When the text is not TOML, or not the tables of a circuit file (then there is nothing
        to draw; a file that is TOML but fails the loader's checks opens, with its problems).
    """

    def __init__(self, text: str, where: str = "<memory>"):
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            from hydronet.circuit.loader import _toml_problem
            raise CircuitFileError(where, [_toml_problem(text, exc)]) from None
        for key in ("components", "nets", "suspension"):
            if key in data and not isinstance(data[key], dict):
                raise CircuitFileError(where, [Problem(key, f"must be a table ([{key}])")])
        for name, table in data.get("components", {}).items():
            if not isinstance(table, dict):
                raise CircuitFileError(where, [Problem(f"components.{name}",
                                                       "must be a table ([components.NAME])")])
        for name, ports in data.get("nets", {}).items():
            if not isinstance(ports, list) or not all(isinstance(p, str) for p in ports):
                raise CircuitFileError(where, [Problem(f"nets.{name}",
                                                       "must be a list of ports")])
        if len(data.get("components", {})) > MAX_COMPONENTS:
            raise CircuitFileError(where, [Problem("components", f"more than {MAX_COMPONENTS} "
                                                   "components: too many to edit")])
        self.where = where
        self.source = text
        self.data = data
        self.original_tables = frozenset(data)
        self._pristine = (copy.deepcopy(data), text)
        self.layout_note = "" if keeps_layout(text) else (
            "this file uses dotted keys or arrays of tables, whose layout the editor cannot "
            "keep: a save writes its tables afresh, without its comments")
        self._undo: list[tuple[dict, str]] = []
        self._redo: list[tuple[dict, str]] = []

    # -- reading ----------------------------------------------------------------
    @property
    def components(self) -> dict[str, dict]:
        """Component name -> its table (as in the file; empty when there is none)."""
        return self.data.get("components", {})

    @property
    def nets(self) -> dict[str, list[str]]:
        """Net name -> its ports (``component.port``; empty when there is no ``[nets]``)."""
        return self.data.get("nets", {})

    def text(self) -> str:
        """The circuit file's text with every edit (comments and order of the source kept).

        Returns
        -------
        str
        """
        if self.data == self._pristine[0]:
            return self._pristine[1]  # nothing changed: the file as it was read
        data = copy.deepcopy(self.data)
        for table in ("components", "nets"):  # an emptied table the file did not have
            if table in data and not data[table] and table not in self.original_tables:
                data.pop(table)
        return render(data, self.source)

    def circuit(self) -> Circuit:
        """The circuit the text describes, through the loader's checks.

        Returns
        -------
        Circuit

        Raises
        ------
        CircuitFileError
            Every problem the loader finds, each naming its key.
        """
        return parse_circuit(self.text(), self.where,
                             folder=Path(self.where).parent if self.where != "<memory>" else None)

    def problems(self) -> list[Problem]:
        """What the loader finds wrong with the circuit as it is (empty: it loads).

        Returns
        -------
        list of Problem
        """
        import warnings
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                self.circuit()
        except CircuitFileError as exc:
            return exc.problems
        return []

    def ports(self, name: str) -> tuple[str, ...]:
        """The ports of one component (none for a mechanical part or an unknown type).

        Parameters
        ----------
        name : str

        Returns
        -------
        tuple of str
        """
        cls = REGISTRY.get(str(self.components.get(name, {}).get("type")))
        return cls.ports if cls else ()

    def net_of(self, port: str) -> str | None:
        """The net a port is in (None when it is in none).

        Parameters
        ----------
        port : str
            ``component.port``.

        Returns
        -------
        str or None
        """
        return next((n for n, ports in self.nets.items() if port in ports), None)

    # -- undo -------------------------------------------------------------------
    def _step(self) -> None:
        self._undo.append((copy.deepcopy(self.data), self.source))
        del self._undo[:-MAX_HISTORY]
        self._redo.clear()

    @property
    def can_undo(self) -> bool:
        """Whether there is an edit to undo."""
        return bool(self._undo)

    @property
    def can_redo(self) -> bool:
        """Whether there is an undone edit to redo."""
        return bool(self._redo)

    def undo(self) -> bool:
        """Take back the last edit.

        Returns
        -------
        bool
            Whether there was one.
        """
        return self._move(self._undo, self._redo)

    def redo(self) -> bool:
        """Make the last undone edit again.

        Returns
        -------
        bool
            Whether there was one.
        """
        return self._move(self._redo, self._undo)

    def _move(self, back: list, forth: list) -> bool:
        """Go to the last state of ``back``, the present one onto ``forth``."""
        if not back:
            return False
        forth.append((self.data, self.source))
        self.data, self.source = back.pop()
        return True

    # -- edits ------------------------------------------------------------------
    def add_component(self, type_name: str) -> str:
        """Add a component of one type with the palette's typical values.

        Parameters
        ----------
        type_name : str
            A registered component type.

        Returns
        -------
        str
            Its name.
        """
        if type_name not in REGISTRY:
            raise HydronetError(f"unknown component type {type_name!r}; use one of "
                                f"{', '.join(sorted(REGISTRY))}")
        self._room(self.components, "components")
        self._step()
        name, table = new_component(type_name, {**self.components, **self.nets})
        self.data.setdefault("components", {})[name] = table
        return name

    def add_net(self) -> str:
        """Add an empty net (``A``, ``B``, ... the first letter not used).

        Returns
        -------
        str
            Its name.
        """
        self._room(self.nets, "nets")
        self._step()
        name = next_letter("", {**self.components, **self.nets})
        self.data.setdefault("nets", {})[name] = []
        return name

    def remove(self, name: str, kind: str = "component") -> None:
        """Delete a component (its ports leave their nets) or a net.

        Parameters
        ----------
        name : str
        kind : {"component", "net"}
            Which, when a net and a component share the name (a strut's net named
            after its strut, say); a name only one of them has is found either way.
        """
        if name in self.components and (kind == "component" or name not in self.nets):
            self._step()
            del self.components[name]
            for net, ports in self.nets.items():
                self.nets[net] = [p for p in ports if p.split(".", 1)[0] != name]
        elif name in self.nets:
            self._step()
            del self.data["nets"][name]
        else:
            raise HydronetError(f"there is no component or net {name!r}")

    def rename(self, old: str, new: str, kind: str = "component") -> None:
        """Rename a component (its ports in the nets follow) or a net.

        Parameters
        ----------
        old, new : str
        kind : {"component", "net"}
            Which, when a net and a component share the name.

        Raises
        ------
        HydronetError
            For a name that is not allowed or already used.
        """
        new = new.strip()
        if old == new:
            return
        if not NAME.match(new):
            raise HydronetError(f"{new!r} is not a name: start with a letter, then letters, "
                                "digits, _ or - (64 at most)")
        if new in self.components or new in self.nets:
            raise HydronetError(f"{new!r} is already used; choose another name")
        if old in self.components and (kind == "component" or old not in self.nets):
            self._step()
            self.data["components"] = {(new if k == old else k): v
                                       for k, v in self.components.items()}
            self.source = rename_table(self.source, ("components", old), ("components", new))
            for net, ports in self.nets.items():
                self.nets[net] = [new + "." + p.split(".", 1)[1] if p.split(".", 1)[0] == old
                                  else p for p in ports]
        elif old in self.nets:
            self._step()
            self.data["nets"] = {(new if k == old else k): v for k, v in self.nets.items()}
            self.source = rename_key(self.source, ("nets",), old, new)
        else:
            raise HydronetError(f"there is no component or net {old!r}")

    def connect(self, port: str, net: str) -> None:
        """Put a port in a net (taking it out of the net it was in).

        Parameters
        ----------
        port : str
            ``component.port``.
        net : str
        """
        name, _, which = port.partition(".")
        if which not in self.ports(name):
            raise HydronetError(f"{port!r} is not a port; ports of {name}: "
                                f"{', '.join(self.ports(name)) or 'none'}")
        if net not in self.nets:
            raise HydronetError(f"there is no net {net!r}")
        if port in self.nets[net]:
            return
        self._step()
        for other, ports in self.nets.items():
            if port in ports:
                self.nets[other] = [p for p in ports if p != port]
        self.nets[net].append(port)

    def disconnect(self, port: str) -> None:
        """Take a port out of its net.

        Parameters
        ----------
        port : str
        """
        net = self.net_of(port)
        if net is None:
            return
        self._step()
        self.nets[net] = [p for p in self.nets[net] if p != port]

    def set_value(self, name: str, key: str, raw: str) -> list[str]:
        """Set one value of a component from what the user typed.

        Parameters
        ----------
        name : str
            The component.
        key : str
            The parameter.
        raw : str
            What was typed: a TOML value (``0.032``, ``3.2e-4``, ``["FL", "RR"]``), a word
            for a text or corner field, or nothing to remove an optional value.

        Returns
        -------
        list of str
            Warnings on the accepted value (an implausible magnitude, say).

        Raises
        ------
        HydronetError
            The loader's message when the value is not accepted (the document is unchanged).
        """
        table = self.components.get(name)
        if table is None:
            raise HydronetError(f"there is no component {name!r}")
        cls = REGISTRY.get(str(table.get("type")))
        spec = cls.param(key) if cls else None
        if spec is None:
            raise HydronetError(f"a {table.get('type')} has no field {key!r}")
        raw = raw.strip()
        if not raw:
            if spec.required:
                raise HydronetError(f"{key} is required ({spec.doc})")
            value = None
        else:
            value = _typed(raw, spec.kind)
        trial = copy.deepcopy(self.data)
        if value is None:
            trial["components"][name].pop(key, None)
        else:
            trial["components"][name][key] = value
        before = {(p.key, p.message) for p in self.problems()}
        kept, self.data = self.data, trial
        try:
            found = self.problems()
            warned = self._warnings()
        finally:
            self.data = kept
        prefix = f"components.{name}."
        new = [p for p in found if p.key.startswith(prefix) and (p.key, p.message) not in before]
        if new:
            raise HydronetError("; ".join(f"{p.key[len(prefix):]}: {p.message}" for p in new))
        self._step()
        self.data = trial
        return [w.message for w in warned if w.key == prefix + key]

    def set_suspension(self, key: str, value: str) -> None:
        """Set the circuit's name, description or vehicle.

        Parameters
        ----------
        key : {"name", "description", "vehicle"}
        value : str

        Raises
        ------
        HydronetError
            The loader's message when the value is not accepted (a vehicle that is neither a
            preset nor a vehicle file, say); the document is unchanged.
        """
        if key not in ("name", "description", "vehicle"):
            raise HydronetError(f"[suspension] {key} cannot be set here")
        value = value.strip()
        if not value or len(value) > 200 or not _encodable(value):
            raise HydronetError(f"[suspension] {key}: give 1 to 200 characters of text")
        trial = copy.deepcopy(self.data)
        trial.setdefault("suspension", {})[key] = value
        before = {(p.key, p.message) for p in self.problems()}
        kept, self.data = self.data, trial
        try:
            found = self.problems()
        finally:
            self.data = kept
        new = [p for p in found if p.key.startswith(f"suspension.{key}")
               and (p.key, p.message) not in before]
        if new:
            raise HydronetError("; ".join(p.message for p in new))
        self._step()
        self.data = trial

    # -- helpers ----------------------------------------------------------------
    def _room(self, table: dict, what: str) -> None:
        if len(table) >= MAX_COMPONENTS:
            raise HydronetError(f"a circuit in the editor has at most {MAX_COMPONENTS} {what}")

    def _warnings(self) -> list[Problem]:
        import warnings
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                return list(self.circuit().warnings)
        except CircuitFileError:
            return []


MAX_TYPED = 10_000
"""Longest value typed into a field (characters)."""


def _encodable(text: str) -> bool:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:  # a lone surrogate
        return False
    return True


def _typed(raw: str, kind: str):
    """What the user typed, as the value of a field of one kind."""
    if len(raw) > MAX_TYPED or not _encodable(raw):
        raise HydronetError(f"a value of at most {MAX_TYPED} characters of text, please")
    if kind in ("text", "corner") and not raw.startswith(('"', "'")):
        return raw
    if kind == "corners" and not raw.startswith("["):
        return [c.strip().strip("\"'") for c in raw.split(",") if c.strip()]
    if kind == "numbers" and not raw.startswith("["):
        raw = "[" + raw + "]"
    try:
        return tomllib.loads(f"v = {raw}\n")["v"]
    except (tomllib.TOMLDecodeError, ValueError, RecursionError):
        shown = repr(raw if len(raw) <= 40 else raw[:40] + "...")
        raise HydronetError(f"{shown} is not a value: type a number such as 0.032 or 3.2e-4"
                            + (", or a list such as [1, 2]" if kind == "numbers" else ""))


def template_names() -> list[str]:
    """Starting points the editor offers: an empty corner set, then every shipped circuit.

    Returns
    -------
    list of str
    """
    from hydronet.circuit.library import shipped_circuits
    return ["empty corner set"] + [name for name, _, _ in shipped_circuits()]


def template_text(name: str) -> tuple[str, str]:
    """Text of a starting point and the file it comes from.

    Parameters
    ----------
    name : str
        ``"empty corner set"`` or a shipped circuit's name.

    Returns
    -------
    (str, str)
        The text and its path.
    """
    from hydronet.circuit.library import resolve
    from hydronet.files import read_text
    path = TEMPLATES / "corners.toml" if name == "empty corner set" else resolve(name)
    return read_text(path), str(path)


__all__ = ["CircuitDocument", "template_names", "template_text", "CORNERS"]
