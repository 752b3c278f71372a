"""The built-in engine on tiny games with obvious answers, and its contract as a backend."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from support.backend_contract import BackendContract
from support.corpus import CORPUS, require_corpus
from teamsynth.budget import Budget
from teamsynth.slugs.automaton import automaton_to_json
from teamsynth.slugs.load import load_spec
from teamsynth.slugs.slugsin import parse_slugsin
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.fixpoint import cpre, realizable, winning_set
from teamsynth.synth.result import Semantics, SynthOptions, Verdict
from teamsynth.synth.symbolic import build

ROOT = Path(__file__).resolve().parents[1]
CORRIDOR = ROOT / "examples" / "corridor.structuredslugs"


class TestBuiltinContract(BackendContract):
    def backend(self) -> BuiltinBackend:
        return BuiltinBackend()


def game(**sections: str):
    """A SymbolicSpec with input `a`, output `x` and the given sections."""
    text = "[INPUT]\na\n[OUTPUT]\nx\n"
    for name, body in sections.items():
        text += f"[{name.upper()}]\n{body}\n"
    return build(parse_slugsin(text))


def assert_same(sym, got, expected_expr: str) -> None:
    expected = sym.mgr.add_expr(expected_expr)
    assert got == expected, f"got {sym.mgr.to_expr(got)}, expected {expected_expr}"


def test_trivial_loop_wins_everywhere() -> None:
    sym = game(sys_trans="1")
    assert_same(sym, winning_set(sym).winning, "TRUE")


def test_system_without_a_move_loses_everywhere() -> None:
    sym = game(sys_trans="0")
    assert_same(sym, winning_set(sym).winning, "FALSE")


def test_environment_that_cannot_move_loses_everywhere_it_is_stuck() -> None:
    # ENV_TRANS allows a move only from states with a; elsewhere the environment is stuck,
    # which SLUGS counts as a win for the system, even with SYS_TRANS false.
    sym = game(env_trans="a", sys_trans="0")
    assert_same(sym, winning_set(sym).winning, "! a")


def test_cpre_lets_the_system_see_the_next_input() -> None:
    # x' = a' is winnable only because the environment moves first (Mealy system).
    sym = game(sys_trans="! ^ x' a'")
    assert_same(sym, cpre(sym, sym.mgr.true), "TRUE")
    assert_same(sym, winning_set(sym).winning, "TRUE")


def test_cpre_quantifies_the_input_universally() -> None:
    # x' = a is a choice the system can make whatever the input; x' = a' & a' cannot be
    # forced because the environment may choose !a'.
    sym = game(sys_trans="& ! ^ x' a' a'")
    assert_same(sym, cpre(sym, sym.mgr.true), "FALSE")


def test_guarantee_the_environment_can_block_is_lost() -> None:
    # x may rise only while a is up; the environment keeps a down forever.
    sym = game(sys_trans="| ! x' a'", sys_liveness="x")
    assert_same(sym, winning_set(sym).winning, "FALSE")


def test_assumption_makes_the_blocked_guarantee_winnable() -> None:
    sym = game(sys_trans="| ! x' a'", env_liveness="a", sys_liveness="x'")
    assert_same(sym, winning_set(sym).winning, "TRUE")


def test_liveness_is_evaluated_on_transitions() -> None:
    # the goal "x changes" is met on every step where the system toggles x
    sym = game(sys_liveness="^ x x'")
    assert_same(sym, winning_set(sym).winning, "TRUE")
    sym = game(sys_trans="! ^ x x'", sys_liveness="^ x x'")
    assert_same(sym, winning_set(sym).winning, "FALSE")


def test_robotics_semantics_demands_every_initial_state_win() -> None:
    # x must stay as it is and be true infinitely often: only states with x win.
    sym = game(sys_trans="! ^ x x'", sys_liveness="x")
    w = winning_set(sym).winning
    assert_same(sym, w, "x")
    assert realizable(sym, w, robotics=False)  # the system picks x initially
    assert not realizable(sym, w, robotics=True)  # the state with !x is allowed too


def test_recycling_gives_the_same_winning_set_and_strategy() -> None:
    require_corpus()
    spec = parse_slugsin((CORPUS / "slugs-examples" / "two_customer_waiter.txt").read_text())
    plain = BuiltinBackend().solve(spec, SynthOptions(recycle=False))
    warm = BuiltinBackend().solve(spec, SynthOptions(recycle=True))
    assert plain.verdict is warm.verdict is Verdict.REALIZABLE
    assert automaton_to_json(plain.strategy) == automaton_to_json(warm.strategy)


def test_reordering_does_not_change_the_strategy() -> None:
    spec = parse_slugsin(
        "[INPUT]\na\nb\n[OUTPUT]\nx\ny\n[SYS_TRANS]\n| ! a' x'\n[ENV_LIVENESS]\n^ a b\n"
        "[SYS_LIVENESS]\n& x y\n! y\n"
    )
    on = BuiltinBackend().solve(spec, SynthOptions(reorder=True))
    off = BuiltinBackend().solve(spec, SynthOptions(reorder=False))
    assert automaton_to_json(on.strategy) == automaton_to_json(off.strategy)


def test_initial_nodes_come_first_with_rank_zero_in_lexicographic_order() -> None:
    spec = parse_slugsin("[INPUT]\na\n[OUTPUT]\nx\n[SYS_LIVENESS]\nx\n! x\n")
    a = BuiltinBackend().solve(spec, SynthOptions(semantics=Semantics.ROBOTICS)).strategy
    assert a.initial == 4
    assert [n.state for n in a.nodes[:4]] == [(0, 0), (0, 1), (1, 0), (1, 1)]
    assert all(n.rank == 0 for n in a.nodes[:4])
    assert {n.rank for n in a.nodes} <= {0, 1}


def test_strategy_file_is_identical_across_processes(tmp_path) -> None:
    # Python's hash randomisation and CUDD's memory layout must not leak into the output.
    code = (
        "import sys; from teamsynth.synth.run import synthesize_file;"
        "from teamsynth.synth.result import SynthOptions;"
        "synthesize_file(sys.argv[1], SynthOptions(), strategy_path=sys.argv[2])"
    )
    outputs = []
    for seed in ("1", "2"):
        path = tmp_path / f"seed-{seed}.json"
        # this interpreter, this checkout's teamsynth first on the path, the rest of the
        # environment as it is: only the hash seed differs between the two processes
        env = {**os.environ, "PYTHONHASHSEED": seed, "PYTHONPATH": _this_checkout_first()}
        subprocess.run([sys.executable, "-c", code, CORRIDOR, path], check=True, env=env)
        outputs.append(path.read_text())
    assert outputs[0] == outputs[1]
    assert '"nodes"' in outputs[0]


def _this_checkout_first() -> str:
    return os.pathsep.join(filter(None, (str(ROOT / "src"), os.environ.get("PYTHONPATH"))))


class StepClock:
    """A clock that moves one second per reading: a budget of N "seconds" runs out after N
    checks, whatever the machine's speed (no wall-clock time in unit tests)."""

    def __init__(self) -> None:
        self.readings = 0

    def __call__(self) -> float:
        self.readings += 1
        return float(self.readings)


def _solve_within_steps(steps: float | None) -> tuple[Verdict, str, int]:
    spec = load_spec(CORRIDOR)
    clock = StepClock()
    with Budget(steps, clock=clock).active():
        result = BuiltinBackend().solve(spec, SynthOptions())
    return result.verdict, result.message, clock.readings


def test_a_budget_running_out_midway_gives_a_timeout_verdict_naming_the_limit() -> None:
    verdict, _, checks = _solve_within_steps(None)
    assert verdict is Verdict.REALIZABLE and checks > 10  # the loops check as they go
    verdict, message, _ = _solve_within_steps(checks // 2)
    assert verdict is Verdict.TIMEOUT
    assert f"{checks // 2} s" in message


def test_extra_sections_are_reported_unsupported() -> None:
    spec = parse_slugsin("[INPUT]\na\n[OUTPUT]\nx\n[OBSERVABLE_INPUT]\nb\n")
    result = BuiltinBackend().solve(spec, SynthOptions())
    assert result.verdict is Verdict.UNSUPPORTED
    assert "OBSERVABLE_INPUT" in result.message
