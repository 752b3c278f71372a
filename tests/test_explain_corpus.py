"""Issue 12's done-when on ../shared/corpus: on every unrealizable spec, the core is
unrealizable and each one-clause-smaller subset is realizable.

The judge is not the explainer's own clause game: each subset is written out as slugsin
text and solved by the builtin backend from scratch (parse, build, solve), the way
`synthesize` would. Every unrealizable spec is here, the large moving-obstacle instances
included (about 100 s of the file's time); bench/ (`bench/run.py explain`) measures the time
against realizability's.
"""

from __future__ import annotations

import dataclasses

import pytest

from support.corpus import corpus_cases, corpus_rows, require_corpus
from teamsynth.explain.clauses import ClauseGame
from teamsynth.explain.core import find_core
from teamsynth.explain.sources import spec_subject
from teamsynth.slugs.slugsin import Spec, parse_slugsin, write_slugsin
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.result import Semantics, SynthOptions, Verdict

#: every unrealizable spec of the corpus, each semantics it has a verdict for (the three
#: large moving-obstacle ones take about 100 s together: the issue asks for all)
CASES = corpus_cases(
    pytest.param(r, id=f"{r.file}-{r.semantics}")
    for r in corpus_rows()
    if r.verdict == "unrealizable"
)


def subset_spec(game: ClauseGame, chosen: set[int]) -> Spec:
    """The spec made of the chosen clauses and the range limits, as text, parsed anew."""
    keep = chosen | {i for i, c in enumerate(game.clauses) if c.limit}
    sections = {s: [] for s in ("ENV_INIT", "SYS_INIT", "ENV_TRANS", "SYS_TRANS")}
    sections |= {"ENV_LIVENESS": [], "SYS_LIVENESS": []}
    for i in sorted(keep):
        c = game.clauses[i]
        sections[c.section].append(game.spec.section(c.section)[c.index])
    spec = dataclasses.replace(game.spec, **{s.lower(): tuple(v) for s, v in sections.items()})
    return parse_slugsin(write_slugsin(spec), "<subset>")


def verdict(game: ClauseGame, chosen: set[int]) -> Verdict:
    semantics = Semantics.ROBOTICS if game.robotics else Semantics.STANDARD
    options = SynthOptions(semantics=semantics, explicit=False)
    return BuiltinBackend().solve(subset_spec(game, chosen), options).verdict


@pytest.mark.parametrize("row", CASES)
def test_the_core_is_unrealizable_and_locally_minimal(row):
    require_corpus()
    subject = spec_subject(row.path)
    game = ClauseGame(subject.spec, subject.clauses, row.semantics == "robotics")
    core = find_core(game)
    assert core is not None, "the corpus says unrealizable"
    g, a = set(core.guarantees), set(core.assumptions)
    every = set(game.assumptions)
    assert verdict(game, g | every) is Verdict.UNREALIZABLE
    assert verdict(game, g | a) is Verdict.UNREALIZABLE
    for x in sorted(g):
        assert verdict(game, (g - {x}) | a) is Verdict.REALIZABLE, game.clauses[x]
        assert verdict(game, (g - {x}) | every) is Verdict.REALIZABLE, game.clauses[x]
    # and the assumptions are 1-minimal for that: without any one, a smaller subset loses
    for y in sorted(a):
        assert any(
            verdict(game, (g - {x}) | (a - {y})) is Verdict.UNREALIZABLE for x in sorted(g)
        ), game.clauses[y]
