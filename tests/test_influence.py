"""Dropping what cannot influence the game (synth/influence.py): where it applies, and that it
never changes a verdict, a winning state a play can reach, or a strategy's correctness.

The random differential test (test_differential.py) runs the engine with the reduction on
against the explicit oracle on 300 specs, 64 of which it applies to; here: each condition that
must stop it, on specs built to need it, and the belief specs it was made for.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from teamsynth.slugs.load import load_spec
from teamsynth.slugs.slugsin import parse_slugsin
from teamsynth.synth import influence
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.fixpoint import realizable, winning_set
from teamsynth.synth.result import Semantics, SynthOptions, Verdict
from teamsynth.synth.symbolic import build, formula_to_bdd
from teamsynth.synth.verify import verify

COMPILED = Path(__file__).parent.parent / "scenarios" / "compiled"


def spec_text(*, env_trans="", sys_trans="", env_liveness="", sys_liveness="x") -> str:
    """Input `y`, which no guarantee mentions; outputs `x`, which the guarantee wants true
    infinitely often, and `z`, which nothing reads."""
    return (
        "[INPUT]\ny\n\n[OUTPUT]\nx\nz\n\n[ENV_INIT]\n! y\n\n[SYS_INIT]\n! x\n! z\n\n"
        f"[ENV_TRANS]\n{env_trans}\n\n[SYS_TRANS]\n{sys_trans}\n\n"
        f"[ENV_LIVENESS]\n{env_liveness}\n\n[SYS_LIVENESS]\n{sys_liveness}\n"
    )


def verdicts(text: str) -> tuple[Verdict, Verdict, bool]:
    """The verdict with the reduction and without, and whether the smaller game is exact."""
    spec = parse_slugsin(text)
    smaller = influence.smaller_game(build(spec))
    on = BuiltinBackend().solve(spec, SynthOptions())
    off = BuiltinBackend().solve(spec, SynthOptions(drop_irrelevant=False))
    return on.verdict, off.verdict, smaller is not None and smaller.exact


def test_an_input_no_guarantee_reads_is_dropped_with_its_assumption():
    # y moves freely and is assumed true infinitely often; x, which the system sets freely,
    # must be true infinitely often: nothing of x's depends on y
    on, off, applied = verdicts(spec_text(env_liveness="y"))
    assert applied and on is off is Verdict.REALIZABLE


def test_an_input_the_guarantees_depend_on_is_kept():
    # x may rise only where y is true: y constrains the next value of a relevant bit
    split = influence.split(*_supports(spec_text(sys_trans="| ! x' y", env_liveness="y")))
    assert "y" in split.relevant and split.trivial


def test_an_environment_that_cannot_keep_its_irrelevant_clauses_is_not_dropped():
    # (a): y' and ! y' at once: the environment has no legal move, so the system wins even
    # with a guarantee it can never meet; without y's clauses it would lose
    on, off, applied = verdicts(spec_text(env_trans="y'\n! y'", sys_trans="! x'"))
    assert not applied and on is off is Verdict.REALIZABLE


def test_a_system_that_cannot_keep_its_irrelevant_clauses_is_not_dropped():
    # (b): z', read by no guarantee, must be both true and false: the system has no move
    text = spec_text(sys_trans="z'\n! z'")
    assert influence.smaller_game(build(parse_slugsin(text))) is None
    on, off, _ = verdicts(text)
    assert on is off is Verdict.UNREALIZABLE


def test_an_assumption_the_environment_cannot_meet_is_not_dropped():
    # (c): y never rises, so "y infinitely often" fails and the system wins whatever it
    # does, x never rising included; without the assumption it loses: the full game decides
    text = spec_text(env_trans="! y'", env_liveness="y", sys_trans="! x'")
    on, off, exact = verdicts(text)
    assert not exact and on is off is Verdict.REALIZABLE
    result = BuiltinBackend().solve(parse_slugsin(text), SynthOptions())
    assert result.symbolic is not None and result.symbolic.iterates.domain is None


def test_a_smaller_game_won_without_an_unmet_assumption_gives_the_strategy():
    # y never rises, but x needs nothing of y: the smaller game wins, and its strategy wins
    # the full game, although its winning set may be smaller than the full game's
    text = spec_text(env_trans="! y'", env_liveness="y")
    spec = parse_slugsin(text)
    result = BuiltinBackend().solve(spec, SynthOptions())
    assert result.verdict is Verdict.REALIZABLE and result.symbolic is not None
    assert result.symbolic.iterates.within and result.strategy is not None
    report = verify(spec, result.strategy, Semantics.STANDARD)
    assert report.ok, report


def test_an_assumption_met_only_after_some_steps_is_dropped():
    # (c) by attractor: y rises only after w has, so the environment needs two steps
    text = (
        "[INPUT]\ny\nw\n\n[OUTPUT]\nx\n\n[ENV_INIT]\n! y\n! w\n\n[SYS_INIT]\n! x\n\n"
        "[ENV_TRANS]\n| ! y' w\n\n[SYS_TRANS]\n\n[ENV_LIVENESS]\ny\n\n[SYS_LIVENESS]\nx\n"
    )
    on, off, applied = verdicts(text)
    assert applied and on is off is Verdict.REALIZABLE


def _supports(text: str) -> list[list[frozenset[str]]]:
    """Each clause's bits, section by section in `influence.split`'s order."""
    sym = build(parse_slugsin(text))
    sections = ("SYS_LIVENESS", "ENV_TRANS", "SYS_TRANS", "ENV_LIVENESS")
    return [
        [
            frozenset(sym.mgr.support(formula_to_bdd(sym.mgr, c.formula)))
            for c in sym.spec.section(s)
        ]
        for s in sections
    ]


@pytest.mark.parametrize("study", ["door", "scouting", "chain"])
def test_a_belief_digit_drops_the_quadcopter_it_cannot_collide_with(study):
    """The flier moves over Digit: its cell, and Digit's previous cell kept to see it, are
    dropped, and the winning states every play reaches are the full game's."""
    spec = load_spec(COMPILED / f"{study}-belief" / "digit.structuredslugs")
    sym = build(spec)
    smaller = influence.smaller_game(sym)
    assert smaller is not None and sym.parts is not None
    irrelevant = {b.split("@")[0] for b in sym.pre if b not in sym.parts.relevant}
    assert irrelevant == {"cell_quad", "prev_digit"}
    assert len(smaller.spec.env_liveness) == 1  # the quadcopter's patrol assumptions went
    # both games solved on the one manager, so that their sets compare directly
    small, whole = winning_set(smaller.spec), winning_set(sym)
    assert small.winning & smaller.domain == whole.winning & smaller.domain
    assert sym.env_init & sym.sys_init & ~smaller.domain == sym.mgr.false  # plays start inside
    assert realizable(sym, small.winning, robotics=False)


def test_the_strategy_from_the_smaller_game_verifies_against_the_full_spec():
    spec = load_spec(COMPILED / "door-belief" / "digit.structuredslugs")
    result = BuiltinBackend().solve(spec, SynthOptions())
    assert result.symbolic is not None and result.symbolic.iterates.domain is not None
    assert result.strategy is not None
    report = verify(spec, result.strategy, Semantics.STANDARD)
    assert report.ok and report.transitions > report.nodes > 100, report


def test_the_option_turns_it_off():
    spec = parse_slugsin(spec_text(env_liveness="y"))
    on = BuiltinBackend().solve(spec, SynthOptions(explicit=False))
    off = BuiltinBackend().solve(spec, SynthOptions(explicit=False, drop_irrelevant=False))
    assert on.symbolic is not None and on.symbolic.iterates.domain is not None
    assert off.symbolic is not None and off.symbolic.iterates.domain is None
