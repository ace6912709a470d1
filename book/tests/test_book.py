"""The book builds, strictly, from the notebooks `make test` just executed, and each chapter
page holds its figures. Runs last in `make test` (see the Makefile)."""
import html
import os
import re
import sys
from pathlib import Path

import pytest

BOOK = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(BOOK))
import build as book_build  # noqa: E402

from pacman_lab.core.chapters import CHAPTERS  # noqa: E402


@pytest.fixture(scope="module")
def built():
    src = os.environ.get("PACMAN_LAB_BOOK_SRC")
    if not src:
        pytest.fail("PACMAN_LAB_BOOK_SRC is not set: run this test through `make test`, which executes "
                    "the notebooks into build/executed/fast first")
    out = Path(os.environ.get("PACMAN_LAB_BOOK_OUT", BOOK.parent / "build" / "book-fast"))
    stats = book_build.build(Path(src), out, "fast")
    return out / "html", stats


def test_index_lists_every_chapter(built):
    html_dir, stats = built
    index = (html_dir / "index.html").read_text()
    for ch in CHAPTERS:
        assert ch.section in index, ch.name
    assert "execution time" in index


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda c: c.name)
def test_chapter_page_has_figures(built, chapter):
    html_dir, stats = built
    page = html_dir / (Path(chapter.notebook).stem + ".html")
    assert page.exists(), f"{page} missing: is {chapter.notebook} in notebooks/?"
    text = page.read_text()
    images = re.findall(r"<img [^>]*src=\"[^\"]+\"", text)
    assert len(images) >= 1, f"{page.name} has no figure"
    assert "Traceback" not in text


#: chapters whose runs export meshcat scenes (A.7's planar motions are matplotlib animations)
MESHCAT_CHAPTERS = ("softhand_grasping", "box_grasping", "soft_rrt", "handoff_planning")


@pytest.mark.parametrize("chapter", [c for c in CHAPTERS if c.name in MESHCAT_CHAPTERS], ids=lambda c: c.name)
def test_chapter_page_shows_its_3d_scenes(built, chapter):
    html_dir, stats = built
    stem = Path(chapter.notebook).stem
    assert stats[stem]["scenes"] >= 1, f"{stem}.html shows none of the chapter's meshcat scenes"


def test_meshcat_viewer_is_shared(built):
    html_dir, stats = built
    scenes = sum(s["scenes"] for s in stats.values())
    assert scenes >= len(CHAPTERS), f"only {scenes} meshcat scenes in the book"
    js = html_dir / "_static" / "meshcat_viewer.js"
    assert js.exists() and js.stat().st_size > 100_000
    from pacman_lab.viz import viewer_script

    head = viewer_script()[:2000]
    for page in html_dir.glob("*.html"):
        text = page.read_text()
        assert head not in text and html.escape(head, quote=True) not in text, f"{page.name} embeds the viewer script"
