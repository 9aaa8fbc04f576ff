"""``hydronet edit`` without a browser: the document, its TOML writer, the live checks, the
paths it may write, and the server's token and address."""
from __future__ import annotations

import copy
import json
import re
import shlex
import socket
import subprocess
import sys
import tomllib
import urllib.error
import urllib.request

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hydronet import check, load_circuit
from hydronet.circuit.loader import parse_circuit
from hydronet.editor.document import CircuitDocument, template_names, template_text
from hydronet.editor.live import exact_check, quick_check
from hydronet.editor.paths import checked_path
from hydronet.editor.tomltext import render
from hydronet.editor.view import live_html
from hydronet.errors import CircuitFileError, HydronetError

from .conftest import CIRCUITS, ROOT, SHIPPED


def _check_json(text: str, where: str) -> str:
    return json.dumps(check(parse_circuit(text, where)).to_dict(), sort_keys=True)


# -- round trips ------------------------------------------------------------------------------
@pytest.mark.parametrize("name", SHIPPED)
def test_load_and_save_gives_the_same_file_and_network(name):
    path = CIRCUITS / f"{name}.toml"
    text = path.read_text()
    doc = CircuitDocument(text, str(path))
    assert doc.text() == text  # byte for byte: comments, order, number spelling
    # a file written from scratch (no source text to keep) is the same network too
    fresh = render(tomllib.loads(text))
    assert _check_json(fresh, str(path)) == _check_json(text, str(path))


@pytest.mark.parametrize("name", SHIPPED)
def test_an_edit_undone_gives_the_file_back(name):
    path = CIRCUITS / f"{name}.toml"
    doc = CircuitDocument(path.read_text(), str(path))
    first = next(iter(doc.components))
    doc.rename(first, "renamed_part")
    doc.add_net()
    doc.add_component("accumulator")
    assert doc.text() != path.read_text()
    while doc.undo():
        pass
    assert doc.text() == path.read_text()
    doc.redo()
    assert "renamed_part" in doc.text()


def test_a_value_edit_changes_that_line_only_and_keeps_its_comment():
    path = CIRCUITS / "rhis.toml"
    doc = CircuitDocument(path.read_text(), str(path))
    doc.set_value("acc_A", "volume", "4.5e-4")
    old, new = path.read_text().splitlines(), doc.text().splitlines()
    changed = [(a, b) for a, b in zip(old, new) if a != b]
    assert len(old) == len(new) and len(changed) == 1
    assert changed[0][1].startswith("volume = 4.5e-4") and "# m^3, V_r (Table 3.2)" in changed[0][1]
    assert load_circuit(path).components["acc_A"].get("volume") == 3.2e-4
    assert parse_circuit(doc.text()).components["acc_A"].get("volume") == 4.5e-4


def test_new_parts_go_after_their_kind_and_removed_ones_leave_no_trace():
    path = CIRCUITS / "rhis.toml"
    doc = CircuitDocument(path.read_text(), str(path))
    valve = doc.add_component("valve")
    net = doc.add_net()
    doc.connect("acc_B.port", net)
    doc.connect(f"{valve}.a", "B")
    doc.connect(f"{valve}.b", net)
    text = doc.text()
    assert text.index(f"[components.{valve}]") < text.index("[nets]")
    circuit = parse_circuit(text)
    assert set(circuit.network.nets[net]) == {"acc_B.port", f"{valve}.b"}
    doc.remove(valve)
    doc.remove(net)
    doc.connect("acc_B.port", "B")
    assert parse_circuit(doc.text()).network.nets["B"] == \
        load_circuit(path).network.nets["B"]
    assert "valve" not in doc.text()


# -- the writer, over random tables ------------------------------------------------------------
_key = st.from_regex(r"[A-Za-z][A-Za-z0-9_]{0,8}", fullmatch=True)
_text = st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\x7f"),
                max_size=12)
_scalar = st.one_of(st.integers(-10**12, 10**12), _text, st.booleans(),
                    st.floats(allow_nan=False, allow_infinity=False, width=64))
_value = st.one_of(_scalar, st.lists(_scalar, max_size=4),
                   st.lists(st.floats(allow_nan=False, allow_infinity=False), max_size=5))
_table = st.dictionaries(_key, _value, max_size=5)
_data = st.fixed_dictionaries({"format_version": st.just(1)}).flatmap(
    lambda top: st.dictionaries(_key, st.one_of(_table, st.dictionaries(_key, _table,
                                                                         max_size=3)),
                                max_size=4).map(lambda d: {**top, **d}))


def _edited(data: dict, draw) -> dict:
    out = copy.deepcopy(data)
    for name, table in list(out.items()):
        if not isinstance(table, dict):
            continue
        choice = draw(st.integers(0, 3))
        if choice == 0:
            del out[name]
        elif choice == 1:
            table[draw(_key)] = draw(_value)
        elif choice == 2 and table:
            table.pop(next(iter(table)))
    return out


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_data, st.data())
def test_written_text_reads_back_to_the_tables(data, draw):
    text = render(data)
    assert tomllib.loads(text) == data
    edited = _edited(data, draw.draw)
    again = render(edited, text)
    assert tomllib.loads(again) == edited
    assert render(data, text) == text  # unchanged tables keep their text


def test_text_with_comments_keeps_them_through_edits():
    source = ('# top comment\nformat_version = 1   # the format\n\n[a]  # table a\n'
              'x = 1.5e3   # N/m\ns = "with # hash"  # a string\n\n# before b\n[b]\ny = [\n'
              '  1,\n  2,\n]  # a long list\n')
    data = tomllib.loads(source)
    assert render(data, source) == source
    data["a"]["x"] = 2.0
    data["b"]["y"] = [3]
    out = render(data, source)
    assert "x = 2.0" in out and "# N/m" in out and "# a long list" in out
    assert "# before b" in out and '"with # hash"' in out
    assert tomllib.loads(out) == data


@pytest.mark.parametrize("source", [
    "a.b = 1\n",
    "[t]\nx.y = 1\nz = 2\n",
    '[components]\nspring_F.type = "spring"  # dotted\nspring_F.rate = 40e3\n',
    "[[x]]\na = 1\n[[x]]\na = 2\n",
])
def test_a_layout_that_cannot_be_kept_is_written_afresh_and_said(source):
    from hydronet.editor.tomltext import keeps_layout
    data = tomllib.loads(source)
    assert not keeps_layout(source)
    assert tomllib.loads(render(data, source)) == data
    data.setdefault("new", {})["k"] = 1.5
    assert tomllib.loads(render(data, source)) == data


def test_a_rename_leaves_lines_inside_strings_and_arrays_alone():
    from hydronet.editor.tomltext import rename_table
    source = ('[suspension]\ndescription = """\n[components.old]\n[see Table 3.2\n"""\n'
              "[components.old]  # the part\nrates = [\n  [1, 2],\n]\n")
    out = rename_table(source, ("components", "old"), ("components", "new"))
    assert tomllib.loads(out)["suspension"] == tomllib.loads(source)["suspension"]
    assert tomllib.loads(out)["components"] == {"new": {"rates": [[1, 2]]}}
    assert "[components.new]  # the part" in out


@pytest.mark.parametrize("text", ["format_version = 1", "format_version = 1\n\n\n",
                                  "\n\nformat_version = 1\r\n"])
def test_an_unchanged_file_is_given_back_as_it_was_read(text):
    assert CircuitDocument(text, "odd.toml").text() == text


def test_values_toml_cannot_hold_are_refused():
    with pytest.raises(HydronetError, match="finite"):
        render({"a": {"x": float("nan")}})


# -- the document's edits and their checks -----------------------------------------------------
def _rhis_doc() -> CircuitDocument:
    return CircuitDocument((CIRCUITS / "rhis.toml").read_text(), str(CIRCUITS / "rhis.toml"))


BAD_VALUES = [
    ("bore", "-1", "physical range"),
    ("bore", "nan", "finite"),
    ("bore", "abc", "not a value"),
    ("rod", "0.05", "smaller than bore"),
    ("corner", "XX", "not a corner"),
    ("bore", "", "required"),
    ("bore", "9" * 20000, "characters"),
    ("bore", "9" * 4400, "not a value"),
    ("bore", "[" * 500, "not a value"),
    ("bore", "0.03\ud800", "characters of text"),
]


@pytest.mark.parametrize("key, raw, message", BAD_VALUES,
                         ids=[f"{k}-{m}-{len(r)}" for k, r, m in BAD_VALUES])
def test_a_bad_value_is_refused_with_the_loaders_message_and_changes_nothing(key, raw,
                                                                          message):
    doc = _rhis_doc()
    before = doc.text()
    with pytest.raises(HydronetError, match=message):
        doc.set_value("cyl_FL", key, raw)
    assert doc.text() == before and not doc.can_undo


def test_an_implausible_value_is_accepted_with_its_warning():
    doc = _rhis_doc()
    warned = doc.set_value("acc_A", "volume", "1")
    assert warned and "litres" in warned[0]


@pytest.mark.parametrize("action, message", [
    (lambda d: d.rename("cyl_FL", "cyl_FR"), "already used"),
    (lambda d: d.rename("cyl_FL", "1bad"), "not a name"),
    (lambda d: d.rename("cyl_FL", "a" * 65), "not a name"),
    (lambda d: d.connect("cyl_FL.middle", "A"), "not a port"),
    (lambda d: d.connect("cyl_FL.top", "Z"), "no net"),
    (lambda d: d.remove("nothing"), "no component"),
    (lambda d: d.add_component("turbine"), "unknown component type"),
    (lambda d: d.set_value("cyl_FL", "colour", "red"), "no field"),
    (lambda d: d.set_suspension("vehicle", ""), "1 to 200"),
    (lambda d: d.set_suspension("description", "a\ud800"), "characters of text"),
    (lambda d: d.set_suspension("vehicle", "suv-8dof"), "suv-8dof"),
])
def test_bad_edits_are_refused(action, message):
    doc = _rhis_doc()
    with pytest.raises(HydronetError, match=message):
        action(doc)
    assert doc.text() == (CIRCUITS / "rhis.toml").read_text()


def test_a_net_and_a_component_of_one_name_are_told_apart():
    path = CIRCUITS / "zwhpis.toml"
    doc = CircuitDocument(path.read_text(), str(path))
    shared = sorted(set(doc.components) & set(doc.nets))
    assert shared  # ZWHPIS names its nets after their struts
    name = shared[0]
    doc.rename(name, "renamed_net", "net")
    assert name in doc.components and "renamed_net" in doc.nets and name not in doc.nets
    doc.undo()
    doc.remove(name, "net")
    assert name in doc.components and name not in doc.nets
    doc.undo()
    doc.remove(name)
    assert name not in doc.components and name in doc.nets
    from hydronet.editor.graph import flow_graph
    nodes, edges = flow_graph(CircuitDocument(path.read_text()), {}, {})
    ids = [n["id"] for n in nodes]
    assert len(ids) == len(set(ids)) and f"net:{name}" in ids and name in ids
    assert all(e["target"].startswith("net:") for e in edges)


def test_a_port_is_in_one_net_and_renames_follow_it():
    doc = _rhis_doc()
    doc.connect("cyl_FL.top", "B")
    assert doc.net_of("cyl_FL.top") == "B" and "cyl_FL.top" not in doc.nets["A"]
    doc.rename("cyl_FL", "front_left")
    doc.rename("A", "left", "net")
    circuit = parse_circuit(doc.text())
    assert "front_left.top" in circuit.network.nets["B"]
    assert "front_left.bottom" in circuit.network.nets["B"]
    assert "left" in circuit.network.nets


def test_palette_names_follow_the_shipped_circuits():
    text, where = template_text("empty corner set")
    doc = CircuitDocument(text, where)
    names = [doc.add_component("cylinder") for _ in range(5)]
    assert names == ["cyl_FL", "cyl_FR", "cyl_RL", "cyl_RR", "cyl_FL_2"]
    assert [doc.add_component("accumulator") for _ in range(2)] == ["acc_A", "acc_B"]
    assert [doc.add_net() for _ in range(3)] == ["A", "B", "C"]
    assert "empty corner set" in template_names() and "rhis" in template_names()


@pytest.mark.parametrize("text, message", [
    ("[suspension\nname = 1", "not valid TOML"),
    ("components = 3\n", "must be a table"),
    ("[components]\nx = 3\n", "must be a table"),
    ("[nets]\nA = 3\n", "list of ports"),
])
def test_text_that_cannot_be_drawn_is_refused(text, message):
    with pytest.raises(CircuitFileError, match=message):
        CircuitDocument(text, "broken.toml")


# -- the live checks ---------------------------------------------------------------------------
@pytest.mark.parametrize("name", SHIPPED)
def test_quick_pass_agrees_with_hydronet_check(name):
    path = CIRCUITS / f"{name}.toml"
    text = path.read_text()
    quick, exact = quick_check(text, str(path)), exact_check(text, str(path))
    assert quick["ok"] and exact["ok"]
    reference = check(load_circuit(path)).to_dict()
    for mode, value in reference["mode_stiffness"]["total"].items():
        scale = max(abs(value), 1.0)
        assert abs(quick["stiffness"][mode] - value) <= 1e-9 * scale, mode
        assert exact["stiffness"][mode] == value
    for q, e in zip(quick["pairs"], reference["pairs"]):
        assert q["modes"] == e["modes"]
        assert q["decoupled"] == (e["status"] != "coupled"), q["modes"]
    assert exact["verdict"] == reference["verdict"]
    assert exact["passed"] == reference["passed"]
    states = {s["volume"]: s["pressure"] for s in quick["pressures"]}
    assert set(states) == set(reference["volume_nets"])
    assert all(m["frequency_hz"] > 0 for m in quick["modes"])


@pytest.mark.parametrize("text", ["", "\x00", "[components]\nx = {type = 'cylinder', "
                                  "corner = 'FL', bore = 1e400, rod = 0.01}",
                                  "[suspension]\nvehicle = '/nonexistent/v.toml'\n"])
def test_the_live_passes_answer_anything_with_a_result(text):
    for result in (quick_check(text, "odd.toml"), exact_check(text, "odd.toml")):
        assert result["ok"] is False and result["problems"] and result["seconds"] >= 0


def test_names_from_the_file_are_shown_as_text_not_markup(tmp_path):
    from hydronet.editor.app import Editor
    text = (CIRCUITS / "rhis.toml").read_text().replace("acc_B", "<img src=x onerror=alert(1)>")
    text = text.replace("[components.<img src=x onerror=alert(1)>]",
                        '[components."<img src=x onerror=alert(1)>"]')

    class NoWorkers:
        pass
    editor = Editor(tmp_path / "x<b>.toml", tmp_path, set(), NoWorkers(), text, "x.toml")
    shown = []
    for node in ("<img src=x onerror=alert(1)>", "net:B"):
        editor._select(node)
        shown += [o.object for o in editor.form.objects
                  if isinstance(getattr(o, "object", None), str)]
    shown.append(editor.title.object)
    assert all("<img" not in html and "<b>.toml" not in html for html in shown)
    assert any("&lt;img src=x onerror=alert(1)&gt;" in html for html in shown)


def test_an_invalid_circuit_names_the_element_and_keeps_the_last_valid_result():
    doc = _rhis_doc()
    good = quick_check(doc.text())
    doc.disconnect("cyl_RR.top")
    bad = quick_check(doc.text())
    assert not bad["ok"] and any("cyl_RR" in p and "not connected" in p
                                 for p in bad["problems"])
    html = live_html(bad, None, {"quick": good, "exact": None})
    assert 'data-state="invalid"' in html and 'data-state="stale"' in html
    assert "cyl_RR" in html and "not connected" in html


def test_the_live_panel_gives_units_and_definitions():
    text = (CIRCUITS / "rhis.toml").read_text()
    quick, exact = quick_check(text), exact_check(text)
    numeric = live_html(quick, None)
    assert "numerical" in numeric and "being derived" in numeric
    html = live_html(quick, exact)
    assert 'data-state="exact"' in html and "thesis eqs 3.1-3.4" in html
    for unit in ("N/m", "N m/rad", "bar", "Hz"):
        assert unit in html
    value = float(re.search(r'data-quantity="stiffness.roll" data-value="([^"]+)"',
                            html).group(1))
    assert value == exact["stiffness"]["roll"]
    assert html.count("holds:") == len(exact["claims"])


# -- paths ---------------------------------------------------------------------------------
def test_paths_outside_the_working_folder_are_refused(tmp_path):
    root = tmp_path / "work"
    root.mkdir()
    (root / "sub").mkdir()
    outside = tmp_path / "other.toml"
    (root / "link.toml").symlink_to(outside)
    assert checked_path("sub/a.toml", root) == (root / "sub" / "a.toml").resolve()
    for bad, message in [("../other.toml", "outside"), (str(outside), "outside"),
                         ("link.toml", "outside"), ("a.txt", "ends in .toml"), ("", "give"),
                         ("x" * 2000 + ".toml", "give")]:
        with pytest.raises(HydronetError, match=message):
            checked_path(bad, root)
    assert checked_path(str(outside), root, {outside.resolve()}) == outside.resolve()


# -- the server --------------------------------------------------------------------------------
pytest.importorskip("panel_reactflow")


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    from .editor_helpers import start_editor, stop_editor
    folder = tmp_path_factory.mktemp("served")
    proc, url = start_editor(["rhis"], folder)
    yield url
    stop_editor(proc)


def _status(url: str, headers: dict | None = None) -> tuple[int, str, dict]:
    request = urllib.request.Request(url, headers=headers or {})
    try:
        with urllib.request.urlopen(request, timeout=30) as r:
            return r.status, r.read().decode("utf-8", "replace"), dict(r.headers)
    except urllib.error.HTTPError as exc:
        return exc.code, exc.read().decode("utf-8", "replace"), dict(exc.headers)


def test_requests_without_the_token_are_refused(served):
    base, token = served.split("/?token=")
    assert _status(base + "/")[0] == 403
    assert _status(base + "/?token=wrong" + token[:4])[0] == 403
    port = base.rsplit(":", 1)[1]
    assert _status(base + "/", {"Cookie": f"hydronet_edit_{port}=nope"})[0] == 403
    assert _status(base + "/", {"Cookie": f"hydronet_edit_{port}={token}"})[0] == 403
    ws = {"Upgrade": "websocket", "Connection": "Upgrade", "Sec-WebSocket-Version": "13",
          "Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ=="}
    assert _status(base + "/ws", ws)[0] in (302, 403)
    status, body, headers = _status(served)
    assert status == 200 and "bokeh" in body.lower()
    cookie = headers.get("Set-Cookie", "")
    assert f"hydronet_edit_{port}=" in cookie and "httponly" in cookie.lower()
    session = cookie.split(";")[0].split("=", 1)[1]
    assert token not in cookie  # the cookie is a keyed hash: it cannot be put in a URL
    assert _status(base + "/", {"Cookie": f"hydronet_edit_{port}={session}"})[0] == 200
    assert _status(base + f"/?token={session}")[0] == 403


def test_the_server_listens_on_loopback_only(served):
    port = int(served.split(":")[2].split("/")[0])
    rows = [line.split() for line in open("/proc/net/tcp").read().splitlines()[1:]]
    listening = [r[1] for r in rows if r[3] == "0A" and int(r[1].split(":")[1], 16) == port]
    assert listening and all(addr.split(":")[0] == "0100007F" for addr in listening)
    try:
        with open("/proc/net/tcp6") as f:
            six = [line.split() for line in f.read().splitlines()[1:]]
    except OSError:
        six = []
    assert not [r for r in six if r[3] == "0A" and int(r[1].split(":")[1], 16) == port]


def run_editor_command(args: list[str], cwd) -> None:
    """Run a documented ``hydronet edit`` command: it starts, serves its page to the token,
    refuses it without, writes nothing, and stops on a signal."""
    from .editor_helpers import start_editor, stop_editor
    before = sorted(p.name for p in cwd.iterdir())
    proc, url = start_editor(args, cwd)
    try:
        assert _status(url)[0] == 200
        assert _status(url.split("?")[0])[0] == 403
    finally:
        stop_editor(proc)
    assert sorted(p.name for p in cwd.iterdir()) == before


DOC_COMMANDS = [line.split(" # ")[0].strip() for line in
                (ROOT / "docs" / "editor.md").read_text().splitlines()
                if line.startswith("hydronet edit")]


@pytest.mark.parametrize("line", DOC_COMMANDS)
def test_the_guides_commands_run(line, tmp_path):
    (tmp_path / "circuits").symlink_to(ROOT / "circuits")
    run_editor_command(shlex.split(line)[2:], tmp_path)


def _edit(args, cwd, timeout=60):
    return subprocess.run([sys.executable, "-m", "hydronet", "edit", *args, "--no-browser"],
                          cwd=cwd, capture_output=True, text=True, timeout=timeout)


def test_a_port_in_use_is_bad_input(tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        result = _edit(["--port", str(port)], tmp_path)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert f"--port {port}" in result.stderr and "in use" in result.stderr


def test_a_broken_file_opens_with_its_error_and_is_not_written(tmp_path):
    from .editor_helpers import start_editor, stop_editor
    broken = tmp_path / "broken.toml"
    broken.write_text("[suspension\nname = 'x'\n")
    before = broken.stat().st_mtime_ns
    proc, url = start_editor(["broken.toml"], tmp_path)
    try:
        assert _status(url)[0] == 200
    finally:
        stop_editor(proc)
    assert broken.read_text() == "[suspension\nname = 'x'\n"
    assert broken.stat().st_mtime_ns == before
    assert "error:" in proc.startup and "not valid TOML" in proc.startup
    assert "broken.toml" in proc.startup


def test_the_message_of_a_broken_file_is_printed(tmp_path):
    from hydronet.cli.edit import _opened
    (tmp_path / "broken.toml").write_text("[suspension\nname = 'x'\n")
    text, where, error = _opened(str(tmp_path / "broken.toml"))
    assert text is None and "not valid TOML" in error and "broken.toml" in error


def test_without_the_edit_extra_it_says_how_to_install_it(tmp_path):
    code = ("import sys; sys.modules['panel'] = None; from hydronet.cli import main; "
            "sys.exit(main(['edit', '--no-browser']))")
    result = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert "edit extra" in result.stderr and "pip install" in result.stderr


# -- fuzz: broken and mutated files through the whole editor pipeline -----------------------
def _pipeline(text: str, where: str) -> None:
    """Open, lay out, write, check, edit and undo: only HydronetError may come out, the text
    always reads back to the tables, and undoing every edit gives the text back."""
    import os
    import warnings

    from hydronet.editor.graph import flow_graph, schematic_positions
    same = lambda a, b: json.dumps(a, sort_keys=True, default=str) == \
        json.dumps(b, sort_keys=True, default=str)  # noqa: E731 - NaN equals NaN here
    try:
        doc = CircuitDocument(text, where)
    except HydronetError:
        return
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            flow_graph(doc, *schematic_positions(doc))
            assert same(tomllib.loads(doc.text()), doc.data)
            assert isinstance(quick_check(doc.text(), where), dict)
            if doc.components:
                doc.rename(next(iter(doc.components)), "zz_renamed")
                doc.add_net()
                doc.add_component("valve")
                assert same(tomllib.loads(doc.text()), doc.data)
                while doc.undo():
                    pass
                assert doc.text() == text, os.path.basename(where)
        except HydronetError:
            pass


BAD_FILES = sorted((ROOT / "tests" / "data" / "bad").glob("*.toml"))


@pytest.mark.parametrize("path", BAD_FILES, ids=[p.stem for p in BAD_FILES])
def test_every_bad_file_opens_or_is_refused_cleanly(path):
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        pytest.skip("not UTF-8: the loader refuses it before the editor sees it")
    _pipeline(text, str(path))


def test_mutated_circuit_files_go_through_the_editor_cleanly():
    import random

    from .mutate import mutate
    rng = random.Random(26)
    for _ in range(60):
        path = rng.choice([CIRCUITS / f"{n}.toml" for n in SHIPPED])
        _pipeline(mutate(path.read_text(), rng), str(path))
