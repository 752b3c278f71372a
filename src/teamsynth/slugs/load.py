"""Read a specification file in either SLUGS format into a Spec."""

from __future__ import annotations

from pathlib import Path

from teamsynth.slugs.slugsin import Spec, parse_slugsin, read_slugsin

#: extensions of structured slugs (the second is a typo SLUGS's own examples use)
STRUCTURED_SUFFIXES = (".structuredslugs", ".structureslugs")


def is_structured_path(path: str | Path) -> bool:
    return Path(path).suffix in STRUCTURED_SUFFIXES


def load_spec(path: str | Path) -> Spec:
    """Structured slugs is compiled first; anything else is read as slugsin."""
    if is_structured_path(path):
        from teamsynth.slugs.structured import read_structured

        return parse_slugsin(read_structured(path), str(path))
    return read_slugsin(path)
