"""What a backend declares it supports, and the one check that holds every spec to it."""

from __future__ import annotations

from teamsynth.slugs.slugsin import Spec, parse_slugsin
from teamsynth.synth.backend import Capabilities, CheckedBackend, get_backend, unsupported
from teamsynth.synth.result import Semantics, Sizes, SynthOptions, SynthResult, Verdict

PLAIN = "[INPUT]\na\n[OUTPUT]\nx\n[SYS_LIVENESS]\nx\n"
STANDARD_ONLY = Capabilities(semantics=frozenset({Semantics.STANDARD}))


class _Recording(CheckedBackend):
    """A backend that can do STANDARD_ONLY and records the specs it is asked to decide."""

    name = "recording"
    capabilities = STANDARD_ONLY

    def __init__(self) -> None:
        self.decided: list[Spec] = []

    def decide(self, spec: Spec, options: SynthOptions) -> SynthResult:
        self.decided.append(spec)
        return SynthResult(Verdict.UNREALIZABLE, self.name, options.semantics, Sizes(2))


def test_a_supported_spec_goes_to_the_backends_own_decision() -> None:
    backend = _Recording()
    spec = parse_slugsin(PLAIN)
    assert backend.solve(spec, SynthOptions()).verdict is Verdict.UNREALIZABLE
    assert backend.decided == [spec]


def test_semantics_it_does_not_declare_are_unsupported_before_any_work() -> None:
    backend = _Recording()
    result = backend.solve(parse_slugsin(PLAIN), SynthOptions(semantics=Semantics.ROBOTICS))
    assert result.verdict is Verdict.UNSUPPORTED
    assert result.message == (
        "the recording backend does not solve under robotics semantics; it solves under: standard"
    )
    assert (result.backend, result.semantics, result.sizes) == (
        "recording",
        Semantics.ROBOTICS,
        Sizes(variables=2),
    )
    assert backend.decided == []


def test_unread_sections_are_named_and_no_backend_is_offered_when_none_reads_them() -> None:
    spec = parse_slugsin(PLAIN + "[OBSERVABLE_INPUT]\nb\n[CONTROLLABLE_INPUT]\nc\n")
    assert unsupported("recording", STANDARD_ONLY, spec, SynthOptions()) == (
        "the recording backend runs plain GR(1) synthesis, which does not read "
        "[OBSERVABLE_INPUT], [CONTROLLABLE_INPUT]; no backend here does"
    )


def test_a_backend_that_reads_a_section_is_not_stopped_by_it() -> None:
    spec = parse_slugsin(PLAIN + "[OBSERVABLE_INPUT]\nb\n")
    reads = Capabilities(frozenset(Semantics), extra_sections=frozenset({"OBSERVABLE_INPUT"}))
    assert unsupported("reader", reads, spec, SynthOptions()) is None


def test_only_the_builtin_engine_keeps_its_strategy_in_memory() -> None:
    # what assignable coordination asks of a backend, instead of its name
    assert get_backend("builtin").capabilities.in_memory
    assert not get_backend("slugs").capabilities.in_memory
