"""``pacman-lab``: list the chapters, run one, or reproduce them all.

    pacman-lab list
    pacman-lab run CHAPTER [--mode fast|paper] [--out DIR]
    pacman-lab reproduce [--mode fast|paper] [--out DIR] [--only NAME ...]

Each run writes ``results.json``, ``figures/``, ``scenes/`` and ``report.md`` (the paper's
numbers beside ours, with provenance) into ``DIR/<mode>/<chapter>`` (default ``results/``).
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from .core import chapters as _chapters
from .core import modes
from .core.report import write_report


def _list(_args) -> int:
    for ch in _chapters.CHAPTERS:
        print(f"{ch.name:<22} {ch.section} {ch.annex}  {ch.reproduces}")
    for section, annex, what in _chapters.PLANNED:
        print(f"{'(planned)':<22} {section} {annex}  {what}")
    return 0


def run_chapter(name: str, mode: str, out_base: Path | None = None, progress: bool = True) -> Path:
    """Run one chapter in ``mode`` and write its report; returns the report's path.

    The same function the notebooks' ``Params``/``run`` calls go through: nothing here is
    chapter-specific.
    """
    ch = _chapters.by_name(name)
    mod = ch.load()
    params = modes.params_for(mod.Params, mode)
    if out_base is None:
        out = modes.output_dir(ch.name, mode)
    else:
        out = Path(out_base) / mode / ch.name
        out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results = mod.run(params, out=out, progress=progress)
    duration = time.perf_counter() - t0
    return write_report(out, ch, params, results, duration, mode)


def _run(args) -> int:
    try:
        path = run_chapter(args.chapter, args.mode, args.out, progress=not args.quiet)
    except KeyError as e:
        print(f"pacman-lab: {e.args[0]}", file=sys.stderr)
        return 2
    print(f"report: {path}")
    return 0


def _reproduce(args) -> int:
    names = args.only or [ch.name for ch in _chapters.CHAPTERS]
    failures = []
    for name in names:
        print(f"== {name} ({args.mode}) ==", flush=True)
        try:
            path = run_chapter(name, args.mode, args.out, progress=not args.quiet)
            print(f"report: {path}", flush=True)
        except KeyError as e:
            print(f"pacman-lab: {e.args[0]}", file=sys.stderr)
            return 2
        except Exception as e:  # keep going: one broken chapter must not hide the others
            failures.append((name, f"{type(e).__name__}: {e}"))
            print(f"FAILED {name}: {type(e).__name__}: {e}", file=sys.stderr, flush=True)
    if failures:
        print(f"{len(failures)} chapter(s) failed: " + ", ".join(n for n, _ in failures), file=sys.stderr)
        return 1
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="pacman-lab", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="one line per chapter: name, section, annex, what it reproduces")
    default_mode = os.environ.get(modes.ENV_VAR) or "fast"
    for cmd in ("run", "reproduce"):
        p = sub.add_parser(cmd, help="run one chapter" if cmd == "run" else "run every chapter")
        if cmd == "run":
            p.add_argument("chapter", help="chapter name (see 'pacman-lab list'), section or annex")
        else:
            p.add_argument("--only", nargs="*", help="chapter names to run (default: all)")
        p.add_argument("--mode", choices=modes.MODES, default=default_mode,
                       help=f"run mode (default: ${modes.ENV_VAR} or fast)")
        p.add_argument("--out", type=Path, default=None, help="results folder (default: results/)")
        p.add_argument("--quiet", action="store_true", help="no progress bars")
    args = parser.parse_args(argv)
    if args.command == "list":
        return _list(args)
    if args.mode not in modes.MODES:
        parser.error(f"{modes.ENV_VAR}={args.mode!r} is not a run mode")
    return _run(args) if args.command == "run" else _reproduce(args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
