"""``pacman-lab``: list the chapters, run one, or reproduce them all.

    pacman-lab list
    pacman-lab run CHAPTER [--mode fast|paper] [--out DIR] [--scheduler ADDRESS] [--workers N]
    pacman-lab reproduce [--mode fast|paper] [--out DIR] [--only NAME ...] [--scheduler ADDRESS] [--workers N]

Each run writes ``results.json``, ``figures/``, ``scenes/`` and ``report.md`` (the paper's
numbers beside ours, with provenance) into ``DIR/<mode>/<chapter>`` (default ``results/``).
``--scheduler ADDRESS`` (default ``$PACMAN_LAB_SCHEDULER``) runs the trials and parallel maps on
that Dask cluster; ``--workers N`` sets the local process pool's size (see ``book/campaigns.md``).

Exit codes: 0 done; 1 a chapter failed (its type and message are printed, the full traceback is
in ``DIR/<mode>/<chapter>/error.log``); 2 bad command line (unknown chapter, results folder that
cannot be used, a Dask scheduler that cannot be reached); 130 stopped with Ctrl-C (the trial
caches keep every finished trial; the exact command to resume is printed).
"""
from __future__ import annotations

import argparse
import contextlib
import os
import shlex
import sys
import time
import traceback
import warnings
from pathlib import Path

from .core import chapters as _chapters
from .core import modes
from .core.paths import REPO_ROOT
from .core.report import write_report
from .sim import batch

ERROR_LOG = "error.log"


class ResultsFolderError(ValueError):
    """The results folder cannot be used (a file is in the way, not writable)."""


def _list(_args) -> int:
    for ch in _chapters.CHAPTERS:
        print(f"{ch.name:<22} {ch.section} {ch.annex}  {ch.reproduces}")
    for section, annex, what in _chapters.PLANNED:
        print(f"{'(planned)':<22} {section} {annex}  {what}")
    return 0


def results_dir(chapter: str, mode: str, out_base: Path | None = None) -> Path:
    """``<base>/<mode>/<chapter>``, created; base: ``out_base``, else ``$PACMAN_LAB_OUT``, else
    ``results/``. Raises :class:`ResultsFolderError` naming the path when it cannot be used."""
    env = os.environ.get(modes.OUT_VAR)
    if out_base is not None:
        base, origin = Path(out_base), f"--out {out_base}"
    elif env:
        base, origin = Path(env).expanduser(), f"${modes.OUT_VAR}={env}"
    else:
        base, origin = REPO_ROOT / "results", "the default results folder"
    out = base / modes.check_mode(mode) / chapter
    for p in (*reversed(base.parents), base, base / mode, out):
        if p.exists() and not p.is_dir():
            raise ResultsFolderError(f"results folder {out} ({origin}): {p} is a file, not a folder; "
                                     "give a folder for the results")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ResultsFolderError(f"cannot create the results folder {out} ({origin}): {e.strerror or e}") from None
    if not os.access(out, os.W_OK):
        raise ResultsFolderError(f"results folder {out} ({origin}) is not writable")
    return out


def run_chapter(name: str, mode: str, out_base: Path | None = None, progress: bool = True) -> Path:
    """Run one chapter in ``mode`` and write its report; returns the report's path.

    The same function the notebooks' ``Params``/``run`` calls go through: nothing here is
    chapter-specific.
    """
    ch = _chapters.by_name(name)
    out = results_dir(ch.name, mode, out_base)
    mod = ch.load()
    params = modes.params_for(mod.Params, mode)
    t0 = time.perf_counter()
    results = mod.run(params, out=out, progress=progress)
    duration = time.perf_counter() - t0
    return write_report(out, ch, params, results, duration, mode)


def _err(msg: str) -> None:
    print(f"pacman-lab: {msg}", file=sys.stderr, flush=True)


def _command(words: list[str], args) -> str:
    """The command line that repeats this run's options (for the resume hint)."""
    words = ["pacman-lab", *words, "--mode", args.mode]
    if args.out is not None:
        words += ["--out", str(args.out)]
    if args.quiet:
        words.append("--quiet")
    if args.scheduler:
        words += ["--scheduler", args.scheduler]
    if args.workers is not None:
        words += ["--workers", str(args.workers)]
    return shlex.join(words)


def _write_log(out: Path, exc: BaseException, ch, mode: str) -> Path | None:
    log = out / ERROR_LOG
    try:
        text = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
        log.write_text(f"pacman-lab: {ch.name} ({mode}) failed at {time.strftime('%Y-%m-%d %H:%M:%S')}\n\n{text}")
        return log
    except OSError:
        return None


def _failed(out: Path, exc: BaseException, ch, mode: str, prefix: str) -> None:
    """Type and message of an unexpected error, and where its full traceback is."""
    log = _write_log(out, exc, ch, mode)
    _err(f"{prefix}{ch.name} ({mode}) failed: {type(exc).__name__}: {exc}")
    if log is not None:
        _err(f"full traceback in {log}")
    else:  # the folder is unusable: the traceback is all there is
        traceback.print_exception(type(exc), exc, exc.__traceback__, file=sys.stderr)


def _prepare(names: list[str], args) -> list[tuple]:
    """(chapter, results folder) for each name; unknown names and unusable folders are usage
    errors (ResultsFolderError, KeyError from the chapter table) raised before anything runs."""
    chs = [_chapters.by_name(n) for n in names]
    out = []
    for ch in chs:
        folder = results_dir(ch.name, args.mode, args.out)
        (folder / ERROR_LOG).unlink(missing_ok=True)  # it described an earlier run
        out.append((ch, folder))
    return out


def _stopped(ch, folder: Path, resume: str) -> int:
    _err(f"{ch.name} stopped (Ctrl-C); the cache in {folder} is intact (finished trials are kept); "
         f"resume with: {resume}")
    return 130


def _run(args) -> int:
    try:
        ((ch, folder),) = _prepare([args.chapter], args)
    except KeyError as e:  # only the chapter table raises KeyError here: an unknown name
        _err(e.args[0])
        return 2
    except ResultsFolderError as e:
        _err(str(e))
        return 2
    try:
        path = run_chapter(ch.name, args.mode, args.out, progress=not args.quiet)
    except KeyboardInterrupt:
        return _stopped(ch, folder, _command(["run", ch.name], args))
    except Exception as e:
        _failed(folder, e, ch, args.mode, "")
        return 1
    print(f"report: {path}")
    return 0


def _reproduce(args) -> int:
    names = args.only or [ch.name for ch in _chapters.CHAPTERS]
    try:
        todo = _prepare(names, args)
    except KeyError as e:
        _err(e.args[0])
        return 2
    except ResultsFolderError as e:
        _err(str(e))
        return 2
    failures = []
    for n, (ch, folder) in enumerate(todo):
        print(f"== {ch.name} ({args.mode}) ==", flush=True)
        try:
            path = run_chapter(ch.name, args.mode, args.out, progress=not args.quiet)
            print(f"report: {path}", flush=True)
        except KeyboardInterrupt:
            rest = [c.name for c, _ in todo[n:]]
            return _stopped(ch, folder, _command(["reproduce", "--only", *rest], args))
        except Exception as e:  # keep going: one broken chapter must not hide the others
            failures.append(ch.name)
            _failed(folder, e, ch, args.mode, "FAILED ")
    if failures:
        _err(f"{len(failures)} chapter(s) failed: " + ", ".join(failures))
        return 1
    return 0


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    # one line per warning: the message names its input; the source line of warn() does not help
    print(f"pacman-lab: warning: {category.__name__}: {message}", file=file or sys.stderr, flush=True)


def _workers(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1 (1: in this process), got {text!r}")
    return n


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
        p.add_argument("--scheduler", metavar="ADDRESS", default=os.environ.get(batch.SCHEDULER_VAR) or None,
                       help=f"Dask scheduler to run the trials on (default: ${batch.SCHEDULER_VAR}, else local processes)")
        p.add_argument("--workers", metavar="N", type=_workers, default=None,
                       help="local processes for the trials (default: each chapter's own, 2)")
    args = parser.parse_args(argv)
    if args.command == "list":
        return _list(args)
    if args.mode not in modes.MODES:
        parser.error(f"{modes.ENV_VAR}={args.mode!r} is not a run mode")
    with warnings.catch_warnings(), contextlib.ExitStack() as stack:
        warnings.showwarning = _show_warning
        try:
            stack.enter_context(batch.use_backend(args.scheduler, args.workers))
        except batch.ClusterError as e:  # dask missing, scheduler unreachable: nothing has run yet
            _err(str(e))
            return 2
        return _run(args) if args.command == "run" else _reproduce(args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
