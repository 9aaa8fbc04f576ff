"""``hydronet edit`` in a real browser: RHIS drawn from an empty corner set with the mouse.

pytest-playwright drives the Debian ``chromium`` package (``.ci/run`` installs it; browser
downloads are not available). The test opens the editor on a new file, builds RHIS from the
palette by clicking and dragging, reads the live panel, breaks and rewires connections,
saves, and checks the saved file against the shipped RHIS. Every request the page makes
must go to the editor itself (it works offline).
"""
from __future__ import annotations

import json
import tomllib

import pytest

from .conftest import ROOT
from .editor_helpers import (
    CHROMIUM,
    add_part,
    block_outside,
    click_button,
    delete_edge,
    connect,
    live_value,
    node,
    panel_text,
    start_editor,
    stop_editor,
    wait_state,
)

pytest.importorskip("panel_reactflow")
pytest.importorskip("pytest_playwright")
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (Debian: "
                                "apt-get install chromium)")

WIRING = {"A": ["cyl_FL.top", "cyl_RL.top", "cyl_FR.bottom", "cyl_RR.bottom", "acc_A.port"],
          "B": ["cyl_FR.top", "cyl_RR.top", "cyl_FL.bottom", "cyl_RL.bottom", "acc_B.port"]}
"""RHIS's nets (circuits/rhis.toml)."""


@pytest.fixture(scope="session")
def browser_type_launch_args(browser_type_launch_args):
    return {**browser_type_launch_args, "executable_path": CHROMIUM,
            "args": ["--no-sandbox", "--disable-gpu"]}


@pytest.fixture(scope="session")
def browser_context_args(browser_context_args):
    return {**browser_context_args, "viewport": {"width": 1600, "height": 1000}}


def test_a_shipped_circuit_opens_laid_out_as_draw_lays_it_out(page, tmp_path):
    """RHIS opens with every part and net on the canvas, none overlapping another, each line
    from its port to its net; the screenshot is docs/images/editor.png
    (``HYDRONET_EDITOR_SCREENSHOT=docs/images/editor.png`` writes it there)."""
    import os
    import shutil

    from hydronet import load_circuit
    proc, url = start_editor(["rhis"], tmp_path)
    try:
        refused = block_outside(page)
        page.goto(url)
        wait_state(page, "exact", 60_000)
        circuit = load_circuit("rhis")
        names = list(circuit.components) + [f"net:{n}" for n in circuit.network.nets]
        boxes = {n: node(page, n).bounding_box() for n in names}
        assert all(boxes.values())
        for i, a in enumerate(names):
            for b in names[i + 1:]:
                p, q = boxes[a], boxes[b]
                apart = (p["x"] + p["width"] <= q["x"] or q["x"] + q["width"] <= p["x"] or
                         p["y"] + p["height"] <= q["y"] or q["y"] + q["height"] <= p["y"])
                assert apart, f"{a} overlaps {b}"
        for net, ports in circuit.network.nets.items():
            for port in ports:
                assert page.locator(f'[data-testid="rf__edge-{port}"]').count() == 1
        node(page, "acc_A").click()
        page.locator(".hn-field-volume input").wait_for()
        shot = tmp_path / "editor.png"
        page.screenshot(path=str(shot))
        if os.environ.get("HYDRONET_EDITOR_SCREENSHOT"):
            shutil.copy(shot, os.environ["HYDRONET_EDITOR_SCREENSHOT"])
        assert refused == []
    finally:
        stop_editor(proc)


def _check_dict(path):
    from hydronet import check, load_circuit
    data = check(load_circuit(path)).to_dict()
    for key in ("name", "claims", "expect", "expect_reasons", "passed"):
        data.pop(key)
    return data


def test_draw_rhis_from_an_empty_corner_set(page, tmp_path):
    from hydronet import load_circuit, mode_stiffness
    from hydronet.circuit.library import resolve

    proc, url = start_editor(["drawn.toml"], tmp_path)
    try:
        refused = block_outside(page)
        page.goto(url)
        node(page, "spring_F").wait_for(timeout=60_000)
        wait_state(page, "exact", 60_000)
        parts = {"cyl_FL": "+ cylinder", "cyl_FR": "+ cylinder", "cyl_RL": "+ cylinder",
                 "cyl_RR": "+ cylinder", "acc_A": "+ accumulator", "acc_B": "+ accumulator",
                 "net:A": "+ net", "net:B": "+ net"}
        for name, button in parts.items():
            add_part(page, button, name)
        # one value typed into the side form: a bad one is refused at the field
        node(page, "acc_A").click()
        field = page.locator(".hn-field-volume input")
        field.fill("-1")
        field.press("Enter")
        page.get_by_text("not accepted").first.wait_for(timeout=30_000)
        field.fill("3.2e-4")
        field.press("Enter")
        page.locator(".react-flow__pane").click(position={"x": 30, "y": 30})
        for net, ports in WIRING.items():
            for port in ports:
                connect(page, port, net)
        wait_state(page, "exact", 30_000)
        shipped = mode_stiffness(load_circuit("rhis")).stiffness
        for mode in ("roll", "warp", "bounce", "pitch"):
            got = live_value(page, f"stiffness.{mode}")
            assert got == pytest.approx(shipped[mode], rel=1e-9), mode
        text = panel_text(page)
        assert "decoupled: no off-diagonal stiffness term" in text

        # rewire: cyl_FL's top chamber into net B couples the modes
        connect(page, "cyl_FL.top", "B")
        wait_state(page, "exact", 30_000)
        assert "coupled:" in panel_text(page)
        click_button(page, "Undo")
        wait_state(page, "exact", 30_000)
        assert "decoupled: no off-diagonal" in panel_text(page)
        assert live_value(page, "stiffness.roll") == pytest.approx(shipped["roll"], rel=1e-9)

        # break a connection: the panel names the element and greys the last valid result
        delete_edge(page, "cyl_RR.top")
        text = panel_text(page)
        assert "cyl_RR" in text and "not connected" in text
        assert page.locator('.hn-live-panel [data-state="stale"]').count() == 1
        click_button(page, "Undo")
        wait_state(page, "exact", 30_000)

        click_button(page, "Save")
        page.get_by_text("saved").first.wait_for(timeout=30_000)
        assert refused == [], f"the page reached outside the editor: {refused}"
    finally:
        page.screenshot(path=str(tmp_path / "last.png"))
        stop_editor(proc)
    saved = tmp_path / "drawn.toml"
    mine, theirs = load_circuit(saved), load_circuit("rhis")
    assert {n: sorted(p) for n, p in mine.network.nets.items()} == \
        {n: sorted(p) for n, p in theirs.network.nets.items()}
    for name, comp in theirs.components.items():
        assert type(mine.components[name]) is type(comp)
        assert mine.components[name].values == comp.values, name
    assert set(mine.components) == set(theirs.components)
    assert json.dumps(_check_dict(saved), sort_keys=True) == \
        json.dumps(_check_dict(resolve("rhis")), sort_keys=True)
    assert tomllib.loads(saved.read_text())["suspension"]["vehicle"] == "suv-7dof"


def test_a_broken_file_shows_its_error_and_cannot_be_overwritten(page, tmp_path):
    broken = tmp_path / "broken.toml"
    broken.write_text("[suspension\nname = 'x'\n")
    proc, url = start_editor(["broken.toml"], tmp_path)
    try:
        page.goto(url)
        message = page.locator(".hn-message").first
        message.wait_for(timeout=60_000)
        assert "not valid TOML" in message.inner_text() and "broken.toml" in message.inner_text()
        assert page.get_by_role("button", name="Save", exact=True).is_disabled()
        save_as = page.locator("input[placeholder='new-circuit.toml']")
        save_as.fill("other.toml")
        save_as.press("Enter")
        page.get_by_text("nothing to save").first.wait_for(timeout=30_000)
    finally:
        stop_editor(proc)
    assert broken.read_text() == "[suspension\nname = 'x'\n"
    assert not (tmp_path / "other.toml").exists()


def test_save_as_refuses_a_path_outside_the_working_folder(page, tmp_path):
    proc, url = start_editor(["rhis"], tmp_path)
    try:
        page.goto(url)
        wait_state(page, "exact", 60_000)
        save_as = page.locator("input[placeholder='new-circuit.toml']")
        save_as.fill("../outside.toml")
        save_as.press("Enter")
        page.get_by_text("outside the folder the editor was started in").first.wait_for(
            timeout=30_000)
        save_as.fill("inside.toml")
        save_as.press("Enter")
        page.get_by_text("saved").first.wait_for(timeout=30_000)
    finally:
        stop_editor(proc)
    assert not (tmp_path.parent / "outside.toml").exists()
    assert load_circuit_text(tmp_path / "inside.toml") == \
        (ROOT / "circuits" / "rhis.toml").read_text()


def load_circuit_text(path):
    from hydronet import load_circuit
    load_circuit(path)  # it loads
    return path.read_text()
