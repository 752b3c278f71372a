"""The one interface every synthesizer backend implements, and what each declares it supports.

A backend states its `Capabilities` once; `CheckedBackend.solve` (the template every backend
inherits) answers UNSUPPORTED for whatever falls outside them before the backend does any
work, so no backend checks a spec's sections or semantics by itself, and no caller tests a
backend's name to know what it can do.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Protocol

from teamsynth.slugs.slugsin import Spec
from teamsynth.synth.result import Semantics, Sizes, SynthOptions, SynthResult, Verdict

BACKENDS = ("builtin", "slugs")


@dataclass(frozen=True)
class Capabilities:
    semantics: frozenset[Semantics]
    #: sections beyond plain GR(1) that it reads (SLUGS's special modes: [OBSERVABLE_INPUT]…)
    extra_sections: frozenset[str] = frozenset()
    #: a realizable result carries its strategy in memory (`SynthResult.symbolic`), which the
    #: runtime steps input by input and asks for the winning set (assignable coordination)
    in_memory: bool = False


class Backend(Protocol):
    name: str
    capabilities: Capabilities

    def solve(self, spec: Spec, options: SynthOptions) -> SynthResult:
        """Decide realizability of `spec`; never raises for an unrealizable spec."""
        ...


def unsupported(name: str, can: Capabilities, spec: Spec, options: SynthOptions) -> str | None:
    """Why the backend `name`, able to do `can`, cannot solve `spec` under `options`; None if
    it can. The message says what it would have solved, and which backend reads the rest."""
    if options.semantics not in can.semantics:
        offered = ", ".join(sorted(s.value for s in can.semantics))
        return (
            f"the {name} backend does not solve under {options.semantics.value} semantics; "
            f"it solves under: {offered}"
        )
    unread = [section for section, _ in spec.extra if section not in can.extra_sections]
    if unread:
        sections = ", ".join(f"[{s}]" for s in unread)
        readers = [b for b in BACKENDS if set(unread) <= get_backend(b).capabilities.extra_sections]
        instead = f"use --backend {' or '.join(readers)}" if readers else "no backend here does"
        return (
            f"the {name} backend runs plain GR(1) synthesis, which does not read {sections}; "
            f"{instead}"
        )
    return None


class CheckedBackend(ABC):
    """A backend whose `solve` first holds the spec and options to its `capabilities`."""

    name: str
    capabilities: Capabilities

    def solve(self, spec: Spec, options: SynthOptions) -> SynthResult:
        """UNSUPPORTED (saying why) for what the backend cannot do, else its `decide`."""
        why = unsupported(self.name, self.capabilities, spec, options)
        if why is None:
            return self.decide(spec, options)
        sizes = Sizes(variables=len(spec.inputs) + len(spec.outputs))
        return SynthResult(Verdict.UNSUPPORTED, self.name, options.semantics, sizes, message=why)

    @abstractmethod
    def decide(self, spec: Spec, options: SynthOptions) -> SynthResult:
        """Decide realizability of a spec this backend supports."""


def get_backend(name: str) -> Backend:
    """The backend called `name` ('builtin' or 'slugs')."""
    from teamsynth.errors import BackendNotFound

    if name == "builtin":
        from teamsynth.synth.builtin import BuiltinBackend

        return BuiltinBackend()
    if name == "slugs":
        from teamsynth.synth.slugs_backend import SlugsBackend

        return SlugsBackend()
    raise BackendNotFound(f"unknown backend '{name}'; backends are: {', '.join(BACKENDS)}")
