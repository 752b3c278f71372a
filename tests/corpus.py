"""Where ../shared/corpus is (beside the clone), and SLUGS's verdicts for it."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

CORPUS = Path(__file__).resolve().parents[2] / "shared" / "corpus"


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
