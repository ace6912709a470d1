"""The chapter interface, written down once: what every chapter subpackage provides.

A chapter ``pacman_lab.<name>`` exports three things (``pacman-lab run NAME``, the notebooks and
the tests all go through them):

- ``Params``: a frozen dataclass deriving from :class:`ChapterParams`. Every knob is a field,
  named as in the paper, with its unit and its valid range (:func:`param`), checked at
  construction. ``Params.paper()`` gives the paper's values; ``Params.fast()`` the same code path
  with smaller counts and horizons (never a skipped step). Parameter sets nested in it (A.1's
  ``PhysicsParams``) derive from :class:`ParamGroup`, with the same checks.
- ``run(params, out=None, progress=True) -> Results``.
- ``Results``: a dataclass satisfying :class:`ChapterResults`. ``params`` is the ``Params`` it
  ran with; ``tables()`` and ``figures()`` are keyed by short identifiers (``table1``,
  ``fig5``); ``checks(mode)`` maps a sentence to a bool, sentences starting with ``claim`` (the
  paper's claims) or ``measured`` are reported, every other one is an invariant that must hold
  (:func:`pacman_lab.core.report.split_checks`).

Example::

    @dataclass(frozen=True)
    class Params(ChapterParams):
        n_trials: int = param(45, lo=1, doc="trials (Sec. 5)")
        sigma: float = param(0.01, lo=0.0, lo_open=True, unit="m")

        @classmethod
        def fast(cls):
            return cls(n_trials=3)
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field, fields
from typing import Any, Callable, Protocol, runtime_checkable

__all__ = ["ChapterParams", "ChapterResults", "ParamGroup", "param", "Range", "check_range", "param_groups"]


@dataclass(frozen=True)
class Range:
    """A field's valid values: an interval (``lo``/``hi``, each closed unless ``*_open``), a set of
    ``choices``, or a predicate ``check`` described by ``text``. Sequences are checked element-wise
    when ``each`` is set, and must be non-empty when ``nonempty`` is set; ``none_ok`` also admits
    None (an optional quantity: "unlimited", "the object's own")."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple | None = None
    check: Callable[[Any], bool] | None = None
    text: str = ""
    each: bool = False
    nonempty: bool = False
    integer: bool = False
    none_ok: bool = False

    def describe(self) -> str:
        if self.none_ok:
            return dataclasses.replace(self, none_ok=False).describe() + " or None"
        if self.text:
            return self.text
        if self.each:
            inner = dataclasses.replace(self, each=False, nonempty=False).describe()
            return ("a non-empty sequence" if self.nonempty else "a sequence") + f", each {inner}"
        if self.choices is not None:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        lo = "-inf" if self.lo is None else repr(self.lo)
        hi = "inf" if self.hi is None else repr(self.hi)
        left = "(" if self.lo_open or self.lo is None else "["
        right = ")" if self.hi_open or self.hi is None else "]"
        kind = "an integer" if self.integer else "a number"
        return f"{kind} in {left}{lo}, {hi}{right}"

    def ok(self, value: Any) -> bool:
        if value is None and self.none_ok:
            return True
        if self.each:
            if isinstance(value, str):  # a name, not a sequence of names
                return False
            try:
                items = list(value)
            except TypeError:
                return False
            if self.nonempty and not items:
                return False
            return all(dataclasses.replace(self, each=False, nonempty=False).ok(v) for v in items)
        if self.nonempty:
            try:
                if len(value) == 0:
                    return False
            except TypeError:
                return False
        if self.check is not None and not self.check(value):
            return False
        if self.choices is not None:
            return value in self.choices
        if self.lo is None and self.hi is None and not self.integer:
            return True
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            try:
                import numpy as np

                if not isinstance(value, np.number):
                    return False
            except ImportError:  # pragma: no cover
                return False
        if self.integer and int(value) != value:
            return False
        v = float(value)
        if math.isnan(v):
            return False
        if self.lo is not None and (v < self.lo or (self.lo_open and v == self.lo)):
            return False
        if self.hi is not None and (v > self.hi or (self.hi_open and v == self.hi)):
            return False
        return True


def param(default: Any = dataclasses.MISSING, *, lo: float | None = None, hi: float | None = None,
          lo_open: bool = False, hi_open: bool = False, choices: tuple | None = None,
          check: Callable[[Any], bool] | None = None, text: str = "", each: bool = False,
          nonempty: bool = False, integer: bool | None = None, none_ok: bool = False, unit: str = "",
          doc: str = "", default_factory: Any = dataclasses.MISSING) -> Any:
    """A dataclass field with its valid range (see :class:`Range`), unit and one-line meaning.

    ``integer`` defaults to True when ``default`` is an ``int`` (not a bool), or a sequence of
    ints when ``each`` is set.
    """
    if integer is None:
        def _is_int(v):
            return isinstance(v, int) and not isinstance(v, bool)

        if each and isinstance(default, (tuple, list)) and default:
            integer = all(_is_int(v) for v in default)
        else:
            integer = _is_int(default)
    rng = Range(lo, hi, lo_open, hi_open, tuple(choices) if choices is not None else None, check,
                text, each, nonempty, integer, none_ok)
    meta = {"range": rng, "unit": unit, "doc": doc}
    if default_factory is not dataclasses.MISSING:
        return field(default_factory=default_factory, metadata=meta)
    return field(default=default, metadata=meta)


def check_range(owner: str, name: str, value: Any, rng: Range) -> None:
    """Raise ``ValueError("<owner>.<name> = <value>: must be <range>")`` when out of range."""
    if not rng.ok(value):
        raise ValueError(f"{owner}.{name} = {value!r}: must be {rng.describe()}")


@dataclass(frozen=True)
class ParamGroup:
    """Base of a frozen parameter set: every :func:`param` field's range checked at construction.

    Chapters' ``Params`` derive from :class:`ChapterParams`; parameter sets nested in them (A.1's
    ``PhysicsParams``, A.6's ``ExecParams``) from this class. Subclasses declare fields with
    :func:`param` (a plain field is not range-checked) and may add cross-field rules in
    ``validate`` (call ``super().validate()``).
    """

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        owner = type(self).__name__
        for f in fields(self):
            rng = f.metadata.get("range")
            if rng is not None:
                check_range(owner, f.name, getattr(self, f.name), rng)

    def replace(self, **changes):
        """A copy with ``changes`` applied (and validated)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        from .report import to_jsonable

        return to_jsonable(self)

    @classmethod
    def describe_fields(cls) -> list[tuple[str, str, str, str]]:
        """(name, valid range, unit, meaning) of every field, for docs and the CLI's help."""
        out = []
        for f in fields(cls):
            rng = f.metadata.get("range")
            out.append((f.name, rng.describe() if rng else "", f.metadata.get("unit", ""),
                        f.metadata.get("doc", "")))
        return out


@dataclass(frozen=True)
class ChapterParams(ParamGroup):
    """Base of every chapter's ``Params``: ranges checked at construction, ``paper()``/``fast()``.

    Subclasses declare fields with :func:`param` (a plain field is not range-checked) and may add
    cross-field rules in ``validate`` (call ``super().validate()``).
    """

    @classmethod
    def paper(cls):
        """The paper's values (each field's default unless the chapter says otherwise)."""
        return cls()

    @classmethod
    def fast(cls):
        """The same code path with smaller counts and horizons."""
        raise NotImplementedError(f"{cls.__module__}.{cls.__name__} defines no fast() scale")


def param_groups(cls: type) -> list[type]:
    """``cls`` and every :class:`ParamGroup` class nested in its fields' defaults, depth first
    (for the tests that walk every field of a chapter's parameters)."""
    out: list[type] = []

    def walk(c: type) -> None:
        if c in out:
            return
        out.append(c)
        for f in fields(c):
            if f.default_factory is not dataclasses.MISSING:
                d = f.default_factory()
            else:
                d = f.default
            if isinstance(d, ParamGroup):
                walk(type(d))

    walk(cls)
    return out


@runtime_checkable
class ChapterResults(Protocol):
    """What ``write_report``, the notebooks and the book read from a chapter's ``Results``."""

    params: Any

    def comparisons(self) -> list: ...  # ``core.report.Comparison`` rows: the paper's numbers beside ours

    def tables(self) -> dict[str, str]: ...  # markdown tables keyed by short identifiers

    def figures(self) -> dict: ...  # matplotlib figures keyed by short identifiers

    def scenes(self) -> dict[str, str]: ...  # static meshcat HTML keyed by short identifiers

    def checks(self, mode: str) -> dict[str, bool]: ...

    def discussion(self) -> str: ...

    def to_dict(self) -> dict: ...
