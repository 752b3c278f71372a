"""The strategy verifier: tiny games with obvious answers, SLUGS's JSON, real strategies."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from textwrap import dedent

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from support.corpus import CORPUS, corpus_cases, corpus_rows, require_corpus
from teamsynth.slugs.automaton import Automaton, AutomatonNode, automaton_from_json
from teamsynth.slugs.formula import evaluate
from teamsynth.slugs.slugsin import Spec, parse_slugsin, read_slugsin
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.result import Semantics, SynthOptions, Verdict
from teamsynth.synth.verify import (
    MAX_PER_PART,
    Problem,
    VerificationReport,
    _cite,
    _tarjan,
    verify,
)

STANDARD, ROBOTICS = Semantics.STANDARD, Semantics.ROBOTICS


def spec_of(text: str) -> Spec:
    return parse_slugsin(dedent(text).lstrip("\n"), "test.slugsin")


def automaton(variables: str, nodes: list[tuple[int, str, tuple[int, ...]]], initial=None):
    """nodes: (rank, state as a bit string like "01", successors)."""
    return Automaton(
        variables=tuple(variables.split()),
        nodes=tuple(AutomatonNode(r, tuple(int(b) for b in s), t) for r, s, t in nodes),
        initial=initial,
    )


def messages(report: VerificationReport) -> str:
    return "\n".join(f"[{p.part}] {p}" for p in report.problems)


def only(report: VerificationReport, part: str) -> Problem:
    """The problem of `part` the report must contain (fails showing every problem if not)."""
    found = [p for p in report.problems if p.part == part]
    assert found, f"no {part} problem; problems:\n{messages(report)}"
    return found[0]


# The environment sets `a`, infinitely often; the system copies it into `b` in the same step
# (a Mealy controller) and starts with `b` false, so `b` holds infinitely often too.
COPY = """
    [INPUT]
    a

    [OUTPUT]
    b

    [ENV_INIT]

    [SYS_INIT]
    ! b

    [ENV_TRANS]

    [SYS_TRANS]
    | ! a' b'
    | a' ! b'

    [ENV_LIVENESS]
    a

    [SYS_LIVENESS]
    b
"""

#: initial (a=0,b=0) and (a=1,b=0); then b follows a: successors (0,0) = node 0, (1,1) = node 2
COPY_NODES = [(0, "00", (0, 2)), (0, "10", (0, 2)), (0, "11", (0, 2))]


def copy_strategy(**changes) -> Automaton:
    nodes = list(COPY_NODES)
    for i, trans in changes.get("trans", {}).items():
        nodes[i] = (nodes[i][0], nodes[i][1], trans)
    return automaton("a b", nodes, initial=changes.get("initial", 2))


def test_a_correct_strategy_passes_with_its_counts():
    report = verify(spec_of(COPY), copy_strategy(), STANDARD)
    assert report.ok, messages(report)
    assert (report.nodes, report.transitions, report.reachable, report.initial) == (3, 6, 3, 2)
    assert not report.initial_inferred
    assert report.summary().startswith("winning strategy: 3 nodes")


def test_a_transition_breaking_sys_trans_names_node_successor_and_clause():
    # from node 2, input a'=1 answered with b'=0 (node 1's state)
    report = verify(spec_of(COPY), copy_strategy(trans={2: (0, 1)}), STANDARD)
    problem = only(report, "SYS_TRANS")
    assert problem.node == 2
    assert str(problem) == "node 2: transition to node 1 violates SYS_TRANS (line 15: `| ! a' b'`)"


def test_a_transition_taking_an_input_env_trans_forbids_is_reported():
    spec = spec_of(COPY.replace("[ENV_TRANS]\n", "[ENV_TRANS]\n    ! & a a'\n"))
    report = verify(spec, copy_strategy(), STANDARD)
    # nodes 1 and 2 (a=1) may both move to node 2 (a'=1)
    assert [p.node for p in report.problems if p.part == "ENV_TRANS"] == [1, 2]
    problem = only(report, "ENV_TRANS")
    assert "transition to node 2 violates ENV_TRANS (line 13: `! & a a'`)" in str(problem)
    assert {p.part for p in report.problems} == {"ENV_TRANS"}


def test_a_missing_successor_for_an_allowed_input_is_reported_with_the_input():
    report = verify(spec_of(COPY), copy_strategy(trans={1: (0,)}), STANDARD)
    problem = only(report, "ENV_TRANS coverage")
    assert problem.node == 1
    assert "no successor for the next input a=1" in str(problem)
    assert str(problem).startswith("node 1: ")


def test_a_missing_successor_at_an_unreachable_node_is_ignored():
    nodes = [*COPY_NODES, (0, "11", (0,))]  # node 3: nothing leads there
    report = verify(spec_of(COPY), automaton("a b", nodes, initial=2), STANDARD)
    assert report.ok, messages(report)
    assert (report.nodes, report.reachable) == (4, 3)


def test_a_bad_transition_at_an_unreachable_node_is_still_reported():
    nodes = [*COPY_NODES, (0, "11", (0, 1))]  # node 3 → node 1 sets b'=0 on a'=1
    report = verify(spec_of(COPY), automaton("a b", nodes, initial=2), STANDARD)
    assert only(report, "SYS_TRANS").node == 3


def test_a_missing_initial_node_under_standard_semantics():
    # only node 0 (a=0) is initial: the environment may start with a=1
    report = verify(spec_of(COPY), copy_strategy(initial=1), STANDARD)
    problem = only(report, "initial coverage")
    assert problem.node is None
    assert "no initial node for an input allowed by ENV_INIT: a=1" in str(problem)


FREE_START = COPY.replace("! b\n", "")  # SYS_INIT empty: the system may start with either b


def test_a_missing_initial_state_under_robotics_semantics_only():
    strategy = copy_strategy()  # initial states (0,0) and (1,0): b=0 only
    assert verify(spec_of(FREE_START), strategy, STANDARD).ok
    report = verify(spec_of(FREE_START), strategy, ROBOTICS)
    problem = only(report, "initial coverage")
    assert "robotics semantics" in str(problem)
    assert "b=1" in str(problem)  # (0,1) or (1,1) is not an initial node


def test_robotics_semantics_accepts_every_initial_state_as_a_node():
    nodes = [(0, "00", (0, 3)), (0, "01", (0, 3)), (0, "10", (0, 3)), (0, "11", (0, 3))]
    report = verify(spec_of(FREE_START), automaton("a b", nodes, initial=4), ROBOTICS)
    assert report.ok, messages(report)


def test_an_initial_node_violating_sys_init_names_node_and_section():
    nodes = [(0, "00", (0, 1)), (0, "11", (0, 1))]  # node 1 starts with b=1
    report = verify(spec_of(COPY), automaton("a b", nodes, initial=2), STANDARD)
    problem = only(report, "SYS_INIT")
    assert str(problem) == "node 1: initial node violates SYS_INIT (line 10: `! b`)"
    only(report, "initial coverage")  # and a=1 has no *valid* initial node


# The environment sets `a` infinitely often; the system must set `g` infinitely often.
GOAL = """
    [INPUT]
    a

    [OUTPUT]
    g

    [ENV_LIVENESS]
    a

    [SYS_LIVENESS]
    g
"""


def test_a_cycle_starving_a_guarantee_while_meeting_the_assumptions_is_caught():
    # the environment alternates a freely; the system never sets g
    nodes = [(0, "00", (0, 1)), (0, "10", (0, 1))]
    report = verify(spec_of(GOAL), automaton("a g", nodes, initial=2), STANDARD)
    problem = only(report, "SYS_LIVENESS 0")
    assert problem.node in (0, 1)
    assert str(problem).endswith(
        "meets every ENV_LIVENESS assumption but never SYS_LIVENESS 0 (line 11: `g`)"
    )


def test_a_starving_cycle_inside_a_larger_component_is_found_by_dropping_goal_edges():
    # 0 → {0,1}, 1 → {0,2}, 2 → {0,2}: every node is in one SCC with the g-edges out of 2,
    # but 0 → 1 → 0 uses the a-edge 1 → 0 and never g.
    nodes = [(0, "00", (0, 1)), (0, "10", (0, 2)), (0, "11", (0, 2))]
    report = verify(spec_of(GOAL), automaton("a g", nodes, initial=2), STANDARD)
    problem = only(report, "SYS_LIVENESS 0")
    assert "reachable cycle 0 → 1 → 0" in str(problem) or "cycle 1 → 0 → 1" in str(problem)


def test_the_goal_met_on_every_loop_passes():
    nodes = [(0, "00", (2, 3)), (0, "10", (2, 3)), (0, "01", (0, 1)), (0, "11", (0, 1))]
    report = verify(spec_of(GOAL), automaton("a g", nodes, initial=2), STANDARD)
    assert report.ok, messages(report)


# The environment can never set `a` (ENV_TRANS), so a loop without `g` starves the
# assumption "a infinitely often" too: the environment has lost, the system wins.
NEVER_A = """
    [INPUT]
    a

    [OUTPUT]
    g

    [ENV_INIT]
    ! a

    [ENV_TRANS]
    ! a'

    [ENV_LIVENESS]
    {assumption}

    [SYS_LIVENESS]
    g
"""


def test_the_same_cycle_is_accepted_when_it_starves_an_assumption_instead():
    loop = automaton("a g", [(0, "00", (0,))], initial=1)  # a=0, g=0 forever
    starves_assumption = verify(spec_of(NEVER_A.format(assumption="a")), loop, STANDARD)
    assert starves_assumption.ok, messages(starves_assumption)
    meets_assumption = verify(spec_of(NEVER_A.format(assumption="! a")), loop, STANDARD)
    problem = only(meets_assumption, "SYS_LIVENESS 0")
    assert str(problem).startswith("node 0: reachable cycle 0 → 0 ")


def test_an_empty_env_liveness_is_one_true_assumption():
    loop = automaton("a g", [(0, "00", (0,))], initial=1)
    spec = spec_of(NEVER_A.replace("{assumption}\n", ""))
    only(verify(spec, loop, STANDARD), "SYS_LIVENESS 0")


# A liveness formula may mention primed variables: it is evaluated on edges (pre, post).
RISE = """
    [OUTPUT]
    g

    [SYS_LIVENESS]
    & ! g g'
"""


def test_primed_liveness_is_evaluated_on_edges():
    toggling = automaton("g", [(0, "0", (1,)), (0, "1", (0,))], initial=1)
    assert verify(spec_of(RISE), toggling, STANDARD).ok
    # g holds in every state from node 1 on, but it never *rises* again
    stuck = automaton("g", [(0, "0", (1,)), (0, "1", (1,))], initial=1)
    problem = only(verify(spec_of(RISE), stuck, STANDARD), "SYS_LIVENESS 0")
    assert str(problem) == (
        "node 1: reachable cycle 1 → 1 meets every ENV_LIVENESS assumption "
        "but never SYS_LIVENESS 0 (line 5: `& ! g g'`)"
    )


def test_a_wrong_variable_list_is_one_clear_problem_and_nothing_else():
    swapped = dataclasses.replace(copy_strategy(), variables=("b", "a"))
    report = verify(spec_of(COPY), swapped, STANDARD)
    assert len(report.problems) == 1
    assert report.problems[0].part == "variables"
    assert "same names in another order: b, a" in str(report.problems[0])
    renamed = dataclasses.replace(copy_strategy(), variables=("a", "c"))
    (problem,) = verify(spec_of(COPY), renamed, STANDARD).problems
    assert "missing b" in problem.message and "not in the spec c" in problem.message


def test_a_successor_that_is_not_a_node_is_a_structure_problem():
    report = verify(spec_of(COPY), copy_strategy(trans={1: (0, 7)}), STANDARD)
    assert [(p.node, p.part) for p in report.problems] == [(1, "structure")]


def test_an_empty_automaton_wins_only_when_the_environment_cannot_start():
    empty = automaton("a b", [], initial=0)
    assert verify(spec_of(COPY.replace("[ENV_INIT]\n", "[ENV_INIT]\n    0\n")), empty, STANDARD).ok
    report = verify(spec_of(COPY), empty, STANDARD)
    assert [p.part for p in report.problems] == ["initial coverage"]


def test_a_node_where_the_environment_has_no_legal_move_needs_no_successor():
    # ENV_TRANS `! b`: after a step with b set, the environment has no legal move, so at
    # node 2 (a=1, b=1) the system has already won
    spec = spec_of(COPY.replace("[ENV_TRANS]\n", "[ENV_TRANS]\n    ! b\n"))
    nodes = [*COPY_NODES[:2], (0, "11", ())]
    report = verify(spec, automaton("a b", nodes, initial=2), STANDARD)
    assert report.ok, messages(report)


# SLUGS's own JSON (its exact layout, no "teamsynth" key) for COPY: the two initial states,
# then (1,1) at rank 0; SLUGS does not record which nodes are initial.
SLUGS_JSON = """{"version": 0,
 "slugs": "0.0.1",

 "variables": ["a", "b"],

 "nodes": {
"0": {
\t"rank": 0,
\t"state": [0, 0],
\t"trans": [0, 2]
},

"1": {
\t"rank": 0,
\t"state": [1, 0],
\t"trans": [0, 2]
},

"2": {
\t"rank": 0,
\t"state": [1, 1],
\t"trans": [0, 2]
}

}}
"""


def test_the_verifier_imports_nothing_of_the_engine():
    # its docstring promises independence: a shared translation would hide a shared bug
    import ast

    import teamsynth.synth.verify as module

    tree = ast.parse(Path(module.__file__).read_text())
    imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)}
    imported |= {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    engine = {"symbolic", "fixpoint", "strategy", "counterstrategy", "builtin", "choice"}
    assert not {m for m in imported if m and m.rsplit(".", 1)[-1] in engine}, imported


def test_coverage_bdds_follow_xor_and_shared_buffer_entries():
    # ENV_TRANS allows a' only as the xor of a and x, written through a memory buffer; the
    # strategy answers only that input, so coverage holds iff the BDD reads the formula right
    spec = spec_of("""
        [INPUT]
        a

        [OUTPUT]
        x

        [ENV_TRANS]
        $ 2 ^ a x ! ^ a' ? 0

        [SYS_TRANS]
        ! x'
        """)
    # states (a, x); from (0,0) and (1,0) the only legal next input is a' = a ^ x = a
    good = automaton("a x", [(0, "00", (0,)), (0, "10", (1,))], initial=2)
    assert verify(spec, good, STANDARD).ok, messages(verify(spec, good, STANDARD))
    wrong = automaton("a x", [(0, "00", (1,)), (0, "10", (0,))], initial=2)
    report = verify(spec, wrong, STANDARD)
    assert only(report, "ENV_TRANS")
    assert only(report, "ENV_TRANS coverage")


def test_slugs_own_json_is_accepted_with_its_initial_nodes_inferred():
    strategy = automaton_from_json(SLUGS_JSON, "copy.json")
    assert strategy.initial is None
    report = verify(spec_of(COPY), strategy, STANDARD)
    assert report.ok, messages(report)
    # node 2 has rank 0 too, but its state breaks SYS_INIT: the prefix stops before it
    assert (report.initial, report.initial_inferred) == (2, True)


def test_an_inferred_initial_prefix_missing_a_state_is_reported_as_such():
    broken = SLUGS_JSON.replace('"state": [1, 0]', '"state": [1, 1]')
    report = verify(spec_of(COPY), automaton_from_json(broken), STANDARD)
    problem = only(report, "initial coverage")
    assert "inferred" in str(problem)


def test_a_long_ring_needs_no_recursion_and_problems_are_capped():
    n = 30_000  # thirty times Python's default recursion limit
    ring = [(0, "0", ((i + 1) % n,)) for i in range(n)]
    ring[0] = (0, "1", (1,))
    spec = spec_of("[OUTPUT]\ng\n\n[SYS_LIVENESS]\ng\n")
    # (how fast the verifier is on big automata is the bench's business, not a unit test's)
    report = verify(spec, automaton("g", ring, initial=1), STANDARD)
    assert report.ok, messages(report)
    assert report.reachable == n
    starved = [(0, "0", t) for _, _, t in ring]
    problem = only(verify(spec, automaton("g", starved, initial=1), STANDARD), "SYS_LIVENESS 0")
    assert "0 → 1 → 2" in str(problem) and "…" in str(problem)
    # every transition but the one into node 0 breaks SYS_TRANS: only the first few are listed
    always = spec_of("[OUTPUT]\ng\n\n[SYS_TRANS]\ng'\n")
    breaking = verify(always, automaton("g", ring, initial=1), STANDARD)
    listed = [p.node for p in breaking.problems if p.part == "SYS_TRANS"]
    assert listed == list(range(MAX_PER_PART))
    assert breaking.omitted == n - 1 - MAX_PER_PART


# ----------------------------------------------------------------------------------------
# Strategies made by the built-in engine, on SLUGS's examples.


#: SLUGS decides these in under QUICK seconds (verdicts.tsv), and so does the engine: the
#: selection is by that record, not by a timeout that would turn a slow engine into a skip
QUICK = 0.05


def quick_realizable_examples() -> list:
    """SLUGS's .slugsin examples it finds realizable quickly, with the semantics it found."""
    rows = [
        r
        for r in corpus_rows()
        if r.file.endswith(".slugsin") and r.verdict == "realizable"
        if r.slugs_check_s is not None and r.slugs_check_s < QUICK
    ]
    return [
        pytest.param(r.path, Semantics(r.semantics), id=f"{r.path.stem}-{r.semantics}")
        for r in sorted(rows, key=lambda r: (r.file, r.semantics))
    ]


EXAMPLES = quick_realizable_examples()


def engine_strategy(path: Path, semantics: Semantics) -> tuple[Spec, Automaton]:
    spec = read_slugsin(path)
    result = BuiltinBackend().solve(spec, SynthOptions(semantics=semantics))
    assert result.verdict is Verdict.REALIZABLE, f"SLUGS finds {path.name} realizable"
    assert result.strategy is not None
    return spec, result.strategy


def test_slugs_quick_examples_are_found():
    require_corpus()
    assert len(EXAMPLES) >= 10, EXAMPLES


@pytest.mark.parametrize("path, semantics", corpus_cases(EXAMPLES, width=2))
def test_the_engines_strategies_for_slugs_examples_verify(path, semantics):
    require_corpus()
    spec, strategy = engine_strategy(path, semantics)
    report = verify(spec, strategy, semantics)
    assert report.ok, f"{path.name}: {report.summary()}\n{messages(report)}"
    assert report.reachable == report.nodes
    # the same automaton as SLUGS would write it, without the count of initial nodes
    as_slugs = verify(spec, dataclasses.replace(strategy, initial=None), semantics)
    assert as_slugs.ok, messages(as_slugs)
    assert (as_slugs.initial, as_slugs.initial_inferred) == (strategy.initial, True)


def _holds(spec: Spec, section: str, pre: dict[str, bool], post: dict[str, bool]) -> bool:
    valuation = pre | {k + "'": v for k, v in post.items()}
    return all(evaluate(c.formula, valuation) for c in spec.section(section))


def firefighting() -> tuple[Spec, Automaton]:
    require_corpus()
    return engine_strategy(CORPUS / "slugs-examples" / "firefighting.slugsin", STANDARD)


def breakable_transition(spec: Spec, strategy: Automaton) -> tuple[int, int, int]:
    """(u, k, w): u's k-th successor may be replaced by node w, which has the same inputs
    (so input coverage still holds) but a state SYS_TRANS forbids after u's."""
    n_in = len(spec.inputs)
    for u, node in enumerate(strategy.nodes):
        pre = strategy.valuation(u)
        for k, v in enumerate(node.trans):
            for w, other in enumerate(strategy.nodes):
                if other.state[:n_in] == strategy.nodes[v].state[:n_in] and not _holds(
                    spec, "SYS_TRANS", pre, strategy.valuation(w)
                ):
                    return u, k, w
    pytest.fail("no transition of the strategy could be broken")


def test_breaking_one_transition_of_a_real_strategy_is_caught():
    spec, strategy = firefighting()
    u, k, w = breakable_transition(spec, strategy)
    node = strategy.nodes[u]
    nodes = list(strategy.nodes)
    nodes[u] = dataclasses.replace(node, trans=node.trans[:k] + (w,) + node.trans[k + 1 :])
    report = verify(spec, dataclasses.replace(strategy, nodes=tuple(nodes)), STANDARD)
    problem = only(report, "SYS_TRANS")
    assert problem.node == u and f"transition to node {w} violates SYS_TRANS (line" in str(problem)
    assert "ENV_TRANS coverage" not in {p.part for p in report.problems}


def test_dropping_one_successor_of_a_real_strategy_is_caught():
    spec, strategy = firefighting()
    u = next(i for i, n in enumerate(strategy.nodes) if len(n.trans) > 1)
    nodes = list(strategy.nodes)
    nodes[u] = dataclasses.replace(nodes[u], trans=nodes[u].trans[1:])
    report = verify(spec, dataclasses.replace(strategy, nodes=tuple(nodes)), STANDARD)
    assert only(report, "ENV_TRANS coverage").node == u


def test_a_standard_strategy_fails_robotics_semantics_where_they_differ():
    require_corpus()
    path = CORPUS / "slugs-examples" / "semantics_diference.slugsin"
    spec, strategy = engine_strategy(path, STANDARD)
    problem = only(verify(spec, strategy, ROBOTICS), "initial coverage")
    assert "bit0=0" in str(problem)


# ----------------------------------------------------------------------------------------
# Against brute force, on random little automata: which transitions break SYS_TRANS, and
# which guarantees some reachable, strongly connected set of nodes starves (every subset of
# nodes is tried, no SCC algorithm involved).

RANDOM = """
    [OUTPUT]
    g
    h
    x

    [SYS_TRANS]
    | g h'
    ! & x ^ h x'

    [ENV_LIVENESS]
    h
    | x' ! g

    [SYS_LIVENESS]
    g
    & x ! g'
"""


def _edges_holding(spec: Spec, a: Automaton, clause) -> set[tuple[int, int]]:
    return {
        (u, v)
        for u, node in enumerate(a.nodes)
        for v in node.trans
        if evaluate(clause.formula, a.valuation(u) | _primed(a.valuation(v)))
    }


def _primed(valuation: dict[str, bool]) -> dict[str, bool]:
    return {k + "'": b for k, b in valuation.items()}


def _starved_guarantees(spec: Spec, a: Automaton) -> set[int]:
    n = len(a.nodes)
    edges = {(u, v) for u, node in enumerate(a.nodes) for v in node.trans}
    reach, todo = set(range(a.initial)), list(range(a.initial))
    while todo:
        for v in a.nodes[todo.pop()].trans:
            if v not in reach:
                reach.add(v)
                todo.append(v)
    assumptions = [_edges_holding(spec, a, c) for c in spec.env_liveness]
    starved = set()
    for j, c in enumerate(spec.sys_liveness):
        kept = edges - _edges_holding(spec, a, c)
        for mask in range(1, 2**n):
            s = {i for i in range(n) if mask >> i & 1}
            inner = {(u, v) for u, v in kept if u in s and v in s}
            if not s <= reach or not inner or not all(inner & e for e in assumptions):
                continue
            closure = {}
            for u in s:  # nodes of s reachable from u inside s
                seen, todo = {u}, [u]
                while todo:
                    w = todo.pop()
                    for x, y in inner:
                        if x == w and y not in seen:
                            seen.add(y)
                            todo.append(y)
                closure[u] = seen
            if all(closure[u] == s for u in s):
                starved.add(j)
    return starved


#: parsed here, not inside the property: the parser raises the recursion limit, which
#: hypothesis reports when it happens during a test
RANDOM_SPEC = spec_of(RANDOM)


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_random_automata_agree_with_brute_force(data):
    n = data.draw(st.integers(1, 6))
    nodes = [
        (
            0,
            "".join(data.draw(st.sampled_from(["0", "1"])) for _ in range(3)),
            tuple(data.draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=3))),
        )
        for _ in range(n)
    ]
    a = automaton("g h x", nodes, initial=data.draw(st.integers(1, n)))
    spec = RANDOM_SPEC
    report = verify(spec, a, STANDARD)
    broken = set()
    for u, node in enumerate(a.nodes):
        for v in node.trans:
            post = _primed(a.valuation(v))
            bad = [c for c in spec.sys_trans if not evaluate(c.formula, a.valuation(u) | post)]
            if bad:
                broken.add(f"node {u}: transition to node {v} violates SYS_TRANS ({_cite(bad[0])})")
    assert {str(p) for p in report.problems if p.part == "SYS_TRANS"} == broken
    starved = {int(p.part.split()[1]) for p in report.problems if p.part.startswith("SYS_LIV")}
    assert starved == _starved_guarantees(spec, a)


def test_tarjan_agrees_with_mutual_reachability():
    import random

    rng = random.Random(7)
    for _ in range(200):
        n = rng.randint(1, 9)
        adj = [sorted(rng.sample(range(n), rng.randint(0, min(n, 3)))) for _ in range(n)]
        offsets = [0]
        for succ in adj:
            offsets.append(offsets[-1] + len(succ))
        comp = _tarjan(n, offsets, [v for succ in adj for v in succ], range(n))
        reach = []
        for u in range(n):
            seen, todo = {u}, [u]
            while todo:
                for v in adj[todo.pop()]:
                    if v not in seen:
                        seen.add(v)
                        todo.append(v)
            reach.append(seen)
        for u in range(n):
            for v in range(n):
                assert (comp[u] == comp[v]) == (v in reach[u] and u in reach[v]), (adj, comp)
