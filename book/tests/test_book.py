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
MESHCAT_CHAPTERS = ("softhand_grasping", "box_grasping", "oneshot_grasping", "infogain_replanning", "soft_rrt",
                    "handoff_planning")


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


# --------------------------------------------------------------------------- in a real browser
# Headless Chromium through Selenium: pages, figures, typeset maths and 3-D scenes as a reader
# sees them. CI installs Chromium (.ci/run) and sets PACMAN_LAB_REQUIRE_BROWSER=1, so there a
# missing browser fails; elsewhere these tests skip and say why.
CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
CHROMIUM_FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--no-first-run", "--disable-quic", "--enable-unsafe-swiftshader",
                  "--use-angle=swiftshader", "--window-size=1280,1000")


@pytest.fixture(scope="module")
def browser():
    missing = [p for p in (CHROMIUM, CHROMEDRIVER) if not Path(p).exists()]
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.options import Options
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        missing.append("the selenium package")
    if missing:
        why = "no " + ", ".join(missing) + " (apt-get install chromium chromium-driver)"
        if os.environ.get("PACMAN_LAB_REQUIRE_BROWSER") == "1":
            pytest.fail(why)
        pytest.skip(why)
    opts = Options()
    opts.binary_location = CHROMIUM
    for flag in CHROMIUM_FLAGS:
        opts.add_argument(flag)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=opts)
    driver.set_page_load_timeout(120)
    yield driver
    driver.quit()


def _open(browser, page: Path) -> None:
    import time

    browser.get_log("browser")  # drop what earlier pages logged
    browser.get(page.resolve().as_uri())
    for _ in range(100):  # until the images are in and MathJax has typeset the page
        state = browser.execute_script(
            "return [document.readyState, Array.from(document.images).every(i => i.complete),"
            " document.querySelectorAll('.math').length, document.querySelectorAll('mjx-container').length]")
        if state[0] == "complete" and state[1] and (state[2] == 0 or state[3] > 0):
            return
        time.sleep(0.1)


# pydata-sphinx-theme logs this on a reader's first visit (no colour mode stored yet) and falls back
# to "auto": the page is as intended, so it is not counted as an error
_THEME_FIRST_VISIT = "Got invalid theme mode: . Resetting to auto."


def _severe(browser) -> list[str]:
    return [e["message"] for e in browser.get_log("browser")
            if e["level"] == "SEVERE" and _THEME_FIRST_VISIT not in e["message"]]


@pytest.mark.parametrize("page", ["index", "00_models"] + [Path(c.notebook).stem for c in CHAPTERS])
def test_page_reads_in_a_browser(built, browser, page):
    """Every figure loads (a broken image has no width), the maths is typeset by the offline
    MathJax, and the page logs no error."""
    html_dir, _ = built
    _open(browser, html_dir / f"{page}.html")
    broken = browser.execute_script(
        "return Array.from(document.images).filter(i => !(i.naturalWidth > 0)).map(i => i.src)")
    assert broken == [], f"{page}.html: images that do not load: {broken}"
    n_math, n_typeset = browser.execute_script(
        "return [document.querySelectorAll('.math').length, document.querySelectorAll('mjx-container').length]")
    assert n_math == 0 or n_typeset > 0, f"{page}.html: {n_math} formulas, none typeset by MathJax"
    assert _severe(browser) == [], f"{page}.html logged errors"
    # internal links: every link to a file of the book names a file that is there
    links = browser.execute_script(
        "return Array.from(document.querySelectorAll('a[href]')).map(a => a.href)"
        ".filter(h => h.startsWith('file:'))")
    from urllib.parse import unquote, urlparse

    dead = sorted({h for h in links if not Path(unquote(urlparse(h).path)).exists()})
    assert dead == [], f"{page}.html: links to missing files: {dead}"
    # a picture of the page for a reader of the CI log: build/book-*/screenshots/<page>.png
    shots = html_dir.parent / "screenshots"
    shots.mkdir(exist_ok=True)
    browser.save_screenshot(str(shots / f"{page}.png"))


@pytest.mark.parametrize("page", ["00_models"] + [Path(c.notebook).stem for c in CHAPTERS if c.name in MESHCAT_CHAPTERS])
def test_3d_scene_renders_in_a_browser(built, browser, page):
    """The page's first meshcat scene draws into a WebGL canvas: its picture is not blank."""
    import io
    import time

    from PIL import Image

    html_dir, _ = built
    _open(browser, html_dir / f"{page}.html")
    frames = [f for f in browser.find_elements("css selector", "iframe")
              if "data-pacman-meshcat-viewer" in (f.get_attribute("srcdoc") or "")]
    assert frames, f"{page}.html: no meshcat scene on the page"
    browser.execute_script("arguments[0].scrollIntoView()", frames[0])
    browser.switch_to.frame(frames[0])
    try:
        for _ in range(100):
            if browser.execute_script("return !!document.querySelector('canvas')"):
                break
            time.sleep(0.1)
        webgl = browser.execute_script(
            "const c = document.querySelector('canvas');"
            " return c ? !!(c.getContext('webgl2') || c.getContext('webgl')) : null")
    finally:
        browser.switch_to.default_content()
    assert webgl, f"{page}.html: the scene has no WebGL canvas"
    time.sleep(1.0)  # a few animation frames
    shot = Image.open(io.BytesIO(frames[0].screenshot_as_png)).convert("RGB")
    colours = len(shot.getcolors(maxcolors=1 << 24))
    assert colours > 20, f"{page}.html: the scene's picture has {colours} colours (blank?)"
    assert _severe(browser) == [], f"{page}.html: the scene logged errors"
