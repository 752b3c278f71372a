"""The contract every synthesizer backend is held to, over the registry of example specs.

Not collected itself (no `Test` prefix): a backend's test module subclasses it as
`class TestXxxContract(BackendContract)` and implements `backend()` (and `options()` if the
backend needs more than the semantics, e.g. a path to a binary).
"""

from __future__ import annotations

import pytest

from support.registry import EXAMPLES, Example
from teamsynth.slugs.automaton import Automaton
from teamsynth.slugs.formula import evaluate
from teamsynth.slugs.slugsin import EXTRA_SECTIONS, Clause, Spec, parse_slugsin
from teamsynth.synth.backend import Backend
from teamsynth.synth.result import Semantics, SynthOptions, SynthResult, Verdict
from teamsynth.synth.verify import verify

CASES = [
    pytest.param(example, semantics, id=f"{example.name}-{semantics.value}")
    for example in EXAMPLES
    for semantics in Semantics
]
#: one solve per (contract class, example, semantics), shared by the tests that inspect it
_SOLVED: dict[tuple[str, str, Semantics], SynthResult] = {}


def _holds(clauses: tuple[Clause, ...], valuation: dict[str, bool]) -> bool:
    return all(evaluate(c.formula, valuation) for c in clauses)


def _bad_edges(spec: Spec, strategy: Automaton) -> list[str]:
    """Edges of the strategy that break ENV_TRANS or SYS_TRANS (a strategy only takes moves
    the environment is allowed and answers them as the system must)."""
    bad = []
    for i, node in enumerate(strategy.nodes):
        pre = strategy.valuation(i)
        for j in node.trans:
            move = {**pre, **{v + "'": b for v, b in strategy.valuation(j).items()}}
            for section in ("env_trans", "sys_trans"):
                if not _holds(spec.section(section), move):
                    bad.append(f"{i} -> {j} breaks {section.upper()}")
    return bad


class BackendContract:
    def backend(self) -> Backend:
        raise NotImplementedError("a contract subclass says which backend it tests")

    def options(self, semantics: Semantics) -> SynthOptions:
        return SynthOptions(semantics=semantics)

    def solve(self, example: Example, semantics: Semantics) -> SynthResult:
        key = (f"{type(self).__module__}.{type(self).__qualname__}", example.name, semantics)
        if key not in _SOLVED:
            _SOLVED[key] = self.backend().solve(example.spec(), self.options(semantics))
        return _SOLVED[key]

    def explicit_strategy(self, result: SynthResult, semantics: Semantics) -> Automaton:
        """The automaton of a realizable result: the contract's options ask for it (explicit is
        SynthOptions' default), so a backend that keeps only a symbolic strategy breaks it."""
        assert self.options(semantics).explicit, "the contract's options must ask for it"
        assert result.strategy is not None, (
            f"{result.backend} was asked for an explicit strategy and kept it symbolic"
        )
        return result.strategy

    def test_backend_names_itself_and_its_semantics(self) -> None:
        backend = self.backend()
        assert backend.name
        can = backend.capabilities
        assert can.semantics and can.semantics <= frozenset(Semantics)
        assert can.extra_sections <= frozenset(EXTRA_SECTIONS)

    @pytest.mark.parametrize("section", EXTRA_SECTIONS)
    def test_a_section_it_does_not_read_is_unsupported_and_named(self, section: str) -> None:
        backend = self.backend()
        spec = parse_slugsin(f"[INPUT]\na\n[OUTPUT]\nx\n[{section}]\nb\n")
        result = backend.solve(spec, self.options(Semantics.STANDARD))
        if section in backend.capabilities.extra_sections:
            assert result.verdict is not Verdict.UNSUPPORTED, result.message
        else:
            assert result.verdict is Verdict.UNSUPPORTED
            assert f"[{section}]" in result.message
            assert result.backend == backend.name

    @pytest.mark.parametrize(
        ("example", "semantics"),
        [c for c in CASES if c.values[0].expected(c.values[1]) is Verdict.REALIZABLE],
    )
    def test_a_strategy_in_memory_comes_exactly_from_backends_that_declare_it(
        self, example: Example, semantics: Semantics
    ) -> None:
        result = self.solve(example, semantics)
        in_memory = self.backend().capabilities.in_memory
        assert (result.symbolic is not None) is in_memory, (
            f"{result.backend} declares in_memory={in_memory}"
        )

    @pytest.mark.parametrize(("example", "semantics"), CASES)
    def test_verdict_is_the_registrys(self, example: Example, semantics: Semantics) -> None:
        result = self.solve(example, semantics)
        expected = example.expected(semantics)
        assert result.verdict is expected, (
            f"{example.name} under {semantics.value} semantics: expected {expected.value}, "
            f"got {result.verdict.value} ({result.message})\nwhy: {example.why}\n"
            f"spec:\n{example.slugsin}"
        )

    @pytest.mark.parametrize(("example", "semantics"), CASES)
    def test_result_records_backend_semantics_and_size(
        self, example: Example, semantics: Semantics
    ) -> None:
        result = self.solve(example, semantics)
        assert result.backend == self.backend().name
        assert result.semantics is semantics
        spec = example.spec()
        assert result.sizes.variables == len(spec.inputs) + len(spec.outputs)

    @pytest.mark.parametrize(
        ("example", "semantics"),
        [c for c in CASES if c.values[0].expected(c.values[1]) is Verdict.REALIZABLE],
    )
    def test_realizable_results_carry_a_safe_strategy(
        self, example: Example, semantics: Semantics
    ) -> None:
        result = self.solve(example, semantics)
        assert result.verdict is Verdict.REALIZABLE
        strategy = self.explicit_strategy(result, semantics)
        spec = example.spec()
        assert strategy.variables == spec.inputs + spec.outputs
        assert result.sizes.strategy_nodes == len(strategy.nodes)
        assert _bad_edges(spec, strategy) == []

    @pytest.mark.parametrize(
        ("example", "semantics"),
        [c for c in CASES if c.values[0].expected(c.values[1]) is Verdict.REALIZABLE],
    )
    def test_realizable_strategies_pass_the_verifier(
        self, example: Example, semantics: Semantics
    ) -> None:
        result = self.solve(example, semantics)
        report = verify(example.spec(), self.explicit_strategy(result, semantics), semantics)
        assert report.ok, "\n".join(map(str, report.problems))

    @pytest.mark.parametrize(
        ("example", "semantics"),
        [c for c in CASES if c.values[0].expected(c.values[1]) is Verdict.UNREALIZABLE],
    )
    def test_unrealizable_results_carry_no_strategy(
        self, example: Example, semantics: Semantics
    ) -> None:
        result = self.solve(example, semantics)
        assert result.verdict is Verdict.UNREALIZABLE
        assert result.strategy is None
