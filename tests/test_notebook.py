"""The bundled notebook examples/hdd_3disk.ipynb runs from top to bottom in a real Jupyter
kernel (nbclient + ipykernel, from the ``test`` extra) and shows what it says it shows."""

from __future__ import annotations

import signal
from pathlib import Path

import pytest

NOTEBOOK = Path(__file__).resolve().parents[1] / "examples" / "hdd_3disk.ipynb"


def test_the_example_notebook_executes_and_draws_its_pictures(tmp_path: Path) -> None:
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(
        nb,
        timeout=300,
        kernel_name="python3",
        resources={"metadata": {"path": str(NOTEBOOK.parent)}},
    )
    previous = signal.getsignal(signal.SIGINT)
    try:
        client.execute()
    finally:
        # jupyter_client's kernel manager installs its own SIGINT handler in this process and
        # leaves it: the Ctrl-C tests that run after this one in the same worker need theirs
        signal.signal(signal.SIGINT, previous)
    code = [c for c in nb.cells if c.cell_type == "code"]
    errors = [o for c in code for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert errors == []
    images = [o for c in code for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
    assert len(images) == 2  # the Campbell diagram and the mode shape
    text = "".join(str(o.get("data", {}).get("text/plain", "")) for c in code for o in c.outputs)
    assert "U(0,1)b" in text and "B(0,0)" in text
