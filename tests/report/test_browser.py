"""The report in a real browser: headless Chromium (Debian's ``chromium``) via DevTools.

Skips only when no chromium binary is installed (CI installs it, see ``.ci/run``).
"""

from __future__ import annotations

import json

import pytest

from gvfit.report import write_report
from gvfit.report.guidance import fmt
from tests.report._cdp import Browser, find_chromium

CHROMIUM = find_chromium()
pytestmark = [
    pytest.mark.browser,
    pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (apt-get install chromium)"),
]


def test_report_loads_without_errors_images_decode_numbers_present(failed_gate_fit, synthetic, saved):
    d = saved(failed_gate_fit)
    path = write_report(d, synthetic, target_G_c=8000.0)
    G_c = json.loads((d / "result.json").read_text())["derived"]["G_c"]["median"]
    with Browser(CHROMIUM) as b:
        for domain in ("Runtime.enable", "Log.enable", "Page.enable"):
            b.call(domain)
        b.call("Page.navigate", url=path.resolve().as_uri())
        b.wait_event("Page.loadEventFired")
        images = b.evaluate(
            "Promise.all(Array.from(document.images).map(i => i.decode()"
            ".then(() => [i.naturalWidth, i.naturalHeight], e => [0, String(e)])))"
        )
        text = b.evaluate("document.body.innerText")
        banner = b.evaluate(
            "(() => { const e = document.getElementById('status-banner');"
            " if (!e) return null; const s = getComputedStyle(e);"
            " return [e.innerText, s.display, s.backgroundColor]; })()"
        )
        external = b.evaluate(
            "performance.getEntriesByType('resource').map(r => r.name).filter(n => !n.startsWith('data:'))"
        )
        errors = b.errors()
    assert errors == []
    assert len(images) == 5 and all(w > 300 and h > 100 for w, h in images), images
    assert fmt(G_c, "J/m^2") in text
    assert "E∞·ε_c²·l must rise by a factor" in text
    assert banner is not None and "NOT FINAL" in banner[0] and banner[1] != "none"
    assert banner[2] == "rgb(176, 0, 32)"
    assert external == []
