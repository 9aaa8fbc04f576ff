"""Driving ``hydronet edit`` in tests and benchmarks: start it, and work its page.

The page is driven as a user drives it, with the mouse: palette buttons are clicked, a
connection is a drag from a port's handle to a net's handle, an edge is picked by clicking
a point on its drawn path.
"""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def start_editor(args: list[str], cwd: Path, timeout: float = 90.0):
    """``hydronet edit ARGS --no-browser --port 0`` in a subprocess; returns (proc, url)."""
    proc = subprocess.Popen([sys.executable, "-m", "hydronet", "edit", *args, "--no-browser",
                             "--port", "0"], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    deadline = time.monotonic() + timeout
    lines = []
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            if proc.poll() is not None:
                break
            continue
        lines.append(line)
        m = re.search(r"open (http://127\.0\.0\.1:\d+/\?token=\S+)", line)
        if m:
            proc.startup = "".join(lines)  # what it printed before the URL
            return proc, m.group(1)
    proc.kill()
    raise RuntimeError("hydronet edit did not start:\n" + "".join(lines))


def stop_editor(proc) -> None:
    proc.terminate()
    try:
        proc.wait(15)
    except subprocess.TimeoutExpired:
        proc.kill()


def block_outside(page) -> list[str]:
    """Refuse every request that does not go to the editor; returns the refused URLs."""
    refused: list[str] = []

    def route(r):
        if r.request.url.startswith(("http://127.0.0.1", "ws://127.0.0.1", "data:", "blob:")):
            r.continue_()
        else:
            refused.append(r.request.url)
            r.abort()
    page.route("**/*", route)
    return refused


def click_button(page, name: str) -> None:
    page.get_by_role("button", name=name, exact=True).click()


def add_part(page, button: str, name: str, tries: int = 3) -> None:
    """Click a palette button and wait for the part ``name`` it adds to be drawn.

    One click at a time, as a person adds parts: each waits for the last to appear. On a
    loaded machine a click can reach the page while it is redrawing and be lost; the button
    is clicked again only when no new part appeared in 20 s. Should the server still answer
    the first click after that, the part is added twice and the test's later checks fail:
    the retry can make a test fail, never pass wrongly.
    """
    from playwright.sync_api import TimeoutError as PlaywrightTimeout
    nodes = page.locator(".react-flow__node")
    for attempt in range(tries):
        before = nodes.count()
        click_button(page, button)
        try:
            node(page, name).wait_for(timeout=20_000)
            return
        except PlaywrightTimeout:
            if attempt == tries - 1 or nodes.count() > before:
                raise


def node(page, name: str):
    return page.locator(f'.react-flow__node[data-id="{name}"]')


def handle(page, name: str, port: str):
    return page.locator(f'.react-flow__node[data-id="{name}"] '
                        f'.react-flow__handle[data-handleid="{port}"]')


def drag(page, source, target) -> None:
    a, b = source.bounding_box(), target.bounding_box()
    page.mouse.move(a["x"] + a["width"] / 2, a["y"] + a["height"] / 2)
    page.mouse.down()
    page.mouse.move(b["x"] + b["width"] / 2, b["y"] + b["height"] / 2, steps=12)
    page.mouse.up()


def edge(page, port: str):
    return page.locator(f'[data-testid="rf__edge-{port}"]')


def connect(page, port: str, net: str, timeout: float = 30_000) -> None:
    """Drag ``component.port`` onto the net and wait for the line the document draws."""
    name, _, which = port.partition(".")
    drag(page, handle(page, name, which), handle(page, f"net:{net}", "port"))
    edge(page, port).wait_for(timeout=timeout)


def click_edge(page, port: str) -> None:
    """Click a line (the click event on the line itself: lines run under nodes)."""
    edge(page, port).dispatch_event("click")


def delete_edge(page, port: str, state: str = "invalid", tries: int = 3) -> None:
    """Select a line and press Delete until the live panel shows ``state``: on a loaded
    machine the canvas may redraw its lines (after an undo) between the click and the key,
    and the redrawn line is not selected; a person would click it again."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout
    for attempt in range(tries):
        if attempt == 0 or edge(page, port).count():   # not yet deleted: select it again
            click_edge(page, port)
            page.keyboard.press("Delete")
        try:
            wait_state(page, state, 15_000 if attempt < tries - 1 else 30_000)
            return
        except PlaywrightTimeout:
            if attempt == tries - 1:
                raise


def live_value(page, quantity: str) -> float:
    cell = page.locator(f'.hn-live-panel [data-quantity="{quantity}"]').first
    return float(cell.get_attribute("data-value"))


def wait_state(page, state: str, timeout: float = 30_000) -> None:
    """Wait until the live panel's state is ``exact``, ``numeric``, ``invalid``, ..."""
    page.locator(f'.hn-live-panel [data-state="{state}"]').first.wait_for(timeout=timeout)


def panel_text(page) -> str:
    return page.locator(".hn-live-panel .hn-live").first.inner_text()


FIND = """(sel) => { const walk = (root) => { const q = root.querySelector(sel); if (q) return q;
  for (const e of root.querySelectorAll('*')) if (e.shadowRoot) { const r = walk(e.shadowRoot);
  if (r) return r; } return null; }; return walk(document); }"""


def timed(page, act, selector: str, timeout: float = 60_000) -> float:
    """Seconds from ``act()`` until ``selector`` is in the page, timed inside the page (each
    animation frame), so the figure is what the user sees, not the test's polling."""
    start = page.evaluate("() => performance.now()")
    act()
    page.wait_for_function(f"""(sel) => {{ const el = ({FIND})(sel);
        if (el && !window.__hn_seen) window.__hn_seen = performance.now();
        return !!el; }}""", arg=selector, polling="raf", timeout=timeout)
    seen = page.evaluate("() => { const t = window.__hn_seen; window.__hn_seen = null; "
                         "return t; }")
    return (seen - start) / 1000
