"""A test whose corpus or browser is missing skips, except where CI requires it: there it fails."""

from __future__ import annotations

from pathlib import Path

import pytest

from support import corpus
from support.corpus import corpus_cases, require_corpus

ROOT = Path(__file__).resolve().parents[1]


def test_a_missing_corpus_skips_the_test_saying_where_it_looked(tmp_path, monkeypatch):
    monkeypatch.delenv("TEAMSYNTH_CORPUS", raising=False)
    with pytest.raises(pytest.skip.Exception, match="nowhere is absent"):
        require_corpus(tmp_path / "nowhere")


def test_a_missing_corpus_fails_the_test_where_it_is_required(tmp_path, monkeypatch):
    monkeypatch.setenv("TEAMSYNTH_CORPUS", "required")
    with pytest.raises(pytest.fail.Exception, match="TEAMSYNTH_CORPUS=required, but .*nowhere"):
        require_corpus(tmp_path / "nowhere")


def test_a_present_corpus_lets_the_test_run(tmp_path, monkeypatch):
    monkeypatch.setenv("TEAMSYNTH_CORPUS", "required")
    require_corpus(tmp_path)


def test_without_the_corpus_its_cases_are_one_placeholder_that_require_corpus_stops(
    tmp_path, monkeypatch
):
    # an empty parameter list would be skipped by pytest itself, whatever CI requires
    monkeypatch.setattr(corpus, "CORPUS", tmp_path / "nowhere")
    (placeholder,) = corpus_cases([], width=2)
    assert (placeholder.values, placeholder.id) == ((None, None), "no-corpus")


def test_with_the_corpus_an_empty_selection_is_an_error_not_a_skip(tmp_path, monkeypatch):
    monkeypatch.setattr(corpus, "CORPUS", tmp_path)
    assert corpus_cases(["a.slugsin"]) == ["a.slugsin"]
    with pytest.raises(ValueError, match="no test case selected"):
        corpus_cases([])


def test_ci_requires_the_corpus_and_the_browser_before_it_runs_the_tests():
    script = (ROOT / ".ci" / "run").read_text().splitlines()
    for line in ("export TEAMSYNTH_CORPUS=required", "export TEAMSYNTH_BROWSER_TESTS=required"):
        assert script.index(line) < script.index("make test"), line
