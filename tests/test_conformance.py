"""The built-in engine against SLUGS's own verdicts on its example corpus (../shared/corpus)."""

from __future__ import annotations

import pytest

from support.corpus import corpus_cases, corpus_rows, require_corpus
from teamsynth.slugs.load import load_spec
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.result import Semantics, SynthOptions, Verdict
from teamsynth.synth.verify import verify

ROWS = [r for r in corpus_rows() if r.verdict != "unknown"]
#: strategies small enough to extract and verify in a unit test (SLUGS's explicit time)
EXTRACTABLE = [r for r in ROWS if r.slugs_explicit_s is not None and r.slugs_explicit_s < 2]


@pytest.fixture(autouse=True)
def _corpus() -> None:
    """Skip without ../shared/corpus; fail instead where it is required (TEAMSYNTH_CORPUS)."""
    require_corpus()


def _id(row) -> str:
    return f"{row.file}-{row.semantics}"


def test_corpus_has_rows_for_both_semantics() -> None:
    assert {r.semantics for r in ROWS} == {"standard", "robotics"}
    assert len(ROWS) >= 50


@pytest.mark.parametrize("route", ["strategy", "verdict-only"])
@pytest.mark.parametrize("row", corpus_cases(ROWS), ids=_id)
def test_verdict_equals_slugs(row, route: str) -> None:
    # both routes to W: the iterates a strategy needs, and a realizability check's own
    spec = load_spec(row.path)
    semantics = Semantics(row.semantics)
    options = SynthOptions(semantics, explicit=False, verdict_only=route == "verdict-only")
    result = BuiltinBackend().solve(spec, options)
    assert result.verdict is Verdict(row.verdict), f"{row.path} under {row.semantics} semantics"


@pytest.mark.parametrize("row", corpus_cases(EXTRACTABLE), ids=_id)
def test_strategy_passes_the_verifier(row) -> None:
    spec = load_spec(row.path)
    semantics = Semantics(row.semantics)
    result = BuiltinBackend().solve(spec, SynthOptions(semantics=semantics))
    assert result.strategy is not None
    report = verify(spec, result.strategy, semantics)
    assert report.ok, "\n".join(map(str, report.problems[:5]))
