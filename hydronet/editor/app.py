"""The editor's page: palette, canvas, side form and live panel (Panel and panel-reactflow).

One :class:`Editor` per browser session holds a :class:`CircuitDocument` and keeps the
canvas, the side form and the live panel in step with it. The document is the only truth:
every canvas event (a line drawn from a port to a net, a node or line deleted) becomes one
document edit, after which the canvas is redrawn from the document, so the two cannot
drift. The live checks run in the worker processes of :class:`~hydronet.editor.live.Workers`;
a periodic callback (every :data:`POLL_MS` ms) starts them once an edit has rested for
:data:`DEBOUNCE_S` and shows each result that is still the latest.

Stage: editor; may import the stages below.
"""
from __future__ import annotations

import copy
import time
from concurrent.futures import Future
from pathlib import Path

import panel as pn
from panel_reactflow import NodeType, ReactFlow

from hydronet.circuit.components import CORNERS, REGISTRY
from hydronet.editor.document import CircuitDocument, template_names, template_text
from hydronet.editor.graph import (
    NET,
    fit_viewport,
    flow_graph,
    node_id,
    node_types,
    parse_id,
    schematic_positions,
)
from hydronet.editor.live import Workers, exact_check, quick_check
from hydronet.editor.palette import palette_types
from hydronet.editor.paths import checked_path
from hydronet.editor.tomltext import value_text
from hydronet.editor.view import live_html
from hydronet.errors import HydronetError
from hydronet.files import write_text

DEBOUNCE_S = 0.1
"""An edit waits this long (s) for the next one before the live check starts."""

POLL_MS = 40
"""How often (ms) the page looks for finished checks."""

CSS = """
.react-flow__node{width:128px;font-size:11px;padding:3px 6px;border:2px solid #7f7f7f;
  border-radius:6px;background:#fff}
.react-flow__node.selected{box-shadow:0 0 0 2px #1f77b4}
.rf-node-label{white-space:pre-line;line-height:1.2;font-weight:600;margin:0 !important}
.react-flow__handle{width:10px;height:10px}
.react-flow__handle[data-tooltip]::after{opacity:1 !important;background:none !important;
  color:#555 !important;font-size:9px !important;padding:0 !important}
.react-flow__handle[data-tooltip-pos="right"]::after{left:auto !important;right:12px}
.react-flow__handle[data-tooltip-pos="left"]::after{right:auto !important;left:12px}
"""


class Editor:
    """One session's editor.

    Parameters
    ----------
    target : Path
        The file Save writes.
    root : Path
        The folder the editor was started in (files typed in the page must be inside it).
    allowed : set of Path
        Files given on the command line (allowed wherever they are).
    workers : Workers
        The live checks' processes (shared by the sessions of one server).
    text : str or None
        The circuit's text (None: the file could not be read; ``error`` says why).
    where : str
        The circuit's file, for messages.
    error : str
        Why the file did not open, shown at the top (nothing is saved until the user starts
        from a template).
    """

    def __init__(self, target: Path, root: Path, allowed: set[Path], workers: Workers,
                 text: str | None, where: str, error: str = ""):
        self.target, self.root, self.allowed, self.workers = target, root, allowed, workers
        self.doc: CircuitDocument | None = None
        self.positions: dict[str, tuple[float, float]] = {}
        self.colours: dict[str, str] = {}
        self.generation = 0
        self.edited_at = 0.0
        self.pending: dict[str, tuple[int, Future]] = {}
        self.wanted: dict[str, int] = {}
        self.results: dict[str, tuple[int, dict]] = {}
        self.last_valid: dict | None = None
        self.saved_text = ""
        self._drawn: tuple[list, list] = ([], [])
        self._text = ""
        self._build_widgets()
        if text is not None:
            try:
                self._open(CircuitDocument(text, where), saved=True)
            except HydronetError as exc:
                error = "\n".join(exc.lines()) if hasattr(exc, "lines") else str(exc)
        if self.doc is None:
            self._message(f"could not open {where}: {error}. Nothing will be written to it "
                          "until you start from a template.", bad=True)
            self.save.disabled = True
        elif error:
            self._message(error, bad=True)

    # -- widgets ----------------------------------------------------------------
    def _build_widgets(self) -> None:
        self.title = pn.pane.HTML("", sizing_mode="stretch_width", margin=(0, 10))
        self.status = pn.pane.HTML("", sizing_mode="stretch_width", margin=(0, 10))
        self.template = pn.widgets.Select(name="Start from", options=template_names(),
                                          width=200)
        self.start = pn.widgets.Button(name="Start from template", width=150)
        self.start.on_click(lambda _: self._start_template())
        self.save = pn.widgets.Button(name="Save", button_type="primary", width=80)
        self.save.on_click(lambda _: self._save(self.target))
        self.save_as = pn.widgets.TextInput(name="Save as (in this folder)", width=200,
                                            placeholder="new-circuit.toml")
        self.save_as.param.watch(lambda e: self._save_as(e.new), "value")
        self.undo = pn.widgets.Button(name="Undo", width=70, disabled=True)
        self.undo.on_click(lambda _: self._history(self.doc.undo))
        self.redo = pn.widgets.Button(name="Redo", width=70, disabled=True)
        self.redo.on_click(lambda _: self._history(self.doc.redo))
        self.palette = []
        for kind in palette_types():
            b = pn.widgets.Button(name=f"+ {kind.replace('_', ' ')}", width=130,
                                  css_classes=[f"hn-add-{kind}"])
            b.on_click(lambda _, k=kind: self._add(k))
            self.palette.append(b)
        b = pn.widgets.Button(name="+ net", width=130, css_classes=["hn-add-net"])
        b.on_click(lambda _: self._add(NET))
        self.palette.insert(0, b)
        types = {name: NodeType(**spec) for name, spec in node_types().items()}
        self.flow = ReactFlow(nodes=[], edges=[], node_types=types, display_side_bar=False,
                              editable=True, sizing_mode="stretch_both", min_height=640,
                              min_width=500, stylesheets=[CSS], show_minimap=False,
                              min_zoom=0.2)
        self.flow.on("edge_added", self._on_edge_added)
        self.flow.on("edge_deleted", self._on_edge_deleted)
        self.flow.on("node_deleted", self._on_node_deleted)
        self.flow.on("node_moved", self._on_node_moved)
        self.flow.on("selection_changed", self._on_selection)
        self.form = pn.Column(sizing_mode="stretch_width")
        self.live = pn.pane.HTML(live_html(None, None), sizing_mode="stretch_width",
                                 css_classes=["hn-live-panel"])

    def view(self) -> pn.viewable.Viewable:
        """The page.

        Returns
        -------
        panel.viewable.Viewable
        """
        toolbar = pn.Row(self.template, self.start, self.undo, self.redo, self.save,
                         self.save_as, align="end")
        side = pn.Column("#### Selected", self.form, "#### Live check", self.live, width=400,
                         scroll=True, max_height=900)
        palette = pn.Column("#### Add", *self.palette, width=150)
        page = pn.Column(self.title, toolbar, self.status,
                         pn.Row(palette, self.flow, side, sizing_mode="stretch_both"),
                         sizing_mode="stretch_both")
        pn.state.onload(lambda: pn.state.add_periodic_callback(self._tick, period=POLL_MS))
        return page

    # -- document -----------------------------------------------------------------
    def _open(self, doc: CircuitDocument, saved: bool) -> None:
        self.doc = doc
        self.positions, self.colours = schematic_positions(doc)
        self.saved_text = doc.text() if saved else ""
        self.save.disabled = False
        self._changed()
        self.flow.viewport = fit_viewport(self.positions)
        if doc.layout_note:
            self._message(doc.layout_note, bad=True)
        self._select(None)

    def _start_template(self) -> None:
        try:
            text, where = template_text(self.template.value)
            self._open(CircuitDocument(text, where), saved=False)
        except HydronetError as exc:
            self._message(str(exc), bad=True)
            return
        self._message(f"started from {self.template.value}; Save writes {self.target}")

    def _changed(self) -> None:
        """Redraw the canvas from the document and start the live check."""
        doc = self.doc
        nodes, edges = flow_graph(doc, self.positions, self.colours, self.flow.viewport)
        if (nodes, edges) != self._drawn:  # a value edit changes no node: leave the canvas
            self.flow.param.update(nodes=nodes, edges=edges)
            self._drawn = (copy.deepcopy(nodes), copy.deepcopy(edges))
        self.undo.disabled, self.redo.disabled = not doc.can_undo, not doc.can_redo
        text = doc.text() if doc else ""
        dirty = text != self.saved_text
        self.title.object = (f"<b>hydronet edit</b> &mdash; {_escape(self.target.name)}"
                             + (" <i>(unsaved changes)</i>" if dirty else "")
                             + f' <span style="color:#666">({_escape(str(self.target))})</span>')
        self.generation += 1
        self.edited_at = time.perf_counter()
        self.wanted = {"quick": self.generation, "exact": self.generation}
        self._text = text

    def _edit(self, action, *args) -> None:
        """One document edit from the page; a refused one is shown and changes nothing."""
        try:
            result = action(*args)
        except HydronetError as exc:
            self._message(str(exc), bad=True)
            self._changed()  # the canvas goes back to the document
            return None
        self.colours = schematic_positions(self.doc)[1] or self.colours
        self._changed()
        self._message("")
        return result

    def _history(self, step) -> None:
        if self.doc is not None and step():
            self._changed()
            self._select(None)

    def _add(self, kind: str) -> None:
        if self.doc is None:
            return
        if kind == NET:
            name = self._edit(self.doc.add_net)
            if name:
                self._select(node_id(name, "net"))
        else:
            name = self._edit(self.doc.add_component, kind)
            if name:
                self._select(node_id(name))

    def _save(self, path: Path) -> None:
        if self.doc is None:
            self._message("nothing to save: start from a template first", bad=True)
            return
        try:
            text = self.doc.text()
            write_text(path, text)
        except (OSError, HydronetError, UnicodeError) as exc:
            self._message(f"could not write {path}: {getattr(exc, 'strerror', None) or exc}",
                          bad=True)
            return
        self.target = path
        self.saved_text = text
        problems = self.doc.problems()
        self._message(f"saved {path}" + (f"; it does not load yet: {problems[0].format(path.name)}"
                                         if problems else ""), bad=bool(problems))
        self._changed()

    def _save_as(self, text: str) -> None:
        if not text.strip():
            return
        try:
            path = checked_path(text, self.root, self.allowed)
        except HydronetError as exc:
            self._message(str(exc), bad=True)
            return
        self._save(path)

    def _message(self, text: str, bad: bool = False) -> None:
        colour = "#b00020" if bad else "#1b7f3b"
        self.status.object = (f'<span class="hn-message" style="color:{colour}">'
                              f"{_escape(text)}</span>" if text else "")

    # -- canvas events ------------------------------------------------------------
    def _on_edge_added(self, payload: dict) -> None:
        edge = payload.get("edge") or {}
        source, target = parse_id(str(edge.get("source"))), parse_id(str(edge.get("target")))
        if self.doc is None:
            return
        if source[0] == "net" and target[0] == "component":  # dragged the other way round
            source, target = target, source
            handle = edge.get("targetHandle")
        else:
            handle = edge.get("sourceHandle")
        if (source[0], target[0]) == ("component", "net") and handle and \
                source[1] in self.doc.components and target[1] in self.doc.nets:
            self._edit(self.doc.connect, f"{source[1]}.{handle}", target[1])
        else:
            self._message("connect a component's port to a net (add a net from the palette)",
                          bad=True)
            self._changed()

    def _on_edge_deleted(self, payload: dict) -> None:
        port = payload.get("edge_id")
        if self.doc is not None and port and self.doc.net_of(port):
            self._edit(self.doc.disconnect, port)

    def _on_node_deleted(self, payload: dict) -> None:
        kind, name = parse_id(str(payload.get("node_id")))
        if self.doc is not None and name in (self.doc.nets if kind == "net"
                                             else self.doc.components):
            self._edit(self.doc.remove, name, kind)
            self._select(None)

    def _on_node_moved(self, payload: dict) -> None:
        p = payload.get("position") or {}
        if "x" in p and "y" in p:
            self.positions[payload["node_id"]] = (float(p["x"]), float(p["y"]))

    def _on_selection(self, payload: dict) -> None:
        nodes = payload.get("nodes") or []
        edges = payload.get("edges") or []
        self._select(nodes[0] if nodes else None, edges[0] if edges and not nodes else None)

    # -- side form ----------------------------------------------------------------
    def _select(self, node: str | None, port: str | None = None) -> None:
        """Show the side form of a node (its canvas id), a line (its port) or the circuit."""
        doc = self.doc
        kind, name = parse_id(node) if node else ("", "")
        if doc is None:
            self.form.objects = [pn.pane.Markdown("Start from a template.")]
            return
        if port and doc.net_of(port):
            cut = pn.widgets.Button(name="Disconnect", button_type="warning", width=120)
            cut.on_click(lambda _: (self._edit(doc.disconnect, port), self._select(None)))
            self.form.objects = [_html(f"<b>{_escape(port)}</b> in net "
                                       f"<b>{_escape(doc.net_of(port))}</b>"), cut]
            return
        if kind == "component" and name in doc.components:
            self.form.objects = self._component_form(name)
        elif kind == "net" and name in doc.nets:
            self.form.objects = self._net_form(name)
        else:
            self.form.objects = self._circuit_form()

    def _name_field(self, name: str, kind: str) -> list:
        field = pn.widgets.TextInput(name="name", value=name, width=360,
                                     css_classes=["hn-field-name"])
        error = pn.pane.HTML("", margin=(0, 10))

        def rename(event):
            try:
                self.doc.rename(name, event.new, kind)
            except HydronetError as exc:
                error.object = f'<span class="hn-field-error">{_escape(str(exc))}</span>'
                return
            old, new = node_id(name, kind), node_id(event.new.strip(), kind)
            self.positions[new] = self.positions.pop(old, (0.0, 0.0))
            self.colours[new] = self.colours.pop(old, "#7f7f7f")
            self._changed()
            self._select(new)
        field.param.watch(rename, "value")
        return [field, error]

    def _component_form(self, name: str) -> list:
        doc = self.doc
        table = doc.components[name]
        cls = REGISTRY.get(str(table.get("type")))
        out = [_html(f"<b>{_escape(name)}</b>: {_escape(str(table.get('type')))}"),
               *self._name_field(name, "component")]
        for spec in (cls.params if cls else ()):
            value = table.get(spec.name)
            shown = _shown(value)
            label = f"{spec.name} [{spec.unit}]" if spec.unit else spec.name
            if spec.kind == "corner":
                field = pn.widgets.Select(name=label, options=list(CORNERS), width=360,
                                          value=shown if shown in CORNERS else CORNERS[0])
            else:
                field = pn.widgets.TextInput(name=label, value=shown, width=360,
                                             placeholder=spec.doc + ("" if spec.required
                                                                     else " (optional)"))
            field.css_classes = [f"hn-field-{spec.name}"]
            note = pn.pane.HTML(f'<span style="color:#666;font-size:11px">{_escape(spec.doc)}'
                                "</span>", margin=(0, 10))
            out += [field, note]
            field.param.watch(lambda e, k=spec.name, n=note, d=spec.doc:
                              self._set_value(name, k, str(e.new), n, d), "value")
        delete = pn.widgets.Button(name="Delete", button_type="danger", width=160)
        delete.on_click(lambda _: (self._edit(doc.remove, name, "component"),
                                   self._select(None)))
        return out + [delete]

    def _set_value(self, name: str, key: str, raw: str, note, doc_text: str) -> None:
        try:
            warned = self.doc.set_value(name, key, raw)
        except HydronetError as exc:
            note.object = (f'<span class="hn-field-error" style="color:#b00020">not accepted: '
                           f"{_escape(str(exc))}</span>")
            return
        note.object = (f'<span style="color:#a05a00">{_escape("; ".join(warned))}</span>'
                       if warned else f'<span style="color:#666;font-size:11px">'
                       f"{_escape(doc_text)}</span>")
        self._changed()

    def _net_form(self, name: str) -> list:
        doc = self.doc
        ports = doc.nets[name]
        delete = pn.widgets.Button(name="Delete net", button_type="danger", width=160)
        delete.on_click(lambda _: (self._edit(doc.remove, name, "net"), self._select(None)))
        return [_html(f"<b>net {_escape(name)}</b>: "
                      + (_escape(", ".join(ports)) or "no ports yet; drag a port onto it")),
                *self._name_field(name, "net"), delete]

    def _circuit_form(self) -> list:
        doc = self.doc
        susp = doc.data.get("suspension", {})
        out = [pn.pane.Markdown("Nothing selected: the circuit. Click a part to edit it; drag "
                                "from a port (right edge) to a net (left edge) to connect; "
                                "select and press Delete to remove.")]
        for key in ("name", "description", "vehicle"):
            field = pn.widgets.TextInput(name=key, value=str(susp.get(key, "")), width=360,
                                         css_classes=[f"hn-field-suspension-{key}"])
            note = pn.pane.HTML("", margin=(0, 10))

            def set_(event, k=key, n=note):
                try:
                    doc.set_suspension(k, event.new)
                except HydronetError as exc:
                    n.object = f'<span style="color:#b00020">{_escape(str(exc))}</span>'
                    return
                n.object = ""
                self._changed()
            field.param.watch(set_, "value")
            out += [field, note]
        return out

    # -- live check -----------------------------------------------------------------
    def _tick(self) -> None:
        """Start due checks and show finished ones (runs every :data:`POLL_MS` ms)."""
        if self.doc is None:
            return
        now = time.perf_counter()
        for kind, fn in (("quick", quick_check), ("exact", exact_check)):
            running = self.pending.get(kind)
            if running and running[1].done():
                gen, future = self.pending.pop(kind)
                try:
                    result = future.result()
                except Exception as exc:  # noqa: BLE001 - a dead worker is shown, not raised
                    result = {"ok": False, "problems": [f"the {kind} check stopped ({exc}); "
                                                        "it restarts with the next edit"]}
                    self.workers.restart(kind)
                self.results[kind] = (gen, result)
                self._show()
                running = None
            want = self.wanted.get(kind)
            if want and not running and now - self.edited_at >= DEBOUNCE_S:
                pool = getattr(self.workers, kind)
                try:
                    future = pool.submit(fn, self._text, str(self.target))
                except RuntimeError:  # a broken or shut-down pool: a fresh process
                    future = self.workers.restart(kind).submit(fn, self._text,
                                                               str(self.target))
                self.pending[kind] = (want, future)
                self.wanted.pop(kind)

    def _show(self) -> None:
        """Show the latest quick result, with the exact one of the same text if it is in."""
        quick = self.results.get("quick")
        if quick is None:
            return
        gen, q = quick
        exact = self.results.get("exact")
        e = exact[1] if exact and exact[0] == gen else None
        if q.get("ok"):
            self.last_valid = {"quick": q, "exact": e}

        self.live.object = live_html(q, e, None if q.get("ok") else self.last_valid,
                                     checking=gen != self.generation, generation=gen)


def _escape(text: str) -> str:
    from html import escape
    return escape(text)


def _html(text: str) -> pn.pane.HTML:
    """A pane of HTML whose user-given parts the caller has escaped."""
    return pn.pane.HTML(text, sizing_mode="stretch_width", margin=(5, 10))


def _shown(value) -> str:
    """A file's value as the side form shows it (as it would be typed)."""
    if value is None:
        return ""
    if isinstance(value, str):
        return value
    try:
        return value_text(value)
    except HydronetError:
        return str(value)
