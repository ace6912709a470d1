"""Committed notebooks carry no outputs or volatile metadata, have cell ids, a `parameters`
cell, and every chapter has its notebook (each notebook runs as a test through nbmake)."""
import json
from pathlib import Path

import pytest

from pacman_lab.core.chapters import CHAPTERS
from pacman_lab.core.paths import NOTEBOOKS

NBS = sorted(NOTEBOOKS.glob("*.ipynb"))


def test_every_chapter_has_a_notebook():
    names = {p.name for p in NBS}
    missing = [c.notebook for c in CHAPTERS if c.notebook not in names]
    assert not missing, f"chapters without a notebook: {missing}"
    assert "00_models.ipynb" in names


@pytest.mark.parametrize("path", NBS, ids=lambda p: p.name)
def test_notebook_is_clean(path: Path):
    nb = json.loads(path.read_text())
    assert set(nb["metadata"]) <= {"kernelspec", "language_info"}, f"{path.name}: volatile metadata {set(nb['metadata'])}"
    tagged = False
    for cell in nb["cells"]:
        assert "id" in cell, f"{path.name}: a cell without an id"
        if cell["cell_type"] == "code":
            assert cell.get("outputs") == [], f"{path.name}: committed outputs"
            assert cell.get("execution_count") is None, f"{path.name}: committed execution counts"
            assert not (set(cell.get("metadata", {})) - {"tags"}), f"{path.name}: volatile cell metadata"
            tagged |= "parameters" in cell.get("metadata", {}).get("tags", [])
    assert tagged, f"{path.name}: no cell tagged 'parameters'"
