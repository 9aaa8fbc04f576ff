"""Editor benchmark (issue 26): how soon the live panel answers an edit.

Run: ``python benchmarks/bench_editor.py [--quick]``. For every shipped circuit, starts
``hydronet edit`` on a copy, opens it in headless Chromium (the Debian package) and makes
two edits through the page as a user does: a value typed into the side form (the first
numeric parameter of the first component that has one, times 1.05, then Enter) and a
component added from the palette (a damper at every corner: it carries no static load, so the circuit stays valid), and an empty net
added from the palette (the circuit becomes invalid: the panel names the net). Each figure is the time from the key press
or click until the panel shows the result of that edit, measured inside the page (checked at
every animation frame): the quick pass (mode
stiffness, numerical certificate, pressures, modes) and the exact pass (the symbolic
certificate and the claims). The aim: the live panel updates within 1 s of an edit for
every shipped circuit on the 2-core machine. Also printed: the passes' own times inside
the workers. Needs the ``edit`` extra, playwright and chromium; says so and exits 0
without them.
"""
from __future__ import annotations

import re
import shutil
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def _first_number(text: str) -> tuple[str, str, float]:
    """The first numeric parameter whose 5 % change keeps the circuit valid."""
    from hydronet.circuit.components import REGISTRY
    from hydronet.editor.document import CircuitDocument
    from hydronet.editor.live import quick_check
    from hydronet.errors import HydronetError
    for name, table in tomllib.loads(text).get("components", {}).items():
        for p in REGISTRY[table["type"]].params:
            value = table.get(p.name)
            if p.kind == "number" and isinstance(value, (int, float)) and value > 0:
                doc = CircuitDocument(text)
                try:
                    doc.set_value(name, p.name, repr(value * 1.05))
                except HydronetError:
                    continue
                if quick_check(doc.text())["ok"]:
                    return name, p.name, float(value)
    raise RuntimeError("no numeric parameter")


def _generation(page) -> int:
    return int(page.locator(".hn-live-panel .hn-live").first.get_attribute("data-generation"))


def _selector(generation: int, state: str | None = None) -> str:
    """The live panel showing one edit's result (in one state)."""
    sel = f'.hn-live[data-generation="{generation}"]'
    return sel + (f' [data-state="{state}"]' if state else "")


def main() -> None:
    quick = "--quick" in sys.argv
    import importlib.util
    try:
        from playwright.sync_api import sync_playwright
        if importlib.util.find_spec("panel_reactflow") is None:
            raise ImportError("panel_reactflow")
    except ImportError:
        print("bench_editor: the edit extra or playwright is not installed; nothing measured")
        return
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        print("bench_editor: chromium is not installed; nothing measured")
        return
    from tests.editor_helpers import click_button, start_editor, stop_editor, timed

    names = sorted(p.stem for p in (ROOT / "circuits").glob("*.toml"))
    if quick:
        names = ["rhis", "zwhpis"]
    only = [a for a in sys.argv[1:] if not a.startswith("--")]
    names = only or names
    work = Path(__file__).resolve().parent / ".editor-bench"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir()
    rows = []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
        for name in names:
            shutil.copy(ROOT / "circuits" / f"{name}.toml", work / f"{name}.toml")
            proc, url = start_editor([f"{name}.toml"], work)
            try:
                page = browser.new_page(viewport={"width": 1600, "height": 1000})
                page.goto(url)
                page.locator('.hn-live-panel [data-state="exact"]').first.wait_for(
                    timeout=90_000)
                comp, key, value = _first_number((work / f"{name}.toml").read_text())
                page.locator(f'.react-flow__node[data-id="{comp}"]').click()
                field = page.locator(f".hn-field-{key} input")
                field.wait_for()
                field.fill(repr(value * 1.05))
                gen = _generation(page) + 1
                q = timed(page, lambda: field.press("Enter"), _selector(gen))
                e = q + timed(page, lambda: None, _selector(gen, "exact"))
                passes = page.locator(".hn-live-panel .hn-live").first.inner_text()
                gen = _generation(page) + 1
                tq = timed(page, lambda: click_button(page, "+ damper"), _selector(gen))
                te = tq + timed(page, lambda: None, _selector(gen, "exact"))
                gen = _generation(page) + 1  # an empty net: the circuit becomes invalid
                ti = timed(page, lambda: click_button(page, "+ net"),
                           _selector(gen, "invalid"))
                found = re.search(r"quick pass \d+ ms, exact pass \d+ ms", passes)
                inner = found.group(0) if found else ""
                rows.append((name, q, e, tq, te, ti, inner))
                page.close()
            except Exception:
                page.screenshot(path=str(work.parent / f"bench-editor-{name}.png"))
                print(page.locator(".hn-live-panel .hn-live").first.inner_text()[:400])
                raise
            finally:
                stop_editor(proc)
        browser.close()
    shutil.rmtree(work, ignore_errors=True)
    print("live panel after an edit, seconds from the key press or click until the page shows "
          "it; aim: within 1 s on the 2-core machine")
    print(f"{'circuit':20s} {'value: quick':>13s} {'exact':>7s} {'damper: quick':>14s} "
          f"{'exact':>7s} {'empty net: invalid':>19s}   passes in the workers (value edit)")
    for name, q, e, tq, te, ti, inner in rows:
        print(f"{name:20s} {q:13.3f} {e:7.3f} {tq:14.3f} {te:7.3f} {ti:19.3f}   {inner}")
    worst = max(max(r[1], r[3], r[5]) for r in rows)
    worst_exact = max(max(r[2], r[4]) for r in rows)
    print(f"slowest quick-pass update {worst:.3f} s; slowest exact certificate "
          f"{worst_exact:.3f} s")


if __name__ == "__main__":
    main()
