"""The notebooks (issue 19, item 1): committed without outputs, and each one runs.

Each notebook is executed top to bottom in a fresh kernel of this interpreter
(nbclient, ipykernel's ``python3``: jupyter_client starts it with ``sys.executable``,
so no kernel needs registering), from notebooks/ as Jupyter would, and the quickstart
also from the repository root. They simulate nothing costly: the traffic notebooks
replay copies of the committed stores with the ``stored`` executor.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

ROOT = Path(__file__).resolve().parents[1]
FOLDER = ROOT / "notebooks"
NOTEBOOKS = sorted(FOLDER.glob("*.ipynb"))
CELL_TIMEOUT = 300  # seconds per cell; each notebook takes well under a minute here


def _digests() -> dict[str, str]:
    """The committed store the notebooks replay (from copies), by content.

    Only the files the notebooks read: background runs may write other stores in
    runs/ meanwhile.
    """
    paths = [ROOT / "runs" / "ingolstadt7_softmax50.sqlite"]
    return {str(p): hashlib.sha256(p.read_bytes()).hexdigest() for p in paths}


def test_the_notebooks():
    assert [p.name for p in NOTEBOOKS] == [
        "01_quickstart.ipynb",
        "02_sensors_on_a_resco_map.ipynb",
        "03_paper_figures.ipynb",
        "04_validity.ipynb",
        "05_your_network.ipynb",
    ]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_committed_without_outputs(path):
    notebook = nbformat.read(path, as_version=4)
    nbformat.validate(notebook)
    assert notebook.metadata.kernelspec.name == "python3"
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [], f"{path.name}: a cell has outputs"
            assert cell.execution_count is None, f"{path.name}: an execution count"
        assert not cell.get("attachments"), f"{path.name}: a cell has attachments"


@pytest.mark.slow
@pytest.mark.parametrize(
    ("path", "cwd"),
    [(p, FOLDER) for p in NOTEBOOKS] + [(FOLDER / "01_quickstart.ipynb", ROOT)],
    ids=[p.stem for p in NOTEBOOKS] + ["01_quickstart-from-the-root"],
)
def test_runs_top_to_bottom(path, cwd):
    before, files = _digests(), sorted(FOLDER.iterdir())
    notebook = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(
        notebook,
        timeout=CELL_TIMEOUT,
        startup_timeout=120,
        kernel_name="python3",
        resources={"metadata": {"path": str(cwd)}},
    )
    client.execute()  # a cell that raises fails the test, naming the cell
    errors = [
        output
        for cell in notebook.cells
        for output in cell.get("outputs", [])
        if output.output_type == "error"
    ]
    assert errors == []
    images = [
        output
        for cell in notebook.cells
        for output in cell.get("outputs", [])
        if "image/png" in output.get("data", {})
    ]
    assert images, "every notebook draws a figure"
    # The committed store is read (from copies), never written.
    assert _digests() == before
    assert sorted(FOLDER.iterdir()) == files  # figures went to a scratch folder
