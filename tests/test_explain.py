"""`teamsynth explain` on tiny hand-built specs with obvious answers: the core by ddmin, the
lines it is shown at, the assumptions it needs, the environment's play, the sanity checks."""

from __future__ import annotations

from pathlib import Path

import pytest

from teamsynth.explain.checks import can_force_violation, sanity_checks, satisfiable
from teamsynth.explain.clauses import ClauseGame
from teamsynth.explain.core import find_core, problems
from teamsynth.explain.ddmin import ddmin
from teamsynth.explain.explanation import ExplainOptions, explain
from teamsynth.explain.sources import spec_subject


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def game_of(path: Path, robotics: bool = False) -> ClauseGame:
    s = spec_subject(path)
    return ClauseGame(s.spec, s.clauses, robotics)


def lines_of(game: ClauseGame, indices) -> list[int | None]:
    return sorted(game.clauses[i].line for i in indices)


# --- ddmin ---------------------------------------------------------------------------------


def test_ddmin_finds_the_one_minimal_subset_of_a_monotone_property():
    asked = []

    def holds(s: list[int]) -> bool:
        asked.append(frozenset(s))
        return {3, 7, 11} <= set(s)

    assert ddmin(list(range(16)), holds) == [3, 7, 11]
    # it never answers from a subset it did not try: the last granularity tried each removal
    for x in (3, 7, 11):
        assert frozenset({3, 7, 11} - {x}) in asked or any(
            a >= {3, 7, 11} - {x} and x not in a for a in asked
        )


def test_ddmin_returns_nothing_when_nothing_is_needed_and_keeps_a_whole_minimal_list():
    assert ddmin([1, 2, 3], lambda s: True) == []
    assert ddmin([1, 2, 3], lambda s: set(s) == {1, 2, 3}) == [1, 2, 3]


# --- cores ---------------------------------------------------------------------------------

#: x must hold infinitely often, but line 9 forbids it: lines 9 and 12 are the core; the
#: environment's e and the other guarantees play no part
NEVER_X = """\
[INPUT]
e
[OUTPUT]
x
y
[SYS_INIT]
! y
[SYS_TRANS]
! x'
| y' ! y'
[SYS_LIVENESS]
x
y
"""


def test_the_core_is_the_guarantee_the_safety_line_contradicts_at_their_lines(tmp_path):
    game = game_of(write(tmp_path, "never.slugsin", NEVER_X))
    core = find_core(game)
    assert core is not None
    assert lines_of(game, core.guarantees) == [9, 12]
    assert core.assumptions == ()
    assert problems(game, core) == []


def test_a_realizable_spec_has_no_core(tmp_path):
    text = NEVER_X.replace("! x'\n", "")
    assert find_core(game_of(write(tmp_path, "ok.slugsin", text))) is None


STRUCTURED = """\
# a counter that must reach 3 but may only count to 2
[INPUT]
go

[OUTPUT]
n:0...5

[SYS_INIT]
n = 0

[SYS_TRANS]
# never past 2
n' <= 2   # the culprit
n' = n | n' = n + 1

[SYS_LIVENESS]
n = 3
"""


def test_a_structured_spec_shows_the_core_at_its_own_lines_and_never_a_range_limit(tmp_path):
    path = write(tmp_path, "count.structuredslugs", STRUCTURED)
    game = game_of(path)
    core = find_core(game)
    assert core is not None
    shown = [game.clauses[i] for i in core.guarantees]
    assert [(c.section, c.line) for c in shown] == [("SYS_TRANS", 13), ("SYS_LIVENESS", 17)]
    assert [c.text for c in shown] == ["n' <= 2", "n = 3"]  # the user's text, comment dropped
    assert all(not game.clauses[i].limit for i in core.guarantees + core.assumptions)
    assert any(c.limit for c in game.clauses)  # n's range: kept in every subset, never shown


#: the system must start with x and y, but not both (lines 13-15), and x only where the
#: environment starts with e. Without ENV_INIT's e (line 7) the environment starts without
#: it, and lines 13 and 14 alone already lose: the core needs line 7, not lines 9 and 11.
NEEDS_ASSUMPTIONS = """\
[INPUT]
e
[OUTPUT]
x
y
[ENV_INIT]
e
[ENV_TRANS]
| e ! e
[ENV_LIVENESS]
e
[SYS_INIT]
& x e
y
! & x y
"""


def test_the_core_keeps_the_assumptions_its_smaller_subsets_need(tmp_path):
    game = game_of(write(tmp_path, "copy.slugsin", NEEDS_ASSUMPTIONS))
    core = find_core(game)
    assert core is not None
    assert problems(game, core) == []
    assert lines_of(game, core.guarantees) == [13, 14, 15]
    assert lines_of(game, core.assumptions) == [7]
    # each needed assumption is needed: without it some one-smaller subset loses
    for a in core.assumptions:
        rest = [x for x in core.assumptions if x != a]
        assert any(
            not game.realizable([x for x in core.guarantees if x != g], rest)
            for g in core.guarantees
        )


def test_without_minimising_assumptions_every_one_is_listed(tmp_path):
    game = game_of(write(tmp_path, "copy.slugsin", NEEDS_ASSUMPTIONS))
    core = find_core(game, assumptions=False)
    assert core is not None and core.assumptions == game.assumptions


# --- the environment's play ----------------------------------------------------------------


def test_the_play_loops_where_the_system_never_meets_its_liveness(tmp_path):
    e = explain(spec_subject(write(tmp_path, "never.slugsin", NEVER_X)))
    assert not e.realizable and e.play is not None
    play = e.play
    assert play.loop_from is not None and play.stuck_input is None
    assert all(step["x"] is False for step in play.outputs)  # x never holds, so it loses


DEAD_END = """\
[INPUT]
e
[OUTPUT]
x
[SYS_TRANS]
| ! e' x'
! x'
"""


def test_the_play_ends_in_the_input_the_system_cannot_answer(tmp_path):
    e = explain(spec_subject(write(tmp_path, "dead.slugsin", DEAD_END)))
    assert e.play is not None
    assert e.play.loop_from is None and e.play.stuck_input == {"e": True}


def test_the_json_has_one_schema(tmp_path):
    data = explain(spec_subject(write(tmp_path, "never.slugsin", NEVER_X))).to_json()
    assert set(data) == {
        "spec", "agent", "verdict", "semantics", "core", "sentence", "play", "warnings",
        "solves", "explain_s",
    }  # fmt: skip
    assert data["verdict"] == "unrealizable" and data["agent"] is None
    (first, second) = data["core"]["guarantees"]
    assert first == {
        "section": "SYS_TRANS", "line": 9, "text": "! x'", "origin": None, "meaning": None,
    }  # fmt: skip
    assert second["line"] == 12
    assert set(data["play"]) == {"steps", "loop_from", "dead_end_input", "no_start"}
    assert set(data["play"]["steps"][0]) == {"environment", "system"}


# --- sanity checks -------------------------------------------------------------------------

VACUOUS = """\
[INPUT]
e
f
[OUTPUT]
x
[ENV_INIT]
e
! f
[ENV_TRANS]
| ! e e'
| ! e ! f'
[ENV_LIVENESS]
f
[SYS_LIVENESS]
x
"""


def test_assumptions_no_play_can_satisfy_are_vacuous_with_their_own_core(tmp_path):
    game = game_of(write(tmp_path, "vacuous.slugsin", VACUOUS))
    assert not satisfiable(game, game.assumptions)
    (warning,) = sanity_checks(game)
    # e holds from the start for ever, and f never while it does: f is never true again
    assert warning.kind == "vacuity"
    assert lines_of(game, warning.core) == [7, 10, 11, 13]


#: the system may raise x, and while x holds the environment may not raise e; yet it must
#: raise e infinitely often: the system can force it to break its assumptions
NOT_SEPARATED = """\
[INPUT]
e
[OUTPUT]
x
[ENV_TRANS]
| ! x ! e'
[ENV_LIVENESS]
e
[SYS_LIVENESS]
! x
"""


def test_a_system_that_can_force_the_environment_to_break_its_assumptions_is_warned(tmp_path):
    game = game_of(write(tmp_path, "apart.slugsin", NOT_SEPARATED))
    assert satisfiable(game, game.assumptions)
    assert can_force_violation(game, game.assumptions)
    (warning,) = sanity_checks(game)
    assert warning.kind == "well-separation"
    assert lines_of(game, warning.core) == [6, 8]


def test_a_well_separated_satisfiable_spec_has_no_warning(tmp_path):
    game = game_of(write(tmp_path, "copy.slugsin", NEEDS_ASSUMPTIONS))
    assert sanity_checks(game) == ()


def test_checks_come_with_the_explanation_only_when_asked(tmp_path):
    subject = spec_subject(write(tmp_path, "apart.slugsin", NOT_SEPARATED))
    assert explain(subject).warnings == ()
    (w,) = explain(subject, ExplainOptions(checks=True)).warnings
    assert [c.line for c in w.clauses] == [6, 8]


@pytest.mark.parametrize("robotics", [False, True])
def test_robotics_semantics_is_the_games_own(tmp_path, robotics):
    """SYS_INIT allows x either way; the environment's first e decides: under standard
    semantics the system picks x after seeing e, under robotics every allowed start must win."""
    text = "[INPUT]\ne\n[OUTPUT]\nx\n[SYS_TRANS]\n| ! x x'\n| x ! x'\n[SYS_LIVENESS]\n| ! e x\n"
    game = game_of(write(tmp_path, "init.slugsin", text), robotics)
    core = find_core(game)
    assert (core is None) is (not robotics)


COUNT_TO_TWO = """\
[OUTPUT]
n:0...3
[SYS_TRANS]
n' = n | n' = n + 1
n' != 1
[SYS_LIVENESS]
n = 2
"""


def test_a_looser_games_winning_set_as_the_start_gives_the_same_winning_set(tmp_path):
    """Fewer guarantees win more: a looser game's W contains the tighter game's, so the
    engine may start Z there (fixpoint.winning_set's `start`), as the clause game does, and
    reach the same W (here n = 1 or 2: from 0 the counter cannot pass 1, from 3 not reach 2)."""
    from teamsynth.synth.fixpoint import winning_set

    game = game_of(write(tmp_path, "count.structuredslugs", COUNT_TO_TWO))
    every, tight = game.assumptions, game.guarantees
    plain = winning_set(game.symbolic(tight, every)).winning
    assert plain not in (game.mgr.true, game.mgr.false)
    for g in tight:
        loose = winning_set(game.symbolic([x for x in tight if x != g], every)).winning
        assert loose != plain and (plain & ~loose) == game.mgr.false
        assert winning_set(game.symbolic(tight, every), start=loose).winning == plain
