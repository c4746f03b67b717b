"""Every figure quoted in README.md, reports/benchmarks/README.md,
reports/benchmarks/lattice/README.md, reports/benchmarks/joint.md,
reports/benchmarks/edge_fits.md, reports/benchmarks/basins.md and
reports/temperature_series/README.md matches the committed JSON.

Figures are marked ``<!--claim FILE PATH [FORMAT] [*SCALE]-->figure<!--/claim-->``
(:mod:`gvfit.bench.claims`); this test reads the markdown and the JSON and times nothing.
To fix a failure, rerun the benchmark that writes the JSON and then
``python -m gvfit.bench.claims --update README.md reports/benchmarks/README.md`` (and the other
documents of ``DOCS``).
"""

from __future__ import annotations

import json
import re

import pytest

from gvfit.bench import claims

DOCS = [
    claims.ROOT / "README.md",
    claims.BENCH_DIR / "README.md",
    claims.BENCH_DIR / "lattice" / "README.md",
    claims.BENCH_DIR / "joint.md",
    claims.ROOT / "reports" / "temperature_series" / "README.md",
    claims.BENCH_DIR / "edge_fits.md",
    claims.BENCH_DIR / "basins.md",
]


def test_every_marked_figure_matches_the_committed_json():
    n, problems = claims.check(DOCS)
    assert not problems, "\n".join(problems)
    assert n >= 10  # the speed claims at least; more are added as benchmarks are tied in


def _section(text: str, heading: str) -> str:
    start = text.index(heading)
    nxt = text.find("\n## ", start + len(heading))
    return text[start:] if nxt < 0 else text[start:nxt]


@pytest.mark.parametrize(
    ("doc", "heading"),
    [
        (DOCS[0], "## Speed and accuracy"),
        (DOCS[1], "## Model evaluation"),
        (DOCS[1], "## The full fit against the sampler baselines"),
        (DOCS[1], "## Start-up"),
    ],
)
def test_speed_figures_are_all_marked(doc, heading):
    """In the speed sections, a number followed by a speed unit or a ratio sign must be a
    marked claim (so that no unchecked figure creeps back in); stated targets are exempt."""
    text = _section(doc.read_text(), heading)
    unmarked = claims.CLAIM.sub("", text)
    unmarked = re.sub(r"`[^`]*`", "", unmarked)  # commands and code
    # stated targets are not measurements
    unmarked = re.sub(r"target\s+(?:of\s+|[≤≥<>]=?\s*)[\d.,]+\s*\S+", "", unmarked)
    loose = re.findall(r"\d[\d.,]*\s*(?:×|x\b|µs|us\b|ns\b|ms\b|s\b|/s\b)", unmarked)
    assert not loose, f"{doc.name} {heading}: unmarked figures {loose}"


def test_claims_mechanism_reads_paths_selectors_and_formats(tmp_path):
    (tmp_path / "b.json").write_text(
        json.dumps(
            {"rows": [{"method": "a", "t": 1.5e-9}, {"method": "b", "t": 2e-9}], "ratio": 1234.6, "cov": [0.95, 0.02]}
        )
    )
    doc = tmp_path / "doc.md"
    doc.write_text(
        "x <!--claim b.json rows[method=b].t .1f *1e9-->9<!--/claim--> ns, "
        "<!--claim b.json ratio .0f-->1235<!--/claim-->x, <!--claim b.json cov pm-->0<!--/claim-->\n"
    )
    n, problems = claims.check([doc], tmp_path)
    assert n == 3 and len(problems) == 2 and "doc.md:1" in problems[0]
    assert claims.update(doc, tmp_path) == 2
    assert claims.check([doc], tmp_path) == (3, [])
    assert "2.0<!--/claim--> ns" in doc.read_text() and "0.95 ± 0.02" in doc.read_text()
