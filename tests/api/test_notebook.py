"""The tutorial notebook in examples/ runs top to bottom without an error."""

from __future__ import annotations

import pytest

from tests.api.conftest import ROOT


@pytest.mark.slow
def test_tutorial_notebook_executes():
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(ROOT / "examples" / "tutorial.ipynb", as_version=4)
    client = nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(ROOT / "examples")}}
    )
    client.execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    html = [o["data"]["text/html"] for o in outputs if "text/html" in o.get("data", {})]
    assert any("gvfit-result" in h for h in html)  # the FitResult's _repr_html_ was shown
    assert any(o.get("data", {}).get("image/png") for o in outputs)  # the plot
