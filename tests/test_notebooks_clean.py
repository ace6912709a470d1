"""The notebooks are MyST Markdown text notebooks (jupytext): one source per notebook, readable
as text, with no outputs; each has a `parameters` cell, and every chapter has its notebook
(each runs as a test through nbmake on the copy `make test` converts under build/)."""
import re
from pathlib import Path

import jupytext
import pytest

from pacman_lab.core.chapters import CHAPTERS
from pacman_lab.core.paths import NOTEBOOKS

SOURCES = sorted(NOTEBOOKS.glob("*.md"))


def test_every_chapter_has_a_notebook():
    names = {p.name for p in SOURCES}
    missing = [c.notebook for c in CHAPTERS if c.notebook not in names]
    assert not missing, f"chapters without a notebook: {missing}"
    assert "00_models.md" in names


def test_one_source_per_notebook():
    assert not list(NOTEBOOKS.glob("*.ipynb")), "notebooks/ holds .ipynb files: the sources are the .md files"
    assert not (NOTEBOOKS / "_make").exists(), "notebooks/_make: generator scripts are a second copy of the cells"


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: p.name)
def test_notebook_source_is_clean(path: Path):
    text = path.read_text()
    assert text.startswith("---\njupytext:"), f"{path.name}: no jupytext header"
    nb = jupytext.reads(text, fmt="md:myst")
    assert nb.metadata["kernelspec"]["name"] == "python3", f"{path.name}: kernel {nb.metadata['kernelspec']}"
    assert nb.cells and nb.cells[0].cell_type == "markdown" and nb.cells[0].source.startswith("# "), (
        f"{path.name}: a notebook opens with its title")
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code, f"{path.name}: no code cell"
    assert any("parameters" in c.metadata.get("tags", []) for c in code), f"{path.name}: no cell tagged 'parameters'"
    # the source survives a round trip unchanged (what JupyterLab saves is what is committed), but
    # for the header's jupytext version, which each jupytext release writes as its own
    def body(t: str) -> str:
        return re.sub(r"(?m)^    jupytext_version: .*\n", "", t)

    assert body(jupytext.writes(nb, fmt="md:myst")) == body(text), f"{path.name}: not in jupytext's canonical form"
