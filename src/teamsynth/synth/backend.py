"""The one interface every synthesizer backend implements."""

from __future__ import annotations

from typing import Protocol

from teamsynth.slugs.slugsin import Spec
from teamsynth.synth.result import Semantics, SynthOptions, SynthResult


class Backend(Protocol):
    name: str
    semantics: frozenset[Semantics]

    def solve(self, spec: Spec, options: SynthOptions) -> SynthResult:
        """Decide realizability of `spec`; never raises for an unrealizable spec."""
        ...


def get_backend(name: str) -> Backend:
    """The backend called `name` ('builtin' or 'slugs')."""
    from teamsynth.errors import BackendNotFound

    if name == "builtin":
        from teamsynth.synth.builtin import BuiltinBackend

        return BuiltinBackend()
    if name == "slugs":
        from teamsynth.synth.slugs_backend import SlugsBackend

        return SlugsBackend()
    raise BackendNotFound(f"unknown backend '{name}'; backends are: builtin, slugs")
