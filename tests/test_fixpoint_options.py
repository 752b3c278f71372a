"""Every speed heuristic of the engine computes what the plain fixpoint computes.

The plain fixpoint is `winning_set` with every heuristic off; each heuristic alone, and all of
them together, must give the same winning set on the registry's specs and on random specs
(tests/support/randspec.py), the same verdict under both semantics, and byte-identical strategies.
"""

from __future__ import annotations

import dataclasses
import random
from pathlib import Path

import pytest

from support.randspec import random_spec
from support.registry import EXAMPLES
from teamsynth.compiler.compile import compile_agent
from teamsynth.scenario.load import load_scenario
from teamsynth.slugs.automaton import automaton_to_json
from teamsynth.slugs.slugsin import Spec, parse_slugsin
from teamsynth.slugs.structured import compile_structured
from teamsynth.synth import fixpoint
from teamsynth.synth.builtin import BuiltinBackend, SymbolicStrategy
from teamsynth.synth.fixpoint import Layers, realizable, winning_set
from teamsynth.synth.order import (
    adopt_if_smaller,
    current_order,
    entanglement,
    following,
    formula_orders,
    merged,
    split_order,
    static_order,
)
from teamsynth.synth.result import STRATEGY_LAYERS, Semantics, SynthOptions
from teamsynth.synth.symbolic import build
from teamsynth.synth.verify import verify

PLAIN = dict(recycle=False, early=False, per_goal=False)
#: each heuristic of `winning_set` alone, then all of them
HEURISTICS = {
    "recycle": dict(PLAIN, recycle=True),
    "early": dict(PLAIN, early=True),
    "per_goal": dict(PLAIN, per_goal=True),
    "all": dict(recycle=True, early=True, per_goal=True),
}
#: the SynthOptions switches of the same heuristics, plus those outside `winning_set`
OPTION_NAMES = ("recycle", "early_fixpoints", "z_per_goal", "stop_when_lost", "static_order")
ALL_OFF = SynthOptions(**{name: False for name in OPTION_NAMES})

RANDOM_SEEDS = range(80)
SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"


def specs() -> list[tuple[str, Spec]]:
    registry = [(f"registry:{e.name}", e.spec()) for e in EXAMPLES]
    rand = [
        (f"random:{seed}", parse_slugsin(random_spec(random.Random(seed)), f"<random {seed}>"))
        for seed in RANDOM_SEEDS
    ]
    return registry + rand


SPECS = specs()


@pytest.mark.parametrize(("name", "spec"), SPECS, ids=[n for n, _ in SPECS])
def test_each_heuristic_gives_the_plain_winning_set(name: str, spec: Spec) -> None:
    sym = build(spec)
    plain = winning_set(sym, **PLAIN).winning
    for heuristic, kwargs in HEURISTICS.items():
        got = winning_set(sym, **kwargs).winning
        assert got == plain, f"{heuristic} on {name}:\n{spec.text}"


@pytest.mark.parametrize(("name", "spec"), SPECS, ids=[n for n, _ in SPECS])
def test_the_verdict_only_route_gives_the_plain_winning_set(name: str, spec: Spec) -> None:
    sym = build(spec)
    plain = winning_set(sym, **PLAIN).winning
    for heuristic, kwargs in {"plain": PLAIN, **HEURISTICS}.items():
        got = winning_set(sym, **kwargs, layers=Layers.NONE)
        assert got.winning == plain, f"verdict only, {heuristic} on {name}:\n{spec.text}"
        assert not any(got.layers)
        attractor = winning_set(sym, **kwargs, layers=Layers.ATTRACTOR)
        assert attractor.winning == plain, f"attractor layers, {heuristic} on {name}"


@pytest.mark.parametrize("semantics", tuple(Semantics))
@pytest.mark.parametrize(("name", "spec"), SPECS, ids=[n for n, _ in SPECS])
def test_a_strategy_read_from_the_attractor_layers_passes_verification(name, spec, semantics):
    """The runtime's controllers step these layers: the automaton extraction reads off them
    (the same first-layer rule) must satisfy the spec, as SLUGS's layers' automaton does."""
    options = SynthOptions(semantics=semantics, graph=False)
    slugs = BuiltinBackend().solve(spec, options)
    ours = BuiltinBackend().solve(spec, dataclasses.replace(options, strategy_layers="attractor"))
    assert ours.verdict is slugs.verdict, f"{name}:\n{spec.text}"
    if ours.strategy is not None:
        report = verify(spec, ours.strategy, semantics)
        assert report.ok, (name, report)


def countdown(n: int) -> Spec:
    """The system counts d up to n, while the environment's timer t counts down to 0, the
    state its assumption asks for: a play may keep t above 0 for up to n steps, so each νX
    needs ~n steps from TRUE, and the strategy route computes one at each of ~n Y-steps."""
    lines = ["[INPUT]", f"t:0...{n}", "[OUTPUT]", f"d:0...{n}", "[ENV_TRANS]"]
    lines += [f"t = {k} -> t' = {k - 1}" for k in range(1, n + 1)]
    lines += ["[ENV_LIVENESS]", "t = 0", "[SYS_TRANS]"]
    lines += [f"d = {k} -> d' = {k} \\/ d' = {k + 1}" for k in range(n)]
    lines += [f"d = {n} -> d' = 0", "[SYS_LIVENESS]", f"d = {n}"]
    return parse_slugsin(compile_structured("\n".join(lines) + "\n", "<countdown>"))


def test_the_verdict_only_route_saves_the_x_loops_at_each_y_step(monkeypatch) -> None:
    calls = []
    real = fixpoint.cpre
    monkeypatch.setattr(fixpoint, "cpre", lambda s, t: calls.append(1) or real(s, t))
    sym = build(countdown(15))
    counts, found = {}, {}
    for layers in Layers:
        calls[:] = []
        found[layers] = winning_set(sym, layers=layers).winning
        counts[layers] = len(calls)
    assert found[Layers.NONE] == found[Layers.ATTRACTOR] == found[Layers.SLUGS]
    # measured: 137 CPre steps against 17 (n Y-steps of one CPre, one νX at the end); the
    # attractor route's layers cost no step more than its verdict
    assert counts[Layers.NONE] * 4 < counts[Layers.SLUGS], counts
    assert counts[Layers.ATTRACTOR] == counts[Layers.NONE], counts


@pytest.mark.parametrize("semantics", tuple(Semantics))
@pytest.mark.parametrize(("name", "spec"), SPECS[:40], ids=[n for n, _ in SPECS[:40]])
def test_a_verdict_only_solve_keeps_the_verdict_and_gives_no_strategy(name, spec, semantics):
    full = BuiltinBackend().solve(spec, SynthOptions(semantics=semantics, explicit=False))
    options = SynthOptions(semantics=semantics, explicit=False, verdict_only=True)
    quick = BuiltinBackend().solve(spec, options)
    assert quick.verdict is full.verdict, f"{name}:\n{spec.text}"
    assert quick.strategy is None and quick.symbolic is None
    # asked for an explicit strategy as well, the solve ignores verdict_only
    both = BuiltinBackend().solve(spec, dataclasses.replace(options, explicit=True))
    assert both.verdict is full.verdict
    assert (both.strategy is None) == (full.verdict.value != "realizable")


@pytest.mark.parametrize(("name", "spec"), SPECS, ids=[n for n, _ in SPECS])
def test_the_static_order_gives_the_same_winning_set(name: str, spec: Spec) -> None:
    plain = build(spec, order=None)
    ordered = build(spec, order=static_order(spec))
    got = winning_set(ordered).winning
    assert plain.mgr.copy(got, ordered.mgr) == got  # same manager round trip is a no-op
    assert ordered.mgr.copy(got, plain.mgr) == winning_set(plain, **PLAIN).winning, spec.text


@pytest.mark.parametrize("semantics", tuple(Semantics))
@pytest.mark.parametrize(("name", "spec"), SPECS, ids=[n for n, _ in SPECS])
def test_stopping_when_lost_keeps_the_verdict(name: str, spec: Spec, semantics) -> None:
    sym = build(spec)
    robotics = semantics is Semantics.ROBOTICS
    full = winning_set(sym)
    early = winning_set(sym, lost=lambda z: not realizable(sym, z, robotics))
    verdict = realizable(sym, full.winning, robotics)
    assert realizable(sym, early.winning, robotics) == verdict, f"{name}:\n{spec.text}"
    # an early stop happens only on a lost game, and a complete run is the full one
    assert early.complete or not verdict
    if early.complete:
        assert early.winning == full.winning


@pytest.mark.parametrize("semantics", tuple(Semantics))
@pytest.mark.parametrize(("name", "spec"), SPECS[:40], ids=[n for n, _ in SPECS[:40]])
def test_strategies_are_byte_identical_with_every_heuristic_off(name, spec, semantics) -> None:
    on = BuiltinBackend().solve(spec, SynthOptions(semantics=semantics, graph=False))
    off = BuiltinBackend().solve(spec, dataclasses.replace(ALL_OFF, semantics=semantics))
    assert on.verdict is off.verdict, f"{name}:\n{spec.text}"
    if on.strategy is not None:
        assert off.strategy is not None
        assert automaton_to_json(on.strategy) == automaton_to_json(off.strategy), name


def test_early_detection_spends_one_cpre_per_round_on_a_safety_game(monkeypatch) -> None:
    # A counter the system must keep below 3 while the environment may bump it: no liveness,
    # so each X and Y loop ends after one CPre instead of confirming with a second.
    spec = parse_slugsin(
        "[INPUT]\na\n[OUTPUT]\nx\ny\n[SYS_TRANS]\n| ! a' x'\n| ! & x y y'\n! & y x'\n"
    )
    sym = build(spec)
    calls = []
    real = fixpoint.cpre
    monkeypatch.setattr(fixpoint, "cpre", lambda s, t: calls.append(1) or real(s, t))
    plain = winning_set(sym, **PLAIN)
    plain_calls, calls[:] = len(calls), []
    fast = winning_set(sym)
    assert fast.winning == plain.winning
    assert len(calls) == fast.outer_iterations < plain_calls


def test_entangled_integers_are_interleaved_below_the_flags_high_bits_first() -> None:
    # a and b are compared bit by bit (each bit's test mixes both); `flag` only gates them
    spec = parse_slugsin(
        "[INPUT]\na@0.0.3\na@1\nb@0.0.3\nb@1\nflag\n[OUTPUT]\nx\n"
        "[ENV_TRANS]\n| flag' & ^ a@0.0.3' b@0.0.3' ^ a@1' b@1'\n"
        "[SYS_TRANS]\n| & | a@0.0.3 b@0.0.3 | a@1 b@1 x'\n"
    )
    assert entanglement(c.formula for c in spec.sys_trans)[frozenset(("a", "b"))] > 0
    assert static_order(spec) == [
        "flag", "flag'", "x", "x'",
        "a@1", "a@1'", "b@1", "b@1'", "a@0.0.3", "a@0.0.3'", "b@0.0.3", "b@0.0.3'",
    ]  # fmt: skip


def test_entanglement_counts_each_shared_sub_formula_once_and_skips_wide_ones() -> None:
    # e0 = a & (a | b) mixes a with b once. e0 | (e0 & c) mixes {a, b} with {a, b, c}:
    # a with b and c, b with a and c. e0 is one node (a memory buffer's entry) used twice,
    # so its a-b counts once: 1 + 2. The second clause's top mixes a across 5 units: no count.
    spec = parse_slugsin(
        "[INPUT]\na\nb\nc\nd\ne\n[OUTPUT]\nx\n[SYS_TRANS]\n"
        "$ 2 & a | a b | ? 0 & ? 0 c\n"
        "& | a b | a | c | d e\n"
    )
    weight = entanglement(c.formula for c in spec.sys_trans)
    ab, ac, bc = (frozenset(p) for p in ("ab", "ac", "bc"))
    assert weight == {ab: 3, ac: 1, bc: 1}


def test_an_order_is_adopted_only_where_the_relations_stay_small() -> None:
    # p_i' = q_i for i = 1..3: small with each p_i' next to q_i, exponential with the p's
    # (declaration order) above the q's
    spec = parse_slugsin(
        "[INPUT]\np1\np2\np3\nq1\nq2\nq3\n[OUTPUT]\nx\n[ENV_TRANS]\n"
        "& ! ^ p1' q1 & ! ^ p2' q2 ! ^ p3' q3\n"
    )
    declared = [v + p for v in spec.inputs + spec.outputs for p in ("", "'")]
    paired = ["p1", "q1", "p1'", "q1'", "p2", "q2", "p2'", "q2'", "p3", "q3", "p3'", "q3'"]
    paired += ["x", "x'"]

    def levels(sym) -> list[str]:
        return [v for v, _ in sorted(sym.mgr.var_levels.items(), key=lambda t: t[1])]

    sym = build(spec, order=paired)
    assert not adopt_if_smaller(sym, declared)
    assert levels(sym) == paired
    assert sym.mgr.configure()["reordering"]  # left as it was
    sym = build(spec, order=declared)
    assert adopt_if_smaller(sym, paired)
    assert levels(sym) == paired
    assert not sym.mgr.configure()["reordering"]
    # of several orders that fit, the one with the smaller relations (nodes: paired 9,
    # half 12, declared 21), except that one no larger than now is taken at once
    half = paired[:4] + ["p2", "p2'", "p3", "p3'", "q2", "q2'", "q3", "q3'", "x", "x'"]
    for orders, taken in (([declared, paired], paired), ([half, paired], half)):
        sym = build(spec, order=half)
        assert adopt_if_smaller(sym, *orders)
        assert levels(sym) == taken


def test_the_split_order_puts_what_the_liveness_reads_above_the_next_state() -> None:
    # `pos` is read by the guarantee, `prev` (where the system stood) only by the relations
    spec = parse_slugsin(
        "[INPUT]\ne\n[OUTPUT]\npos\nprev\n[SYS_TRANS]\n& ! ^ prev' pos | pos' e'\n"
        "[ENV_LIVENESS]\ne\n[SYS_LIVENESS]\npos\n"
    )
    static = static_order(spec)
    assert split_order(spec, static) == ["e", "pos", "e'", "pos'", "prev'", "prev"]
    assert formula_orders(spec) == [static, split_order(spec, static)]


def test_the_split_order_interleaves_equally_wide_positions_and_keeps_memory_last() -> None:
    # the guarantee reads both positions (2 bits each, never compared: `static_order` keeps
    # them apart) and the flag; `prev` (where the system stood) only the relations read. The
    # read ones go on top, the positions interleaved, and again primed; `prev` after them
    # primed and last unprimed, the shape CUDD's reordering ends in on a belief Digit's spec
    spec = parse_slugsin(
        "[INPUT]\nq@0.0.3\nq@1\n[OUTPUT]\ns\np@0.0.3\np@1\nprev@0.0.3\nprev@1\n"
        "[SYS_TRANS]\n& ! ^ prev@0.0.3' p@0.0.3 ! ^ prev@1' p@1\n"
        "[SYS_LIVENESS]\n| s | p@1 q@1\n"
    )
    static = static_order(spec)
    assert static.index("s") < static.index("p@1")  # apart there, q and s loose
    top = ["q@1", "p@1", "q@0.0.3", "p@0.0.3", "s"]
    memory = ["prev@1", "prev@0.0.3"]
    assert split_order(spec, static) == (
        top + [v + "'" for v in top] + [v + "'" for v in memory] + memory
    )


def test_a_belief_digit_spec_is_solved_in_the_split_order() -> None:
    """Where CUDD's reordering ends in the split shape (a belief Digit's spec), the engine
    starts there and keeps it (order.split_order has the measurements)."""
    scenario = load_scenario(SCENARIOS / "door-belief.yaml")
    spec = compile_agent(scenario, "digit").spec()
    result = BuiltinBackend().solve(spec, SynthOptions(explicit=False, strategy_layers="attractor"))
    assert isinstance(result.symbolic, SymbolicStrategy)
    mgr = result.symbolic.spec.mgr
    assert list(current_order(mgr)) == split_order(spec, static_order(spec))
    assert not mgr.configure()["reordering"]


@pytest.mark.parametrize("semantics", tuple(Semantics))
@pytest.mark.parametrize(("name", "spec"), SPECS[:40], ids=[n for n, _ in SPECS[:40]])
def test_a_start_order_changes_neither_verdict_nor_strategy(name, spec, semantics) -> None:
    # the order an earlier solve settled on, here the declaration order upside down (with a
    # name the spec lacks, as a spec for another objective would leave), is taken as it is
    hint = ("gone", *reversed(following((), spec)))
    on = BuiltinBackend().solve(spec, SynthOptions(semantics=semantics, graph=False))
    given = SynthOptions(semantics=semantics, graph=False, start_order=hint)
    hinted = BuiltinBackend().solve(spec, given)
    assert hinted.verdict is on.verdict, f"{name}:\n{spec.text}"
    if on.strategy is not None:
        assert hinted.strategy is not None
        assert automaton_to_json(hinted.strategy) == automaton_to_json(on.strategy), name
    if hinted.symbolic is not None and spec.inputs + spec.outputs:
        mgr = hinted.symbolic.spec.mgr
        assert current_order(mgr) == hint[1:]
        assert not mgr.configure()["reordering"]


def test_a_start_order_keeps_its_names_on_top_and_adds_the_spec_s_others() -> None:
    spec = parse_slugsin("[INPUT]\na\n[OUTPUT]\nx\ny\n")
    assert following(("y'", "gone", "a", "y"), spec) == ["y'", "a", "y", "a'", "x", "x'"]


def test_a_learned_order_keeps_the_place_of_variables_its_spec_lacked() -> None:
    before = ("s", "a", "b", "t", "c")
    # a spec without s and t settled on c above a above b: s stays on top, t below b
    assert merged(("c", "a", "b"), before) == ("s", "c", "a", "b", "t")
    assert merged(("c",), ()) == ("c",)


def test_the_layers_a_solve_can_be_asked_for_are_the_engines_by_name():
    # the CLI's --layers choices and SynthOptions.strategy_layers come from STRATEGY_LAYERS
    assert set(STRATEGY_LAYERS) == {m.value for m in Layers} - {Layers.NONE.value}
