"""Every registered chapter provides the interface of ``pacman_lab.core.interface``.

``Params`` derives from ``ChapterParams`` with working ``paper()`` and ``fast()``; ``run`` takes
``(params, out=None, progress=True)``; ``Results`` has every member of ``ChapterResults`` and
its ``params`` is annotated as the chapter's ``Params``.
"""
from __future__ import annotations

import dataclasses
import inspect
import typing

import pytest

from pacman_lab.core.chapters import CHAPTERS
from pacman_lab.core.interface import ChapterParams, ChapterResults

CHAPTER_IDS = [c.name for c in CHAPTERS]
#: The members ``write_report``, the notebooks and the book read (``ChapterResults``).
MEMBERS = ("comparisons", "tables", "figures", "scenes", "checks", "discussion", "to_dict")


def test_the_protocol_names_what_the_report_reads():
    declared = {n for n in dir(ChapterResults) if not n.startswith("_")}
    assert set(MEMBERS) <= declared and "params" in typing.get_type_hints(ChapterResults)


@pytest.mark.parametrize("chapter", CHAPTERS, ids=CHAPTER_IDS)
def test_chapter_exports_params_run_results(chapter):
    mod = chapter.load()
    for name in ("Params", "run", "Results"):
        assert hasattr(mod, name), f"pacman_lab.{chapter.name} does not export {name}"


@pytest.mark.parametrize("chapter", CHAPTERS, ids=CHAPTER_IDS)
def test_params_is_a_chapter_params_with_two_scales(chapter):
    P = chapter.load().Params
    assert issubclass(P, ChapterParams) and dataclasses.is_dataclass(P)
    paper, fast = P.paper(), P.fast()
    assert type(paper) is P and type(fast) is P
    assert paper != fast, "fast() must scale something down"
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(fast, dataclasses.fields(P)[0].name, None)
    # the two scales differ in values, never in which knobs exist
    assert set(fast.to_dict()) == set(paper.to_dict()) == {f.name for f in dataclasses.fields(P)}


@pytest.mark.parametrize("chapter", CHAPTERS, ids=CHAPTER_IDS)
def test_run_signature(chapter):
    sig = inspect.signature(chapter.load().run)
    ps = list(sig.parameters.values())
    assert [p.name for p in ps[:3]] == ["params", "out", "progress"]
    assert ps[1].default is None and ps[2].default is True
    assert all(p.default is not inspect.Parameter.empty for p in ps[1:])


@pytest.mark.parametrize("chapter", CHAPTERS, ids=CHAPTER_IDS)
def test_results_satisfy_the_protocol(chapter):
    mod = chapter.load()
    R = mod.Results
    assert dataclasses.is_dataclass(R)
    for name in MEMBERS:
        assert callable(getattr(R, name, None)), f"{chapter.name}.Results has no {name}()"
    hints = typing.get_type_hints(R)
    assert hints.get("params") is mod.Params, f"{chapter.name}.Results.params is annotated {hints.get('params')!r}"
    # structurally a ChapterResults: an instance (fields left unset) passes the runtime protocol check
    blank = R.__new__(R)
    object.__setattr__(blank, "params", mod.Params.fast())
    assert isinstance(blank, ChapterResults)
