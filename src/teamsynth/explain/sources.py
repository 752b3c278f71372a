"""What an explanation is about: a spec's clauses, each with the line the user wrote it on
and, for a scenario's agent, the Origin the compiler gave it (compiler.gr1)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

from teamsynth.compiler.compile import CompiledAgent
from teamsynth.compiler.gr1 import Origin
from teamsynth.errors import InvariantViolation, SpecSyntaxError
from teamsynth.explain.clauses import ClauseInfo
from teamsynth.io import read_text
from teamsynth.scenario.model import Scenario
from teamsynth.slugs.load import is_structured_path
from teamsynth.slugs.slugsin import FORMULA_SECTIONS, Spec, parse_slugsin
from teamsynth.slugs.structured import compile_structured_numbered


@dataclass(frozen=True)
class Subject:
    """A spec to explain: its slugsin form, its clauses, and the scenario agent it is of."""

    source: str
    spec: Spec
    clauses: tuple[ClauseInfo, ...]
    compiled: CompiledAgent | None = None
    scenario: Scenario | None = None

    @property
    def agent(self) -> str | None:
        return None if self.compiled is None else self.compiled.agent


def spec_subject(path: str | Path) -> Subject:
    """A structured-slugs or slugsin file: each clause at the line of the file it came from."""
    source = str(path)
    text = read_text(path, SpecSyntaxError)
    if not is_structured_path(path):
        spec = parse_slugsin(text, source)
        clauses = [
            ClauseInfo(s, i, c.line, c.text)
            for s in FORMULA_SECTIONS
            for i, c in enumerate(spec.section(s))
        ]
        return Subject(source, spec, tuple(clauses))
    slugsin, numbers = compile_structured_numbered(text, source)
    spec = parse_slugsin(slugsin, source)
    lines = text.splitlines()
    return Subject(source, spec, _structured_clauses(spec, numbers, lambda n: lines[n - 1]))


def agent_subject(scenario: Scenario, compiled: CompiledAgent) -> Subject:
    """A scenario agent's compiled spec: each clause at its line of the agent's structured
    slugs (as `compile` writes it) with the Origin the compiler gave it."""
    gr1 = compiled.gr1
    numbered = gr1.numbered()
    slugsin, numbers = compile_structured_numbered(gr1.to_structured(), compiled.source)
    spec = parse_slugsin(slugsin, compiled.source)
    clauses = _structured_clauses(
        spec, numbers, lambda n: numbered[n].formula, lambda n: numbered[n].origin
    )
    return Subject(compiled.source, spec, clauses, compiled, scenario)


def _no_origin(line: int) -> Origin | None:
    return None


def _structured_clauses(
    spec: Spec,
    numbers: Mapping[str, tuple[int | None, ...]],
    text_at: Callable[[int], str],
    origin_at: Callable[[int], Origin | None] = _no_origin,
) -> tuple[ClauseInfo, ...]:
    """ClauseInfos of a spec compiled from structured slugs, `numbers` saying which line of
    the structured text each slugsin formula came from (None: a range limit)."""
    out = []
    for s in FORMULA_SECTIONS:
        clauses = spec.section(s)
        at = numbers.get(s, ())
        if len(at) != len(clauses):
            raise InvariantViolation(f"{s}: {len(clauses)} formulas but {len(at)} line numbers")
        for i, (c, n) in enumerate(zip(clauses, at, strict=True)):
            if n is None:
                out.append(ClauseInfo(s, i, None, c.text, limit=True))
            else:
                out.append(ClauseInfo(s, i, n, text_at(n).split("#", 1)[0].strip(), origin_at(n)))
    return tuple(out)
