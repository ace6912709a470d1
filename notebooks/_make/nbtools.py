"""Write a notebook from a list of cells: output-free, with cell ids and minimal metadata.

Used by the ``make_XX.py`` scripts that generate the chapter notebooks, so every notebook has
the same clean shape (the test ``tests/test_notebooks_clean.py`` enforces it).
"""
from __future__ import annotations

import hashlib
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook


def md(text: str):
    return ("md", text.strip("\n"))


def code(text: str, *tags: str):
    return ("code", text.strip("\n"), tags)


def write_notebook(path: Path, cells: list) -> Path:
    """Write ``cells`` (from :func:`md` and :func:`code`) to ``path``; ids are content hashes."""
    nb = new_notebook()
    nb.metadata = {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"},
                   "language_info": {"name": "python"}}
    seen: set[str] = set()
    for i, c in enumerate(cells):
        cell = new_markdown_cell(c[1]) if c[0] == "md" else new_code_cell(c[1])
        if c[0] == "code" and c[2]:
            cell.metadata["tags"] = list(c[2])
        cid = hashlib.sha1(f"{i}:{c[1]}".encode()).hexdigest()[:8]
        while cid in seen:
            cid = hashlib.sha1(cid.encode()).hexdigest()[:8]
        seen.add(cid)
        cell["id"] = cid
        nb.cells.append(cell)
    nbformat.validate(nb)
    path = Path(path)
    nbformat.write(nb, path)
    return path


def parameter_cells(params_cls: str = "Params") -> list:
    """The cell tagged ``parameters`` (the run mode) and the cell that picks ``Params`` for it:
    the same two cells open every chapter notebook."""
    return [
        code("from pacman_lab.core import modes\nMODE = modes.current_mode()", "parameters"),
        code(f"params = modes.params_for({params_cls}, MODE)\nparams"),
    ]


def closing_cells() -> list:
    """The results check (invariants asserted, claims reported) and the provenance: the same
    closing cells end every chapter notebook."""
    return [
        code("from pacman_lab.core.report import assert_checks\n\n"
             "display(Markdown(assert_checks(results.checks(MODE))))"),
        md("## Provenance"),
        code("display(Markdown(provenance_markdown(provenance(mode=MODE, seed=params.seed))))"),
    ]
