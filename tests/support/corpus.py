"""Where ../shared/corpus is (beside the clone), and SLUGS's verdicts for it.

Every test that reads the corpus calls `require_corpus` first: it skips where the corpus is
absent (a fresh clone elsewhere) and fails instead under TEAMSYNTH_CORPUS=required, which
`.ci/run` sets, so CI cannot go green by skipping (support/required.py).
"""

from __future__ import annotations

import csv
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from support.required import unavailable

CORPUS = Path(__file__).resolve().parents[3] / "shared" / "corpus"
TRANSCRIPTS = CORPUS / "slugs-transcripts"


def require_corpus(path: Path = CORPUS) -> None:
    """Skip the calling test when `path` is absent; under TEAMSYNTH_CORPUS=required, fail it."""
    if not path.exists():
        unavailable("TEAMSYNTH_CORPUS", f"{path} is absent", "the corpus lives beside the clone")


def corpus_cases(cases: Iterable[Any], width: int = 1) -> list[Any]:
    """Parametrize cases (of `width` values each) read from the corpus. Where it is absent, one
    case, "no-corpus", so that the test runs and its `require_corpus()` skips or fails it:
    pytest would skip an empty list whatever TEAMSYNTH_CORPUS says. An empty list with the
    corpus present is a broken selection, and stops the collection."""
    found = list(cases)
    if found:
        return found
    if CORPUS.exists():
        raise ValueError(f"no test case selected from {CORPUS}")
    return [pytest.param(*[None] * width, id="no-corpus")]


@dataclass(frozen=True)
class CorpusRow:
    file: str
    semantics: str
    verdict: str
    slugs_check_s: float | None
    slugs_explicit_s: float | None

    @property
    def path(self) -> Path:
        matches = sorted(CORPUS.glob(f"*/{self.file}"))
        return matches[0]


def _seconds(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def corpus_rows() -> list[CorpusRow]:
    """Rows of verdicts.tsv (empty when the corpus is absent)."""
    table = CORPUS / "verdicts.tsv"
    if not table.exists():
        return []
    with table.open() as f:
        return [
            CorpusRow(
                r["file"],
                r["semantics"],
                r["verdict"],
                _seconds(r["slugs_check_cpu_s"]),
                _seconds(r["slugs_explicit_cpu_s"] or ""),
            )
            for r in csv.DictReader(f, delimiter="\t")
        ]
