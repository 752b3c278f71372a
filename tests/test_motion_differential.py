"""The built-in engine against the explicit oracle on grid-motion specs with integers.

The specs (tests/support/randmotion.py) are structured slugs with integer positions whose ranges are
mostly not powers of two; both sides read the same compiled slugsin, and the oracle solves
it bit by bit, out-of-range values included. Per seed: the same winning set; per seed and
semantics: the same verdict, and the engine's strategy (realizable) or counterstrategy
(unrealizable) passes the oracle's check; strategies pass the verifier too. Reproduce a
failure with `random_motion_spec(random.Random(seed))`.
"""

from __future__ import annotations

import random
from functools import cache

import pytest

from support.explicit_gr1 import Solution, check_counterstrategy, check_strategy, members, solve
from support.randmotion import random_motion_spec
from support.randspec import liveness_effect
from teamsynth.slugs.slugsin import Spec, parse_slugsin
from teamsynth.slugs.structured import compile_structured
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.fixpoint import winning_set
from teamsynth.synth.result import Semantics, SynthOptions, SynthResult, Verdict
from teamsynth.synth.symbolic import build
from teamsynth.synth.verify import verify

SEEDS = range(60)


@cache
def case(seed: int) -> tuple[str, Spec, Solution]:
    text = random_motion_spec(random.Random(seed))
    source = f"<motion spec {seed}>"
    spec = parse_slugsin(compile_structured(text, source), source)
    return text, spec, solve(spec)


def describe(seed: int, why: str) -> str:
    return f"{why}\nmotion seed {seed}\n--- structured spec ---\n{case(seed)[0]}"


def states_of(mgr, u, sol: Solution) -> int:
    game, out = sol.game, 0
    for s in range(game.n_states):
        if mgr.let(game.valuation(s), u) == mgr.true:
            out |= 1 << s
    return out


def solve_with_engine(seed: int, semantics: Semantics) -> SynthResult:
    options = SynthOptions(semantics=semantics, counterstrategy=True)
    return BuiltinBackend().solve(case(seed)[1], options)


@pytest.mark.parametrize("seed", SEEDS)
def test_engine_winning_set_equals_the_oracles_at_bit_level(seed):
    _, spec, sol = case(seed)
    sym = build(spec)
    win = states_of(sym.mgr, winning_set(sym).winning, sol)
    assert win == sol.win, describe(seed, f"engine wins {members(win)}, oracle {members(sol.win)}")


@pytest.mark.parametrize("semantics", tuple(Semantics), ids=lambda s: s.value)
@pytest.mark.parametrize("seed", SEEDS)
def test_engine_verdict_and_automata_agree_with_the_oracle(seed, semantics):
    _, spec, sol = case(seed)
    result = solve_with_engine(seed, semantics)
    want = Verdict.REALIZABLE if sol.realizable(semantics) else Verdict.UNREALIZABLE
    assert result.verdict is want, describe(seed, f"{semantics.value}: engine {result.verdict}")
    if want is Verdict.REALIZABLE:
        problems = check_strategy(sol.game, sol.win, result.strategy, semantics)
        report = verify(spec, result.strategy, semantics)
        problems += [str(p) for p in report.problems]
    else:
        assert result.counterstrategy is not None, describe(seed, "no counterstrategy")
        problems = check_counterstrategy(sol.game, sol.win, result.counterstrategy, semantics)
    assert not problems, describe(seed, f"{semantics.value}:\n" + "\n".join(problems))


def test_motion_specs_mix_verdicts_environments_and_liveness():
    texts = [case(seed)[0] for seed in SEEDS]
    solutions = [case(seed)[2] for seed in SEEDS]
    realizable = sum(sol.realizable(Semantics.STANDARD) for sol in solutions)
    assert 0.2 * len(SEEDS) <= realizable <= 0.85 * len(SEEDS), realizable
    assert any("ox: 0..." in t for t in texts) and any("\nopen\n" in t for t in texts)
    assert any(not case(seed)[1].inputs for seed in SEEDS)  # specs without any input
    # not a power of two: states outside the range exist in the bit-level game
    assert any(f"x: 0...{k}" in t for t in texts for k in (2, 4, 5))
    effects = [liveness_effect(sol.game) for sol in solutions]
    assert sum(e.liveness or e.assumptions for e in effects) >= 0.3 * len(SEEDS)
    assert sum(e.assumptions for e in effects) >= 0.05 * len(SEEDS)
