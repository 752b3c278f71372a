"""The environment's counterstrategy on unrealizable specs, checked explicitly.

`counterstrategy_problems` is the judge, and uses no fixpoint and no BDD: it evaluates the
spec's formulas on the automaton's states and transitions one valuation at a time, and asks

1. moves: at a node with successors, they all share one next input, which ENV_TRANS allows,
   every edge satisfies SYS_TRANS, and the successors are *every* legal system answer to that
   input (the system cannot escape the graph); a node without successors names, in
   "dead_ends", a legal input that the system cannot answer at all;
2. start: the initial nodes are initial states (standard semantics: one ENV_INIT input, with
   every SYS_INIT state for it; robotics: ENV_INIT ∧ SYS_INIT states);
3. cycles: every infinite play ends up cycling inside one strongly connected component (SCC)
   of the reachable graph, on a set of edges that is itself strongly connected. For the
   environment to win that play, every assumption must hold on it and some guarantee must
   not. So, per SCC with an edge inside it: (a) for each assumption A, the SCC's edges
   *without* A contain no cycle (then every strongly connected set of edges in it, hence
   every play staying there, meets A); (b) the memory j (node rank) is the same at every node
   of the SCC and J_j holds on none of its edges (the counterstrategy's own certificate for
   "some guarantee is missed": a guarantee missed on all cycles of the SCC at once, which the
   construction promises and which is stronger than "each cycle misses one").
"""

from __future__ import annotations

import itertools
import random
from collections.abc import Callable

import pytest

from support.corpus import CORPUS, require_corpus
from support.explicit_gr1 import _scc, build_game, reachable_nodes, win_fixpoint
from support.randspec import random_spec
from support.registry import EXAMPLES, slugsin_of
from teamsynth.errors import SynthesisTimeout
from teamsynth.slugs.automaton import Automaton, automaton_from_json, automaton_to_json
from teamsynth.slugs.formula import Formula, evaluate, fold
from teamsynth.slugs.slugsin import Spec, parse_slugsin
from teamsynth.synth.counterstrategy import counterstrategy, environment_winning_set
from teamsynth.synth.fixpoint import realizable, winning_set
from teamsynth.synth.result import Semantics, Verdict
from teamsynth.synth.symbolic import build

State = tuple[int, ...]


# --------------------------------------------------------------------------- the checker


def compile_formula(f: Formula) -> Callable[[dict[str, bool]], bool]:
    """`f` as straight-line Python (one line per shared node): `evaluate`, but fast enough
    to run on every transition of a few-hundred-node automaton."""
    lines: list[str] = []

    def leaf(g: Formula) -> str:
        return f"v[{g.name!r}]" if g.op == "var" else str(g.op == "1")

    def node(op: str, args: list[str]) -> str:
        name = f"t{len(lines)}"
        expr = f"not {args[0]}" if op == "!" else f" {_PY[op]} ".join(args)
        lines.append(f"    {name} = {expr}")
        return name

    result = fold(f, leaf, node)
    scope: dict = {}
    exec("def f(v):\n" + "\n".join([*lines, f"    return bool({result})"]), scope)
    return scope["f"]


_PY = {"&": "and", "|": "or", "^": "!="}


class Game:
    """The spec's sections evaluated on single states and transitions (no BDD, no set)."""

    def __init__(self, spec: Spec):
        self.inputs, self.outputs = spec.inputs, spec.outputs
        self.variables = spec.inputs + spec.outputs
        self.sections = {
            name: [compile_formula(c.formula) for c in spec.section(name)]
            for name in ("ENV_INIT", "SYS_INIT", "ENV_TRANS", "SYS_TRANS")
        }
        self.env_liveness = [compile_formula(c.formula) for c in spec.env_liveness] or [_true]
        self.sys_liveness = [compile_formula(c.formula) for c in spec.sys_liveness] or [_true]

    def _holds(self, section: str, s: State, s_next: State = ()) -> bool:
        valuation = self._valuation(s, s_next)
        return all(f(valuation) for f in self.sections[section])

    def _valuation(self, s: State, s_next: State) -> dict[str, bool]:
        valuation = dict(zip(self.variables, map(bool, s), strict=True))
        names = [v + "'" for v in self.variables][: len(s_next)]
        valuation.update(zip(names, map(bool, s_next), strict=True))
        return valuation

    def init(self, s: State) -> bool:
        return self._holds("ENV_INIT", s) and self._holds("SYS_INIT", s)

    def env_move(self, s: State, inputs: State) -> bool:
        return self._holds("ENV_TRANS", s, inputs)

    def answers(self, s: State, inputs: State) -> list[State]:
        """Every output valuation SYS_TRANS allows after `inputs`, in increasing order."""
        outs = itertools.product((0, 1), repeat=len(self.outputs))
        return [o for o in outs if self._holds("SYS_TRANS", s, inputs + o)]

    def live(self, f: Callable[[dict[str, bool]], bool], s: State, s_next: State) -> bool:
        return f(self._valuation(s, s_next))


def _true(valuation: dict[str, bool]) -> bool:
    return True


def counterstrategy_problems(spec: Spec, a: Automaton, robotics: bool) -> list[str]:
    """Everything wrong with `a` as a winning strategy of the environment (module docstring)."""
    game = Game(spec)
    if a.variables != game.variables:
        return [f"variables {a.variables} != {game.variables}"]
    memory = a.meta.get("memory", [])
    problems = [] if len(memory) == len(a.nodes) else ["meta 'memory' has not one entry per node"]
    problems += [
        f"node {v}: rank {n.rank} but memory {memory[v]}"
        for v, n in enumerate(a.nodes)
        if v < len(memory) and memory[v][0] != n.rank
    ]
    for v in range(len(a.nodes)):
        problems += _move_problems(game, a, v)
    problems += _start_problems(game, a, robotics)
    problems += _cycle_problems(game, a)
    return problems


def _move_problems(game: Game, a: Automaton, v: int) -> list[str]:
    s, succ = a.nodes[v].state, a.nodes[v].trans
    k = len(game.inputs)
    if not succ:
        picked = a.meta.get("dead_ends", {}).get(str(v))
        if picked is None:
            return [f"node {v} has no successors and no dead-end input"]
        inputs = tuple(picked)
        answers = game.answers(s, inputs)
        ok = game.env_move(s, inputs) and not answers
        return [] if ok else [f"node {v}: input {picked} is illegal or has answers {answers}"]
    chosen = {a.nodes[w].state[:k] for w in succ}
    if len(chosen) != 1:
        return [f"node {v}: successors disagree on the next input: {sorted(chosen)}"]
    (inputs,) = chosen
    problems = [] if game.env_move(s, inputs) else [f"node {v}: input {inputs} breaks ENV_TRANS"]
    got = [a.nodes[w].state[k:] for w in succ]
    legal = game.answers(s, inputs)
    if got != legal:
        problems.append(f"node {v}: successor outputs {got} != legal answers {legal}")
    return problems


def _start_problems(game: Game, a: Automaton, robotics: bool) -> list[str]:
    init = [n.state for n in a.nodes[: a.initial]]
    problems = [
        f"initial node {v} violates the init sections"
        for v, s in enumerate(init)
        if not game.init(s)
    ]
    if robotics or not init:
        return problems
    k = len(game.inputs)
    chosen = {s[:k] for s in init}
    if len(chosen) != 1:
        return [*problems, f"initial nodes use several inputs {sorted(chosen)}"]
    (inputs,) = chosen
    outs = itertools.product((0, 1), repeat=len(game.outputs))
    expected = [inputs + o for o in outs if game.init(inputs + o)]
    if init != expected:
        problems.append(f"initial states {init} != SYS_INIT states for input {inputs}: {expected}")
    return problems


def _cycle_problems(game: Game, a: Automaton) -> list[str]:
    reach = reachable_nodes(a)
    edges = [(v, w) for v in sorted(reach) for w in a.nodes[v].trans]
    comp = _scc(len(a.nodes), edges)
    problems = []
    for c in sorted({comp[v] for v, w in edges if comp[v] == comp[w]}):
        inside = [(v, w) for v, w in edges if comp[v] == c == comp[w]]
        nodes = sorted({v for v, _ in inside})
        ranks = {a.nodes[v].rank for v in nodes}
        if len(ranks) != 1:
            problems.append(f"SCC {nodes}: memory j not constant: {sorted(ranks)}")
            continue
        (j,) = ranks

        def holds(f: Callable[[dict[str, bool]], bool], v: int, w: int) -> bool:
            return game.live(f, a.nodes[v].state, a.nodes[w].state)

        if any(holds(game.sys_liveness[j], v, w) for v, w in inside):
            problems.append(f"SCC {nodes}: guarantee {j}, which it blocks, holds on an edge")
        for k, assumption in enumerate(game.env_liveness):
            rest = [(v, w) for v, w in inside if not holds(assumption, v, w)]
            sub = _scc(len(a.nodes), rest)
            if any(sub[v] == sub[w] for v, w in rest):
                problems.append(f"SCC {nodes}: a cycle without assumption {k}")
    return problems


# --------------------------------------------------------------------------- helpers


def _solve(text: str, robotics: bool, source: str = "<test>") -> tuple[Spec, Automaton, bool]:
    spec = parse_slugsin(text, source)
    sym = build(spec)
    ok = realizable(sym, winning_set(sym).winning, robotics)
    return spec, counterstrategy(sym, robotics), ok


def _assert_wins(spec: Spec, a: Automaton, robotics: bool) -> None:
    problems = counterstrategy_problems(spec, a, robotics)
    assert not problems, "\n".join(problems) + "\n" + automaton_to_json(a)


# --------------------------------------------------------------------------- hand-built games


def test_environment_wins_at_once_when_the_system_reaches_a_dead_end():
    # x holds initially, and SYS_TRANS allows no move out of a state with x.
    spec, a, ok = _solve(slugsin_of(sys_init="x", sys_trans="! x"), robotics=False)
    assert not ok
    _assert_wins(spec, a, robotics=False)
    assert a.initial == 1
    assert [(n.state, n.trans) for n in a.nodes] == [((0, 1), ())]
    assert a.meta["dead_ends"] == {"0": [0]}  # the least input the system cannot answer
    assert a.meta["initial_input"] == [0]


def test_environment_keeps_blocking_the_guarantee_while_satisfying_its_assumption():
    # The environment must set a infinitely often; while a' holds the system may not set x',
    # and the goal is x'. Setting a' forever satisfies the assumption and blocks the goal.
    text = slugsin_of(env_liveness="a'", sys_trans="| ! a' ! x'", sys_liveness="x'")
    spec, a, ok = _solve(text, robotics=False)
    assert not ok
    _assert_wins(spec, a, robotics=False)
    assert a.initial == 2  # input a=0 (the least), with both SYS_INIT answers x=0 and x=1
    assert [n.state for n in a.nodes] == [(0, 0), (0, 1), (1, 0)]
    assert [n.trans for n in a.nodes] == [(2,), (2,), (2,)]
    assert a.meta["memory"] == [[0, 0]] * 3


def test_environment_alternates_its_assumptions_to_stay_fair():
    # Both a' and !a' must hold infinitely often; the system may set x' only when a' changes,
    # and must reach x' infinitely often.
    text = slugsin_of(env_liveness="a'\n! a'", sys_trans="| ! x' ^ a a'", sys_liveness="x'")
    spec, a, ok = _solve(text, robotics=False)
    # the environment cannot keep a constant forever, so the system wins: realizable
    assert ok and a.initial == 0 and a.nodes == ()
    text = slugsin_of(env_liveness="a'\n! a'", sys_trans="! x'", sys_liveness="x'")
    spec, a, ok = _solve(text, robotics=False)
    assert not ok
    _assert_wins(spec, a, robotics=False)
    memories = {tuple(m) for m in a.meta["memory"]}
    assert {(0, 0), (0, 1)} <= memories  # i follows the assumption the environment heads for


def test_standard_semantics_prefers_an_initial_input_the_system_can_answer():
    # a=0: SYS_INIT (a & x) has no state at all; a=1: the state (1, 1) is a dead end.
    spec, a, ok = _solve(slugsin_of(sys_init="& a x", sys_trans="! x"), robotics=False)
    assert not ok
    _assert_wins(spec, a, robotics=False)
    assert a.meta["initial_input"] == [1] and [n.state for n in a.nodes] == [(1, 1)]


def test_an_initial_input_without_any_system_state_leaves_no_nodes():
    spec, a, ok = _solve(slugsin_of(sys_init="a"), robotics=False)
    assert not ok
    assert a.initial == 0 and a.meta["initial_input"] == [0] and a.meta["initial_dead_end"]


def test_a_realizable_spec_has_an_empty_counterstrategy():
    spec, a, ok = _solve(slugsin_of(sys_init="x", sys_trans="x'", sys_liveness="x"), robotics=False)
    assert ok and a.initial == 0 and a.nodes == ()


def test_counterstrategy_json_is_deterministic_and_round_trips():
    text = slugsin_of(env_liveness="a'\n! a'", sys_trans="! x'", sys_liveness="x'")
    first = automaton_to_json(_solve(text, False)[1])
    assert first == automaton_to_json(_solve(text, False)[1])
    back = automaton_from_json(first)
    assert automaton_to_json(back) == first
    assert back.meta["kind"] == "counterstrategy"


def test_timeout_check_stops_the_fixpoint():
    def expired() -> None:
        raise SynthesisTimeout("out of time")

    sym = build(parse_slugsin(slugsin_of(sys_init="x", sys_trans="! x")))
    with pytest.raises(SynthesisTimeout):
        counterstrategy(sym, False, expired)


@pytest.mark.parametrize("example", EXAMPLES, ids=lambda e: e.name)
@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
def test_registry_examples(example, semantics):
    robotics = semantics is Semantics.ROBOTICS
    spec = example.spec()
    sym = build(spec)
    it = environment_winning_set(sym)
    assert it.losing == ~winning_set(sym).winning, "¬W by the dual fixpoint"
    a = counterstrategy(sym, robotics)
    unrealizable = example.expected(semantics) is Verdict.UNREALIZABLE
    assert unrealizable == (a.initial > 0 or bool(a.meta.get("initial_dead_end"))), example.why
    _assert_wins(spec, a, robotics)


# --------------------------------------------------------------------------- corpus

CORPUS_CASES = [
    ("unrealizable1.slugsin", False),
    ("unrealizable_waiter.txt", False),
    ("unrealizable_waiter2.txt", False),
    ("baby_network.slugsin", False),
    ("example_outermost_fixed_point_unrealizability.slugsin", False),
    ("optimisticRecoveryTest.slugsin", True),
    ("semantics_diference.slugsin", True),
]


@pytest.mark.parametrize(("name", "robotics"), CORPUS_CASES, ids=[n for n, _ in CORPUS_CASES])
def test_slugs_unrealizable_examples_have_winning_counterstrategies(name, robotics):
    require_corpus()
    path = CORPUS / "slugs-examples" / name
    spec = parse_slugsin(path.read_text(), str(path))
    sym = build(spec)
    winning = winning_set(sym).winning
    assert not realizable(sym, winning, robotics)
    assert environment_winning_set(sym).losing == ~winning, "¬W by the dual fixpoint"
    a = counterstrategy(sym, robotics)
    assert a.initial >= 1
    _assert_wins(spec, a, robotics)


# --------------------------------------------------------------------------- random specs


def test_random_specs_have_a_counterstrategy_exactly_when_unrealizable():
    rng = random.Random(20240611)
    seen = {True: 0, False: 0}
    for k in range(150):
        text = random_spec(rng)
        spec = parse_slugsin(text, f"<random {k}>")
        sym = build(spec)
        winning = winning_set(sym).winning
        assert environment_winning_set(sym).losing == ~winning, text
        game = build_game(spec)
        explicit_win = win_fixpoint(game)  # the explicit oracle: nodes must lie outside W
        for robotics in (False, True):
            ok = realizable(sym, winning, robotics)
            a = counterstrategy(sym, robotics)
            has_start = a.initial > 0 or bool(a.meta.get("initial_dead_end"))
            assert has_start == (not ok), text
            seen[ok] += 1
            problems = counterstrategy_problems(spec, a, robotics)
            assert not problems, text + "\n" + "\n".join(problems)
            assert not any(explicit_win >> game.state_of(n.state) & 1 for n in a.nodes), text
    assert seen[True] and seen[False]


def test_compiled_formulas_agree_with_evaluate():
    rng = random.Random(7)
    for _ in range(40):
        spec = parse_slugsin(random_spec(rng))
        names = [*spec.variables, *(v + "'" for v in spec.variables)]
        clauses = [
            c for name in ("SYS_TRANS", "ENV_TRANS", "SYS_LIVENESS") for c in spec.section(name)
        ]
        for c in clauses:
            f = compile_formula(c.formula)
            for bits in itertools.product((False, True), repeat=len(names)):
                valuation = dict(zip(names, bits, strict=True))
                assert f(valuation) == evaluate(c.formula, valuation), c.text


def test_checker_rejects_an_environment_that_escapes_or_cheats():
    import dataclasses

    from teamsynth.slugs.automaton import AutomatonNode

    # the honest counterstrategy: a' forever, so x' (the goal) is never allowed
    text = slugsin_of(env_liveness="a'", sys_trans="| ! a' ! x'", sys_liveness="x'")
    spec, a, _ = _solve(text, robotics=False)
    assert not counterstrategy_problems(spec, a, False)
    # a lazy environment that never sets a: the play breaks its own assumption
    lazy = Automaton(a.variables, (AutomatonNode(0, (0, 0), (0,)),), 1, meta={"memory": [[0, 0]]})
    assert any("without assumption 0" in p for p in counterstrategy_problems(spec, lazy, False))
    # a system answer left out of the graph: the system could escape
    nodes = list(a.nodes)
    nodes[0] = dataclasses.replace(nodes[0], trans=())
    cut = dataclasses.replace(a, nodes=tuple(nodes))
    assert any("dead-end" in p for p in counterstrategy_problems(spec, cut, False))
    # an environment that lets the system reach its goal on a cycle
    text = slugsin_of(env_liveness="a'", sys_liveness="x'")
    spec = parse_slugsin(text)
    loop = Automaton(
        a.variables,
        (AutomatonNode(0, (1, 0), (0, 1)), AutomatonNode(0, (1, 1), (0, 1))),
        1,
        meta={"memory": [[0, 0], [0, 0]]},
    )
    assert any("guarantee 0" in p for p in counterstrategy_problems(spec, loop, False))
