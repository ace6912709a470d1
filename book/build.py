"""Build the static HTML book from executed copies of the notebooks.

    python book/build.py --mode paper --execute --out build/book     # execute, then build
    python book/build.py --mode fast --src build/executed/fast --out build/book-fast

The committed notebooks stay output-free; executed copies live under ``build/``. Sphinx runs
strict (warnings are errors). Each chapter page shows its execution time, and the one meshcat
viewer script is written once to ``_static/`` and shared by every scene of every page.
"""
from __future__ import annotations

import argparse
import datetime as dt
import html
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

BOOK = Path(__file__).resolve().parent
REPO = BOOK.parent
VIEWER_JS = "_static/meshcat_viewer.js"
_SRCDOC = re.compile(r'srcdoc="([^"]*)"')


def execute_notebooks(mode: str, dest: Path, timeout: int = 3600) -> None:
    """Execute every notebook of ``notebooks/`` (MyST Markdown sources) into ``dest`` as executed
    ``.ipynb`` copies, in ``mode``."""
    import jupytext
    import nbformat
    from nbclient import NotebookClient

    dest.mkdir(parents=True, exist_ok=True)
    os.environ["PACMAN_LAB_MODE"] = mode
    for src in sorted((REPO / "notebooks").glob("*.md")):
        nb = jupytext.read(src, fmt="md:myst")
        t0 = time.perf_counter()
        print(f"executing {src.name} ({mode}) ...", flush=True)
        NotebookClient(nb, timeout=timeout, kernel_name="python3", record_timing=True,
                       resources={"metadata": {"path": str(dest)}}).execute()
        print(f"  {time.perf_counter() - t0:.0f} s", flush=True)
        nbformat.write(nb, dest / (src.stem + ".ipynb"))


def execution_seconds(nb: dict) -> float | None:
    """Wall time of an executed notebook from its cells' recorded timestamps."""
    starts, ends = [], []
    for cell in nb.get("cells", []):
        ex = cell.get("metadata", {}).get("execution", {})
        if "iopub.execute_input" in ex and "shell.execute_reply" in ex:
            starts.append(dt.datetime.fromisoformat(ex["iopub.execute_input"].replace("Z", "+00:00")))
            ends.append(dt.datetime.fromisoformat(ex["shell.execute_reply"].replace("Z", "+00:00")))
    if not starts:
        return None
    return (max(ends) - min(starts)).total_seconds()


_REUSED = re.compile(r"reusing the run computed \S+ in (\d+) s")


def reused_run_seconds(nb: dict) -> float | None:
    """How long the chapter run took when the notebook reused a finished one (the run cache
    prints it), else None: then the notebook's own time is the run's."""
    for cell in nb.get("cells", []):
        for out in cell.get("outputs", []):
            text = out.get("text", "")
            m = _REUSED.search("".join(text) if isinstance(text, list) else text)
            if m:
                return float(m.group(1))
    return None


def share_viewer(nb: dict, static: Path) -> int:
    """Replace the inline meshcat viewer script of every scene by one shared file; count scenes."""
    from pacman_lab.viz import share_viewer_script, viewer_script

    count = 0
    for cell in nb.get("cells", []):
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            text = data.get("text/html")
            if not text:
                continue
            text = "".join(text) if isinstance(text, list) else text
            if "data-pacman-meshcat-viewer" not in text:
                continue

            def _swap(m: re.Match) -> str:
                inner = html.unescape(m.group(1))
                return 'srcdoc="' + html.escape(share_viewer_script(inner, VIEWER_JS), quote=True) + '"'

            data["text/html"] = _SRCDOC.sub(_swap, text)
            count += text.count("data-pacman-meshcat-viewer")
    if count:
        static.mkdir(parents=True, exist_ok=True)
        (static / Path(VIEWER_JS).name).write_text(viewer_script())
    return count


def assemble(src: Path, work: Path, mode: str) -> dict:
    """Lay out a Sphinx source folder in ``work`` from executed notebooks in ``src``."""
    from pacman_lab.core.chapters import CHAPTERS, PLANNED
    from pacman_lab.core.tables import markdown_table

    if work.exists():
        shutil.rmtree(work)
    (work / "_static").mkdir(parents=True)
    shutil.copy(BOOK / "conf.py", work / "conf.py")
    shutil.copy(BOOK / "campaigns.md", work / "campaigns.md")  # hand-written pages besides index.md
    shutil.copytree(BOOK / "decisions", work / "decisions")  # each chapter's record of what was measured
    notebooks = sorted(src.glob("*.ipynb"))
    if not notebooks:
        raise SystemExit(f"book: no executed notebooks in {src}")
    stats = {}
    for path in notebooks:
        nb = json.loads(path.read_text())
        secs = execution_seconds(nb)
        if secs is None:
            raise SystemExit(f"book: {path} has not been executed (no cell timings); run it first")
        scenes = share_viewer(nb, work / "_static")
        (work / path.name).write_text(json.dumps(nb))
        stats[path.stem] = {"seconds": secs, "scenes": scenes, "reused_run_s": reused_run_seconds(nb)}
    rows = []
    by_nb = {Path(ch.notebook).stem: ch for ch in CHAPTERS}
    for stem, st in stats.items():
        ch = by_nb.get(stem)
        label = f"{ch.section} {ch.annex}" if ch else "models"
        what = ch.reproduces if ch else "objects, hands, arms and the Vito scene"
        took = f"{st['seconds']:.0f} s"
        if st.get("reused_run_s") is not None:  # the notebook loaded a finished run (core.runcache)
            took += f" (its run, reused: {st['reused_run_s']:.0f} s)"
        rows.append((label, f"[{stem}]({stem}.ipynb)", what, took))
    for section, annex, what in PLANNED:
        rows.append((f"{section} {annex}", "(planned)", what, "–"))
    table = markdown_table(["section", "chapter", "reproduces", f"execution time ({mode})"], rows)
    index = (BOOK / "index.md").read_text().format(mode=mode, chapter_table=table,
                                                    toc="\n".join(p.stem for p in notebooks))
    (work / "index.md").write_text(index)
    (work / "execution_times.json").write_text(json.dumps(stats, indent=1))
    return stats


def build(src: Path, out: Path, mode: str) -> dict:
    work = out.parent / (out.name + "-src")
    stats = assemble(src, work, mode)
    html_dir = out / "html"
    cmd = [sys.executable, "-m", "sphinx", "-b", "html", "-W", "--keep-going", "-q", str(work), str(html_dir)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"book: sphinx failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    shutil.copy(work / "execution_times.json", html_dir / "execution_times.json")
    return stats


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mode", choices=("fast", "paper"), default=os.environ.get("PACMAN_LAB_MODE", "fast"))
    ap.add_argument("--execute", action="store_true", help="execute the notebooks first (into build/executed/<mode>)")
    ap.add_argument("--src", type=Path, default=None, help="folder of executed notebooks")
    ap.add_argument("--out", type=Path, default=REPO / "build" / "book")
    args = ap.parse_args(argv)
    src = args.src or (REPO / "build" / "executed" / args.mode)
    if args.execute:
        execute_notebooks(args.mode, src)
    stats = build(src, args.out, args.mode)
    total = sum(s["seconds"] for s in stats.values())
    print(f"book: {len(stats)} pages, notebooks took {total:.0f} s; open {args.out / 'html' / 'index.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
