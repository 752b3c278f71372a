"""A GR(1) specification as data, and its structured-slugs text.

Formulas are structured-slugs infix lines (`cell_quad = 14`, `next(...)` written as primes);
the structured-slugs compiler turns integers into bits. Each section is a tuple of `Line`s so
that a comment can sit above the formulas it explains, which keeps generated specs reviewable.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field

from teamsynth.errors import InvariantViolation

SECTIONS = ("ENV_INIT", "SYS_INIT", "ENV_TRANS", "SYS_TRANS", "ENV_LIVENESS", "SYS_LIVENESS")


@dataclass(frozen=True)
class Var:
    """A declared variable: boolean when `low` is None, else the integer `low...high`."""

    name: str
    low: int | None = None
    high: int | None = None

    def declaration(self) -> str:
        return self.name if self.low is None else f"{self.name}:{self.low}...{self.high}"

    @property
    def bounds(self) -> tuple[int, int]:
        """`(low, high)` of an integer variable; a boolean has none (a bug to ask)."""
        if self.low is None or self.high is None:
            raise InvariantViolation(f"internal invariant failed: '{self.name}' is an integer")
        return self.low, self.high


@dataclass(frozen=True)
class Origin:
    """What a formula line was made from, as data (for `teamsynth explain`): the part of the
    scenario it encodes (`kind`: start, motion, obstacle, objective, collision, memory, or a
    teammate's: teammate start, teammate motion, teammate obstacle, teammate collision,
    teammate target, apart), the agent whose spec it is, and where it applies."""

    kind: str
    agent: str
    cell: int | None = None
    heading: str | None = None
    #: the teammate the line is about (teammate kinds and collision)
    other: str | None = None
    targets: tuple[int, ...] = ()
    #: e.g. the obstacle's type, or the objective's kind
    detail: str = ""


@dataclass(frozen=True)
class Line:
    """One formula, or a whole-line comment when `comment` is set (then `formula` is empty)."""

    formula: str = ""
    comment: str = ""
    #: where the formula came from; not part of the spec (two lines differing only here are
    #: the same formula)
    origin: Origin | None = field(default=None, compare=False)

    def render(self) -> str:
        return f"# {self.comment}" if self.comment else self.formula


def comment(text: str) -> Line:
    return Line(comment=text)


def formulas(texts: Iterable[str]) -> tuple[Line, ...]:
    return tuple(Line(t) for t in texts)


@dataclass(frozen=True)
class GR1Spec:
    """inputs/outputs in declaration order; one tuple of lines per formula section."""

    inputs: tuple[Var, ...] = ()
    outputs: tuple[Var, ...] = ()
    env_init: tuple[Line, ...] = ()
    sys_init: tuple[Line, ...] = ()
    env_trans: tuple[Line, ...] = ()
    sys_trans: tuple[Line, ...] = ()
    env_liveness: tuple[Line, ...] = ()
    sys_liveness: tuple[Line, ...] = ()
    #: comment lines at the top of the file
    header: tuple[str, ...] = ()

    def section(self, name: str) -> tuple[Line, ...]:
        return getattr(self, name.lower())

    def to_structured(self) -> str:
        """Structured-slugs text; empty formula sections are left out, [INPUT] never is."""
        return "\n".join(text for text, _ in self._rendered())

    def numbered(self) -> dict[int, Line]:
        """Each formula line of `to_structured`'s text by its line number (from 1)."""
        return {n: line for n, (_, line) in enumerate(self._rendered(), 1) if line is not None}

    def _rendered(self) -> Iterator[tuple[str, Line | None]]:
        """The text's lines in order, each with its formula Line (None for the others)."""
        out = [f"# {h}" if h else "#" for h in self.header]
        if out:
            out.append("")
        out += ["[INPUT]", *(v.declaration() for v in self.inputs), ""]
        out += ["[OUTPUT]", *(v.declaration() for v in self.outputs), ""]
        yield from ((text, None) for text in out)
        for name in SECTIONS:
            lines = self.section(name)
            if any(not line.comment for line in lines):
                yield f"[{name}]", None
                yield from ((line.render(), None if line.comment else line) for line in lines)
                yield "", None
