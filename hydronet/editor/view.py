"""The live panel as HTML: mode stiffness, certificate, claims, pressures and modes.

Built from the plain results of :mod:`hydronet.editor.live`. Every number carries its unit
and the definition it follows; each value cell also holds the exact number in a
``data-value`` attribute (``data-quantity="stiffness.roll"``), for tests and for copying.
While the exact pass is still running, the certificate shows the quick pass's numerical
verdict and says so; when the circuit being drawn is invalid, the panel names the problems
and keeps the last valid result beneath them, greyed out.

Stage: editor; may import the stages below.
"""
from __future__ import annotations

from html import escape

from hydronet.circuit.modes import MODES, UNITS
from hydronet.statics.check import stiffness_verdict

STYLE = """
.hn-live{font:13px/1.35 system-ui,sans-serif;color:#222}
.hn-live h4{margin:10px 0 4px;font-size:13px}
.hn-live table{border-collapse:collapse;width:100%}
.hn-live td,.hn-live th{padding:1px 4px;text-align:right;border-bottom:1px solid #eee}
.hn-live td:first-child,.hn-live th:first-child{text-align:left}
.hn-stale{opacity:.45}
.hn-problems{color:#b00020;margin:4px 0;padding-left:18px}
.hn-ok{color:#1b7f3b}.hn-bad{color:#b00020}.hn-note{color:#666;font-size:12px}
"""


def _num(value: float, digits: int = 6) -> str:
    return f"{value:,.{digits}g}" if abs(value) < 1e15 else f"{value:.{digits}g}"


def _cell(quantity: str, value: float, digits: int = 6) -> str:
    return (f'<td data-quantity="{escape(quantity)}" data-value="{float(value)!r}">'
            f"{_num(value, digits)}</td>")


def live_html(quick: dict | None, exact: dict | None, last_valid: dict | None = None,
              checking: bool = False, generation: int = 0) -> str:
    """The live panel for the latest results.

    Parameters
    ----------
    quick : dict or None
        The latest :func:`~hydronet.editor.live.quick_check` result (None: none yet).
    exact : dict or None
        The :func:`~hydronet.editor.live.exact_check` result of the same text, or None
        while it runs.
    last_valid : dict or None
        ``{"quick": ..., "exact": ...}`` of the last circuit that loaded, shown greyed out
        under the problems of an invalid one.
    checking : bool
        Whether a newer edit is being checked.
    generation : int
        The edit the results belong to (``data-generation``: 1 for the file as opened,
        one more for each edit).

    Returns
    -------
    str
    """
    parts = [f"<style>{STYLE}</style>", f'<div class="hn-live" data-generation="{generation}">']
    if quick is None:
        parts.append('<p class="hn-note">checking...</p></div>')
        return "".join(parts)
    if not quick.get("ok"):
        parts.append('<p class="hn-bad" data-state="invalid"><b>Invalid circuit</b>: '
                     "the panel below is the last valid one</p>")
        parts.append('<ul class="hn-problems">' + "".join(
            f"<li>{escape(p)}</li>" for p in quick["problems"]) + "</ul>")
        if last_valid:
            parts.append('<div class="hn-stale" data-state="stale">'
                         + _result(last_valid["quick"], last_valid.get("exact")) + "</div>")
    else:
        state = "checking" if checking else ("exact" if exact else "numeric")
        parts.append(f'<div data-state="{state}">' + _result(quick, exact) + "</div>")
    parts.append("</div>")
    return "".join(parts)


def _result(quick: dict, exact: dict | None) -> str:
    out = []
    out.append(f'<p><b>{escape(str(quick["name"]))}</b> <span class="hn-note">'
               f'quick pass {1000 * quick["seconds"]:.0f} ms'
               + (f', exact pass {1000 * exact["seconds"]:.0f} ms' if exact and exact.get("ok")
                  else ", exact pass running") + "</span></p>")
    for w in quick.get("warnings", []):
        out.append(f'<p class="hn-note">warning: {escape(w)}</p>')
    stiffness = exact["stiffness"] if exact and exact.get("ok") else quick["stiffness"]
    springs = exact["springs"] if exact and exact.get("ok") else quick["springs"]
    out.append("<h4>Mode stiffness (thesis eqs 3.1-3.4)</h4><table><tr><th>mode</th>"
               "<th>springs alone</th><th>whole suspension</th><th>unit</th></tr>")
    for m in MODES:
        out.append(f"<tr><td>{m}</td>" + _cell(f"springs.{m}", springs[m])
                   + _cell(f"stiffness.{m}", stiffness[m]) + f"<td>{UNITS[m]}</td></tr>")
    out.append("</table>")
    out.append(_certificate(quick, exact))
    out.append(_claims(exact))
    out.append("<h4>Static pressures</h4>")
    if quick["pressures"]:
        out.append("<table><tr><th>fluid volume</th><th>nets</th><th>pressure</th>"
                   "<th>set by</th></tr>")
        for p in quick["pressures"]:
            out.append(f"<tr><td>{escape(p['volume'])}</td><td>{escape(', '.join(p['nets']))}"
                       f"</td>" + _cell(f"pressure.{p['volume']}", p["pressure"] / 1e5, 4)
                       + ' bar' + f"<td>{'the load' if p['load_bearing'] else 'the file'}"
                       "</td></tr>")
        out.append("</table>")
    else:
        out.append('<p class="hn-note">no fluid volumes</p>')
    out.append("<h4>Lowest modes (7-DOF vehicle, linear)</h4>")
    if quick["modes"]:
        out.append("<table><tr><th>mode</th><th>frequency (Hz)</th><th>damping ratio</th>"
                   "</tr>")
        for i, m in enumerate(quick["modes"]):
            out.append(f"<tr><td>{escape(m['name'])}</td>"
                       + _cell(f"mode.{i}.frequency_hz", m["frequency_hz"], 4)
                       + _cell(f"mode.{i}.damping_ratio", m["damping_ratio"], 3) + "</tr>")
        out.append("</table>")
    else:
        out.append(f'<p class="hn-note">{escape(quick.get("modal_note") or "none")}</p>')
    return "".join(out)


def _certificate(quick: dict, exact: dict | None) -> str:
    out = ["<h4>Decoupling certificate (Phi^T K_i Phi, N/m)</h4>"]
    if exact and exact.get("ok"):
        out.append(f'<p data-quantity="verdict" data-exact="true">{escape(exact["verdict"])}'
                   "</p>")
        words = {"structural": "decoupled (structurally)", "coupled": "coupled"}
        rows = [(p["modes"], p["value"], p["status"] != "coupled",
                 words.get(p["status"]) or "decoupled, given " + p["given"])
                for p in exact["pairs"]]
    else:
        verdict = stiffness_verdict([tuple(p["modes"]) for p in quick["pairs"]
                                     if not p["decoupled"]])
        out.append(f'<p data-quantity="verdict" data-exact="false">{escape(verdict)} '
                   '<span class="hn-note">(numerical, |term| below 1e-9 of its diagonal; '
                   "the exact certificate is being derived)</span></p>")
        rows = [(p["modes"], p["value"], p["decoupled"],
                 "numerically zero" if p["decoupled"] else "coupled") for p in quick["pairs"]]
    out.append("<table><tr><th>pair</th><th>term</th><th>verdict</th></tr>")
    for modes, value, ok, said in rows:
        pair = "-".join(modes)
        out.append(f"<tr><td>{pair}</td>" + _cell(f"pair.{pair}", value)
                   + f'<td class="{"hn-ok" if ok else "hn-bad"}">{escape(said)}</td></tr>')
    out.append("</table>")
    return "".join(out)


def _claims(exact: dict | None) -> str:
    out = ["<h4>Claims ([expect])</h4>"]
    if exact and not exact.get("ok"):
        out.append('<ul class="hn-problems">' + "".join(
            f"<li>{escape(p)}</li>" for p in exact["problems"]) + "</ul>")
        return "".join(out)
    if not exact:
        out.append('<p class="hn-note">checked with the exact certificate...</p>')
        return "".join(out)
    if not exact["claims"]:
        out.append('<p class="hn-note">the circuit makes no claims</p>')
        return "".join(out)
    out.append('<ul style="padding-left:18px;margin:0">')
    for c in exact["claims"]:
        ok = bool(c["passed"])
        out.append(f'<li class="{"hn-ok" if ok else "hn-bad"}" data-claim="{escape(c["claim"])}"'
                   f' data-holds="{str(ok).lower()}">{"holds" if ok else "FAILS"}: '
                   f'{escape(c["label"])} <span class="hn-note">({escape(c["reason"])})</span>'
                   "</li>")
    out.append("</ul>")
    return "".join(out)
