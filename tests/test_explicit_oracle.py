"""The explicit GR(1) oracle on tiny games whose answers can be worked out by hand, and the
two algorithms inside it against each other."""

from __future__ import annotations

import random
from collections.abc import Callable

import pytest

from support.explicit_gr1 import (
    ROBOTICS,
    STANDARD,
    Solution,
    build_game,
    check_counterstrategy,
    check_strategy,
    members,
    solve,
    truth_table,
    win_fixpoint,
    win_zielonka,
)
from support.randspec import allowed_variables, random_spec
from teamsynth.slugs.automaton import Automaton, AutomatonNode
from teamsynth.slugs.formula import evaluate
from teamsynth.slugs.slugsin import FORMULA_SECTIONS, parse_slugsin


def slugsin(inputs: str, outputs: str, **sections: str | list[str]) -> str:
    """Spec text; sections by lower-case name, each one formula or a list of them."""
    lines = ["[INPUT]", *inputs.split(), "[OUTPUT]", *outputs.split()]
    for name in FORMULA_SECTIONS:
        body = sections.pop(name.lower(), [])
        lines += [f"[{name}]", *([body] if isinstance(body, str) else body)]
    assert not sections, f"unknown sections {sections}"
    return "\n".join(lines) + "\n"


def oracle(text: str) -> Solution:
    return solve(parse_slugsin(text), cross_check=True)


def winning_set_is(sol: Solution, expected: Callable[[dict[str, bool]], bool]) -> None:
    game = sol.game
    want = {s for s in range(game.n_states) if expected(game.valuation(s))}
    got = set(members(sol.win))
    show = game.valuation
    assert got == want, (
        f"winning: {[show(s) for s in sorted(got)]}\nexpected: {[show(s) for s in sorted(want)]}"
    )


def test_trivial_loop_wins_everywhere():
    # No constraints at all: every env move has a legal answer and the only guarantee is
    # TRUE, met on every transition. Every state wins; both semantics realizable.
    sol = oracle(slugsin("a", "x"))
    winning_set_is(sol, lambda v: True)
    assert sol.realizable(STANDARD) and sol.realizable(ROBOTICS)


def test_dead_end_loses_everywhere():
    # SYS_TRANS is FALSE: the env always has a legal move (ENV_TRANS is TRUE) and the system
    # can never answer it. W is empty; nothing is realizable.
    sol = oracle(slugsin("a", "x", sys_trans="0"))
    winning_set_is(sol, lambda v: False)
    assert not sol.realizable(STANDARD) and not sol.realizable(ROBOTICS)


def test_environment_that_cannot_move_loses_everywhere():
    # ENV_TRANS is FALSE: no state has a legal env move, so the system wins everywhere, even
    # with SYS_TRANS FALSE and an impossible guarantee.
    sol = oracle(slugsin("a", "x", env_trans="0", sys_trans="0", sys_liveness="0"))
    winning_set_is(sol, lambda v: True)
    assert sol.realizable(STANDARD) and sol.realizable(ROBOTICS)


def test_environment_stuck_only_where_a_is_false():
    # ENV_TRANS `a` (a pre-state condition): from a=false the env cannot move (system wins);
    # from a=true it can, and SYS_TRANS FALSE leaves no answer (system loses). W = {a}'.
    # Standard: input a=true is allowed initially and no output wins with it: unrealizable.
    # Robotics with ENV_INIT `! a`: the init states all have a=false: realizable.
    sol = oracle(slugsin("a", "x", env_trans="a", sys_trans="0"))
    winning_set_is(sol, lambda v: not v["a"])
    assert not sol.realizable(STANDARD) and not sol.realizable(ROBOTICS)
    sol = oracle(slugsin("a", "x", env_init="! a", env_trans="a", sys_trans="0"))
    assert sol.realizable(STANDARD) and sol.realizable(ROBOTICS)


def test_environment_can_walk_into_its_own_dead_end_but_will_not():
    # ENV_TRANS `! a`: from a=true the env is stuck (system wins). From a=false it may pick
    # a'=false forever, and the guarantee FALSE then never holds: system loses. W = {a}.
    sol = oracle(slugsin("a", "x", env_trans="! a", sys_liveness="0"))
    winning_set_is(sol, lambda v: v["a"])


def test_system_answers_after_seeing_the_input_but_cannot_predict_it():
    # Mealy: x' = a' is always possible, the system sees a' before choosing x'. But x = a'
    # (the current output must equal the next input) lets the env pick a' != x: no answer.
    copy = oracle(slugsin("a", "x", sys_trans="! ^ x' a'"))
    winning_set_is(copy, lambda v: True)
    predict = oracle(slugsin("a", "x", sys_trans="! ^ x a'"))
    winning_set_is(predict, lambda v: False)


def test_guarantee_blocked_by_environment_unless_assumed():
    # x' must copy a', and the goal is x'. Without assumptions the env holds a' false
    # forever and the goal never holds: W empty. Assuming GF a' makes every state win.
    # The assumption `a` (on the pre state) is the same up to a shift by one step.
    spec = {"sys_trans": "! ^ x' a'", "sys_liveness": "x'"}
    winning_set_is(oracle(slugsin("a", "x", **spec)), lambda v: False)
    winning_set_is(oracle(slugsin("a", "x", env_liveness="a'", **spec)), lambda v: True)
    winning_set_is(oracle(slugsin("a", "x", env_liveness="a", **spec)), lambda v: True)
    # GF ! a' does not help: keeping a' false forever satisfies it, and x' never holds.
    winning_set_is(oracle(slugsin("a", "x", env_liveness="! a'", **spec)), lambda v: False)


def test_two_assumptions_are_not_one_conjunction():
    # x' = a' & b', goal x'. Assuming GF a' and GF b' separately, the env may alternate
    # a and b and never raise both at once: W empty. Assuming GF (a' & b') wins everywhere.
    spec = {"sys_trans": "! ^ x' & a' b'", "sys_liveness": "x'"}
    winning_set_is(oracle(slugsin("a b", "x", env_liveness=["a'", "b'"], **spec)), lambda v: False)
    winning_set_is(oracle(slugsin("a b", "x", env_liveness="& a' b'", **spec)), lambda v: True)


def test_liveness_is_evaluated_on_transitions():
    # The goal `^ x x'` (x changes) holds on a transition, not a state. Unconstrained, the
    # system toggles x forever: W is everything. With SYS_TRANS x' = x it can never change.
    winning_set_is(oracle(slugsin("a", "x", sys_liveness="^ x x'")), lambda v: True)
    frozen = oracle(slugsin("a", "x", sys_trans="! ^ x x'", sys_liveness="^ x x'"))
    winning_set_is(frozen, lambda v: False)


def test_two_guarantees_need_visiting_both():
    # Goals x' and ! x' (both infinitely often): toggling satisfies both. If x may only be
    # switched on while a holds (SYS_TRANS `| x | ! x' a`, i.e. x' -> x | a), the env keeps
    # a false forever: from x=true the system can still go to !x, but never back. W empty.
    goals = ["x'", "! x'"]
    winning_set_is(oracle(slugsin("a", "x", sys_liveness=goals)), lambda v: True)
    gated = oracle(slugsin("a", "x", sys_trans="| x | ! x' a", sys_liveness=goals))
    winning_set_is(gated, lambda v: False)
    # Assuming GF a rescues it.
    winning_set_is(
        oracle(slugsin("a", "x", sys_trans="| x | ! x' a", sys_liveness=goals, env_liveness="a")),
        lambda v: True,
    )


def test_violating_an_assumption_forever_is_a_win():
    # Goal FALSE: the system wins only where the env must fail its assumption. Assuming
    # GF a', the env raises a now and then and wins: W empty. If ENV_TRANS `! a'` forbids
    # raising a, every env play violates GF a': W is everything.
    winning_set_is(oracle(slugsin("a", "x", env_liveness="a'", sys_liveness="0")), lambda v: False)
    trapped = oracle(slugsin("a", "x", env_trans="! a'", env_liveness="a'", sys_liveness="0"))
    winning_set_is(trapped, lambda v: True)


def test_robotics_semantics_needs_every_init_state_to_win():
    # SYS_TRANS `& b b'`: a transition is legal only from a state with b, into one with b.
    # States with !b are dead ends for the system (the env can always move): W = {b}.
    # Standard, SYS_INIT empty: for each input choose b=true: realizable. Robotics: the init
    # states are all four states, two of them with !b: unrealizable. With SYS_INIT `b` both.
    sol = oracle(slugsin("a", "b", sys_trans="& b b'"))
    winning_set_is(sol, lambda v: v["b"])
    assert sol.realizable(STANDARD) and not sol.realizable(ROBOTICS)
    sol = oracle(slugsin("a", "b", sys_init="b", sys_trans="& b b'"))
    assert sol.realizable(STANDARD) and sol.realizable(ROBOTICS)


def test_standard_semantics_quantifies_inputs_first():
    # W = {b = a} (SYS_TRANS `& ! ^ a b ! ^ a' b'`: pre and post must have b = a).
    # Standard: each input a has its output b = a in W: realizable. Robotics: (a, !a) is an
    # init state outside W: unrealizable. With SYS_INIT `b`, standard needs b=true to win
    # for a=false as well: it does not, unrealizable.
    trans = "& ! ^ a b ! ^ a' b'"
    sol = oracle(slugsin("a", "b", sys_trans=trans))
    winning_set_is(sol, lambda v: v["a"] == v["b"])
    assert sol.realizable(STANDARD) and not sol.realizable(ROBOTICS)
    assert not oracle(slugsin("a", "b", sys_init="b", sys_trans=trans)).realizable(STANDARD)
    # With ENV_INIT `a` only a=true starts, and b=true wins with it.
    assert oracle(slugsin("a", "b", env_init="a", sys_init="b", sys_trans=trans)).realizable(
        STANDARD
    )


def test_empty_init_sections_in_robotics_semantics_are_vacuous():
    # ENV_INIT FALSE: no init state at all. Robotics: vacuously realizable; standard too (no
    # initial input to answer), whatever the game.
    sol = oracle(slugsin("a", "x", env_init="0", sys_trans="0"))
    assert sol.realizable(STANDARD) and sol.realizable(ROBOTICS)


# --- the two algorithms, the evaluator, the strategy checker ---------------------------------


@pytest.mark.parametrize("chunk", range(4))
def test_fixpoint_and_zielonka_agree_on_random_specs(chunk):
    for seed in range(chunk * 100, chunk * 100 + 100):
        text = random_spec(random.Random(seed))
        game = build_game(parse_slugsin(text))
        a, b = win_fixpoint(game), win_zielonka(game)
        assert a == b, f"seed {seed}\n{text}\nfixpoint {members(a)}\nzielonka {members(b)}"


@pytest.mark.parametrize("seed", range(30))
def test_truth_tables_match_evaluate(seed):
    text = random_spec(random.Random(seed))
    spec = parse_slugsin(text)
    variables = spec.inputs + spec.outputs
    n = len(variables)
    for name in FORMULA_SECTIONS:
        for clause in spec.section(name):
            table = truth_table(clause.formula, variables)
            for t in range(1 << (2 * n)):
                val = {v: bool(t >> k & 1) for k, v in enumerate(variables)}
                val.update({v + "'": bool(t >> (n + k) & 1) for k, v in enumerate(variables)})
                assert bool(table >> t & 1) == evaluate(clause.formula, val), (seed, clause.text)


def test_random_specs_respect_the_sections_variables_and_mix_verdicts():
    verdicts = {STANDARD: 0, ROBOTICS: 0}
    for seed in range(300):
        text = random_spec(random.Random(seed))
        spec = parse_slugsin(text)  # raises on a variable not allowed in its section
        assert 1 <= len(spec.inputs) <= 3 and 1 <= len(spec.outputs) <= 3
        for name in FORMULA_SECTIONS:
            assert len(spec.section(name)) <= 2
            allowed = set(allowed_variables(name, list(spec.inputs), list(spec.outputs)))
            for clause in spec.section(name):
                names = {
                    tok for tok in clause.text.split() if tok not in "&|^!$?" and not tok.isdigit()
                }
                assert names <= allowed, (seed, name, clause.text)
        sol = solve(spec)
        for sem in verdicts:
            verdicts[sem] += sol.realizable(sem)
    assert all(90 <= count <= 210 for count in verdicts.values()), verdicts


def _toggle_game():
    # [INPUT] a, [OUTPUT] x, goal: x changes. A correct strategy: two nodes per input value
    # would do; here x simply toggles, whatever a does (states as (a, x)).
    return oracle(slugsin("a", "x", sys_liveness="^ x x'"))


def test_strategy_checker_accepts_a_correct_strategy():
    sol = _toggle_game()
    # nodes: 0 (a0,x0) 1 (a1,x0) 2 (a0,x1) 3 (a1,x1); from x0 go to x1 and back
    nodes = (
        AutomatonNode(0, (0, 0), (2, 3)),
        AutomatonNode(0, (1, 0), (2, 3)),
        AutomatonNode(0, (0, 1), (0, 1)),
        AutomatonNode(0, (1, 1), (0, 1)),
    )
    a = Automaton(("a", "x"), nodes, initial=4)
    assert check_strategy(sol.game, sol.win, a, ROBOTICS) == []


def test_strategy_checker_rejects_a_cycle_missing_the_goal():
    sol = _toggle_game()
    # x never changes: a cycle with every (TRUE) assumption and never the goal
    nodes = (AutomatonNode(0, (0, 0), (0, 1)), AutomatonNode(0, (1, 0), (0, 1)))
    problems = check_strategy(sol.game, sol.win, Automaton(("a", "x"), nodes, initial=2), STANDARD)
    assert any("never guarantee 0" in p for p in problems), problems


def test_strategy_checker_rejects_unanswered_inputs_and_illegal_edges():
    sol = oracle(slugsin("a", "x", sys_trans="& ! x ! x'"))  # W = {!x}
    # node 0 answers only a'=0 (a'=1 has no successor); node 1 has x: outside W, and its
    # edge to itself sets x'=1, violating SYS_TRANS
    nodes = (AutomatonNode(0, (0, 0), (0,)), AutomatonNode(0, (1, 1), (1,)))
    problems = check_strategy(sol.game, sol.win, Automaton(("a", "x"), nodes, initial=1), STANDARD)
    assert any("have no successor" in p for p in problems), problems
    assert any("violates SYS_TRANS" in p for p in problems), problems
    assert any("not in the winning set" in p for p in problems), problems


def _blocked_goal_game():
    # x' needs a' and the goal is x: keeping a down, the environment wins everywhere
    return oracle(slugsin("a", "x", sys_trans="| ! x' a'", sys_liveness="x"))


def _nodes(*spec: tuple[tuple[int, int], tuple[int, ...]]) -> tuple[AutomatonNode, ...]:
    return tuple(AutomatonNode(0, state, trans) for state, trans in spec)


def test_counterstrategy_checker_accepts_an_environment_that_keeps_the_input_down():
    sol = _blocked_goal_game()
    assert sol.win == 0
    a = Automaton(("a", "x"), _nodes(((0, 0), (0,)), ((0, 1), (0,))), initial=2)
    assert check_counterstrategy(sol.game, sol.win, a, STANDARD) == []
    assert check_counterstrategy(sol.game, sol.win, a, ROBOTICS) == []


def test_counterstrategy_checker_rejects_a_play_that_reaches_the_goal():
    sol = _blocked_goal_game()
    # from (0,0) the environment raises a; the answer x'=1 leads to a play through the goal
    nodes = _nodes(((0, 0), (1, 2)), ((1, 0), (0,)), ((1, 1), (0,)))
    problems = check_counterstrategy(sol.game, sol.win, Automaton(("a", "x"), nodes, 1), ROBOTICS)
    assert any("meets every guarantee" in p for p in problems), problems


def test_counterstrategy_checker_rejects_a_system_answer_left_out_and_a_missing_start():
    sol = _blocked_goal_game()
    # a' = 1 allows the answers x' = 0 and x' = 1, but only x' = 1 is followed; and under
    # standard semantics the system may also start in (0,1), which has no node
    nodes = _nodes(((0, 0), (1,)), ((1, 1), (0,)))
    problems = check_counterstrategy(sol.game, sol.win, Automaton(("a", "x"), nodes, 1), STANDARD)
    assert any("!= legal answers" in p for p in problems), problems
    assert any("not every SYS_INIT state" in p for p in problems), problems


def test_counterstrategy_checker_rejects_an_environment_breaking_its_assumption():
    # the system never sets x; the environment must still raise a infinitely often
    sol = oracle(slugsin("a", "x", sys_trans="! x'", env_liveness="a", sys_liveness="x"))
    assert sol.win == 0
    lazy = Automaton(("a", "x"), _nodes(((0, 0), (0,)), ((0, 1), (0,))), initial=2)
    problems = check_counterstrategy(sol.game, sol.win, lazy, STANDARD)
    assert any("avoiding assumption 0" in p for p in problems), problems
    fair = Automaton(("a", "x"), _nodes(((0, 0), (2,)), ((0, 1), (2,)), ((1, 0), (0,))), 2)
    assert check_counterstrategy(sol.game, sol.win, fair, STANDARD) == []


def test_counterstrategy_checker_rejects_nodes_the_system_wins():
    sol = _toggle_game()  # the system wins everywhere
    a = Automaton(("a", "x"), _nodes(((0, 0), (0, 1)), ((0, 1), (0, 1))), initial=2)
    problems = check_counterstrategy(sol.game, sol.win, a, STANDARD)
    assert any("in the system's winning set" in p for p in problems), problems
