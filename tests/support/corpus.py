"""Where ../shared/corpus is (beside the clone), and SLUGS's verdicts for it.

Tests that read the corpus skip where it is absent (a fresh clone elsewhere), but CI, which
sets CI=true and always has ../shared, must run them: there `require_corpus` fails instead,
so CI cannot go green by skipping (as tests/support/browser.py does for the browser).
"""

from __future__ import annotations

import csv
import os
from dataclasses import dataclass
from pathlib import Path

import pytest

CORPUS = Path(__file__).resolve().parents[3] / "shared" / "corpus"
TRANSCRIPTS = CORPUS / "slugs-transcripts"


def require_corpus(path: Path = CORPUS) -> None:
    """Skip the calling test when `path` is absent; under CI=true, fail it."""
    if path.exists():
        return
    if os.environ.get("CI") == "true":
        pytest.fail(f"CI=true, but {path} is absent: the corpus tests must run here")
    pytest.skip(f"no {path}")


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
