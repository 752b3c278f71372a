"""The built-in BDD engine against the explicit-state oracle on random small specs.

For every seed: the engine's winning set equals the oracle's. For both semantics: the same
verdict; for realizable specs, the engine's explicit strategy passes the oracle's own strategy
check (every node in the oracle's winning set, legal edges, inputs answered, no losing cycle)
and the project's verifier; for unrealizable ones, its counterstrategy passes the oracle's
counterstrategy check (every node outside the winning set, legal inputs, every system answer
followed, every play meeting the assumptions and missing a guarantee); and warm-starting the
fixpoints (recycle) never changes a verdict. The specs are liveness-heavy (see randspec), and
a test below holds the generator to that. A failure prints the seed, the semantics and the
spec text: reproduce with `random_spec(random.Random(seed))` from tests/support/randspec.py.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from functools import cache

import pytest

from support.explicit_gr1 import (
    ExplicitGame,
    Solution,
    check_counterstrategy,
    check_strategy,
    members,
    solve,
)
from support.randspec import liveness_effect, random_spec
from teamsynth.slugs.automaton import Automaton
from teamsynth.slugs.slugsin import Spec, parse_slugsin
from teamsynth.synth.result import Semantics, SynthOptions, SynthResult, Verdict
from teamsynth.synth.verify import verify

SEEDS = range(300)
#: the recycle comparison runs on every RECYCLE_STRIDE-th seed
RECYCLE_STRIDE = 5
SEMANTICS = tuple(Semantics)


@cache
def case(seed: int) -> tuple[str, Spec, Solution]:
    text = random_spec(random.Random(seed))
    spec = parse_slugsin(text, f"<random spec {seed}>")
    return text, spec, solve(spec)


@dataclass(frozen=True)
class EngineRun:
    """What the tests need from a SynthResult, without its BDD manager: caching results
    themselves would keep hundreds of CUDD managers (and their tables) alive."""

    verdict: Verdict
    strategy: Automaton | None
    counterstrategy: Automaton | None
    #: the engine's winning set as a bitset of oracle states, when the result keeps it
    win: int | None
    #: the states on which the engine says its winning set is exact (synth/influence.py),
    #: as a bitset; every state where None
    domain: int | None = None
    #: on `domain`, the engine's winning set is only inside the winning set
    within: bool = False


@cache
def engine(seed: int, semantics: Semantics, recycle: bool = True) -> EngineRun:
    from teamsynth.synth.builtin import BuiltinBackend

    _, spec, sol = case(seed)
    options = SynthOptions(
        semantics=semantics, explicit=recycle, recycle=recycle, counterstrategy=recycle
    )
    result = BuiltinBackend().solve(spec, options)
    win = engine_winning_set(result, sol)
    iterates = getattr(result.symbolic, "iterates", None)
    domain = getattr(iterates, "domain", None)
    if domain is not None:
        domain = bdd_states(result.symbolic.spec.mgr, domain, sol)
    within = bool(getattr(iterates, "within", False))
    return EngineRun(result.verdict, result.strategy, result.counterstrategy, win, domain, within)


@cache
def engine_fixpoint_win(seed: int) -> int:
    """The engine's winning set from its fixpoint alone, for every spec (a SynthResult keeps
    the winning BDD only when realizable)."""
    from teamsynth.synth.fixpoint import winning_set
    from teamsynth.synth.symbolic import build

    _, spec, sol = case(seed)
    sym = build(spec)
    return bdd_states(sym.mgr, winning_set(sym).winning, sol)


def describe(seed: int, semantics: Semantics, why: str) -> str:
    text, _, sol = case(seed)
    game = sol.game
    win = [
        "".join("1" if game.valuation(s)[v] else "0" for v in game.variables)
        for s in members(sol.win)
    ]
    return (
        f"{why}\nseed {seed}, {semantics.value} semantics\n"
        f"oracle winning states over {' '.join(game.variables)}: {win}\n"
        f"--- spec ---\n{text}"
    )


def expected_verdict(seed: int, semantics: Semantics) -> Verdict:
    _, _, sol = case(seed)
    return Verdict.REALIZABLE if sol.realizable(semantics) else Verdict.UNREALIZABLE


def engine_winning_set(result: SynthResult, sol: Solution) -> int | None:
    """The engine's winning BDD as a bitset of states, when the result keeps it."""
    iterates = getattr(result.symbolic, "iterates", None)
    sym = getattr(result.symbolic, "spec", None)
    if iterates is None or sym is None:
        return None
    return bdd_states(sym.mgr, iterates.winning, sol)


def reached(game: ExplicitGame) -> int:
    """The states a play can be in: initial (both init sections) or the successor of a
    transition both players' relations allow."""
    states = game.env_init & game.sys_init
    for t in members(game.env_trans & game.sys_trans):
        states |= 1 << (t >> game.n)
    return states


def bdd_states(mgr, u, sol: Solution) -> int:
    """The states of a BDD over unprimed variables, as a bitset of oracle states."""
    game = sol.game
    win = 0
    for s in range(game.n_states):
        if mgr.let(game.valuation(s), u) == mgr.true:
            win |= 1 << s
    return win


@pytest.mark.parametrize("seed", SEEDS)
def test_engine_winning_set_equals_the_oracles(seed):
    _, _, sol = case(seed)
    win = engine_fixpoint_win(seed)
    assert win == sol.win, describe(
        seed, Semantics.STANDARD, f"engine's winning states {members(win)} != oracle's"
    )


@pytest.mark.parametrize("semantics", SEMANTICS, ids=lambda s: s.value)
@pytest.mark.parametrize("seed", SEEDS)
def test_builtin_engine_agrees_with_explicit_oracle(seed, semantics):
    _, spec, sol = case(seed)
    result = engine(seed, semantics)
    want = expected_verdict(seed, semantics)
    assert result.verdict is want, describe(
        seed, semantics, f"engine says {result.verdict.value}, oracle {want.value}"
    )
    if want is not Verdict.REALIZABLE:
        assert result.counterstrategy is not None, describe(seed, semantics, "no counterstrategy")
        problems = check_counterstrategy(sol.game, sol.win, result.counterstrategy, semantics)
        assert not problems, describe(
            seed, semantics, "counterstrategy rejected:\n" + "\n".join(problems)
        )
        return
    if result.win is not None:
        domain = sol.game.all_states if result.domain is None else result.domain
        # a smaller game's winning set is exact where plays go: that must be all they reach
        assert reached(sol.game) & ~domain == 0, describe(
            seed, semantics, f"reachable states {members(reached(sol.game) & ~domain)} left out"
        )
        if result.within:  # a smaller game's: its winning states must all be winning
            assert result.win & domain & ~sol.win == 0, describe(
                seed, semantics, f"engine's {members(result.win & domain & ~sol.win)} losing"
            )
        else:
            assert result.win & domain == sol.win & domain, describe(
                seed,
                semantics,
                f"engine's winning states {members(result.win & domain)} != oracle's",
            )
    assert result.strategy is not None, describe(seed, semantics, "no explicit strategy")
    problems = check_strategy(sol.game, sol.win, result.strategy, semantics)
    assert not problems, describe(seed, semantics, "strategy rejected:\n" + "\n".join(problems))


@pytest.mark.parametrize("semantics", SEMANTICS, ids=lambda s: s.value)
@pytest.mark.parametrize("seed", SEEDS)
def test_verifier_accepts_builtin_strategies(seed, semantics):
    result = engine(seed, semantics)
    if result.verdict is not Verdict.REALIZABLE:
        return
    _, spec, _ = case(seed)
    report = verify(spec, result.strategy, semantics)
    assert report.ok, describe(
        seed, semantics, "verifier rejects:\n" + "\n".join(map(str, report.problems))
    )


@pytest.mark.parametrize("semantics", SEMANTICS, ids=lambda s: s.value)
@pytest.mark.parametrize("seed", SEEDS[::RECYCLE_STRIDE])
def test_recycling_fixpoints_keeps_the_verdict(seed, semantics):
    warm = engine(seed, semantics).verdict
    cold = engine(seed, semantics, False).verdict
    assert warm is cold is expected_verdict(seed, semantics), describe(
        seed, semantics, f"recycle=True: {warm.value}, recycle=False: {cold.value}"
    )


def test_liveness_changes_the_winning_set_of_most_specs():
    """The generator's promise (randspec): without it this file would mostly test safety games."""
    effects = [liveness_effect(case(seed)[2].game) for seed in SEEDS]
    either = sum(e.liveness or e.assumptions for e in effects)
    assumptions = sum(e.assumptions for e in effects)
    realizable = sum(
        expected_verdict(seed, Semantics.STANDARD) is Verdict.REALIZABLE for seed in SEEDS
    )
    assert either >= 0.8 * len(SEEDS), either
    assert assumptions >= 0.3 * len(SEEDS), assumptions
    assert 0.25 * len(SEEDS) <= realizable <= 0.75 * len(SEEDS), realizable
