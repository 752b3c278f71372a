"""The verifier on arrays: an automaton read back from its JSON (in teamsynth's layout or any
other), an extracted strategy's blocks, and batches of any size all get the report that the
node-by-node automaton gets; ENV_TRANS's valuations are counted per node as dd counts them."""

from __future__ import annotations

import dataclasses
import itertools
import json
import random

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from support.registry import EXAMPLES, R
from teamsynth.slugs.automaton import (
    Automaton,
    AutomatonNode,
    ColumnNodes,
    automaton_from_json,
    automaton_to_json,
)
from teamsynth.slugs.slugsin import parse_slugsin
from teamsynth.synth import cudd
from teamsynth.synth import verify as verifier
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.result import Semantics, SynthOptions
from teamsynth.synth.verify import verify

#: inputs a, b; output x: ENV_TRANS limits the next inputs by the current state, so that
#: coverage counts differ from node to node; SYS_TRANS and both liveness sections bite
SPEC = parse_slugsin(
    """[INPUT]
a
b

[OUTPUT]
x

[ENV_INIT]
! a

[SYS_INIT]
! x

[ENV_TRANS]
| ! & a x ! b'
| a' ! b

[SYS_TRANS]
| ! a' x'

[ENV_LIVENESS]
! a'

[SYS_LIVENESS]
x
""",
    "<arrays>",
)


def other_layout(text: str, seed: int) -> str:
    """The same automaton as valid JSON in another layout: indented, nodes shuffled."""
    doc = json.loads(text)
    nodes = list(doc["nodes"].items())
    random.Random(seed).shuffle(nodes)
    doc["nodes"] = dict(nodes)
    return json.dumps(doc, indent=2)


@st.composite
def automata(draw) -> Automaton:
    n = draw(st.integers(1, 7))
    nodes = tuple(
        AutomatonNode(
            rank=draw(st.integers(0, 2)),
            state=tuple(draw(st.lists(st.sampled_from((0, 1)), min_size=3, max_size=3))),
            trans=tuple(draw(st.lists(st.integers(0, n - 1), max_size=4))),
        )
        for _ in range(n)
    )
    return Automaton(("a", "b", "x"), nodes, initial=draw(st.none() | st.integers(1, n)))


@settings(max_examples=120, deadline=None)
@given(automata(), st.integers(0, 10**6), st.sampled_from(list(Semantics)))
def test_every_form_of_an_automaton_gets_the_same_report(a, seed, semantics):
    expected = verify(SPEC, a, semantics)
    text = automaton_to_json(a)
    read = automaton_from_json(text)
    assert isinstance(read.nodes, ColumnNodes)
    assert verify(SPEC, read, semantics) == expected
    assert verify(SPEC, automaton_from_json(other_layout(text, seed)), semantics) == expected
    with pytest.MonkeyPatch.context() as m:  # batches that split the nodes' transitions
        m.setattr(verifier, "_BATCH", random.Random(seed).randint(1, 5))
        m.setattr(verifier, "_COUNT_CELLS", random.Random(seed).randint(1, 40))
        assert verify(SPEC, read, semantics) == expected


def test_random_automata_find_every_kind_of_problem():
    """The property above compares reports that mean something: each part turns up."""
    rng = random.Random(5)
    parts = set()
    for _ in range(300):
        n = rng.randint(1, 7)
        nodes = tuple(
            AutomatonNode(0, tuple(rng.randint(0, 1) for _ in range(3)),
                          tuple(rng.sample(range(n), rng.randint(0, min(n, 4)))))
            for _ in range(n)
        )  # fmt: skip
        report = verify(SPEC, Automaton(("a", "b", "x"), nodes, initial=rng.randint(1, n)),
                        Semantics.STANDARD)  # fmt: skip
        parts |= {p.part for p in report.problems}
    assert {"ENV_INIT", "SYS_INIT", "SYS_TRANS", "ENV_TRANS", "ENV_TRANS coverage",
            "SYS_LIVENESS 0", "initial coverage"} <= parts  # fmt: skip


@pytest.mark.parametrize("example", [e for e in EXAMPLES if e.standard is R], ids=lambda e: e.name)
def test_the_engines_strategies_verify_in_every_form(example):
    spec = example.spec()
    strategy = BuiltinBackend().solve(spec, SynthOptions()).strategy
    assert strategy is not None
    report = verify(spec, strategy, Semantics.STANDARD)
    assert report.ok, report.summary()
    as_tuple = dataclasses.replace(strategy, nodes=tuple(strategy.nodes))
    read = automaton_from_json(automaton_to_json(strategy))
    for form in (as_tuple, read, automaton_from_json(other_layout(automaton_to_json(read), 1))):
        assert verify(spec, form, Semantics.STANDARD) == report


def test_a_broken_strategy_read_from_json_is_rejected_as_the_original_is():
    spec = next(e for e in EXAMPLES if e.standard is R and e.name == "trivial_loop").spec()
    strategy = BuiltinBackend().solve(spec, SynthOptions()).strategy
    assert strategy is not None
    nodes = list(strategy.nodes)
    nodes[0] = dataclasses.replace(nodes[0], state=tuple(1 - b for b in nodes[0].state))
    broken = dataclasses.replace(strategy, nodes=tuple(nodes))
    report = verify(spec, broken, Semantics.STANDARD)
    assert not report.ok
    assert (
        verify(spec, automaton_from_json(automaton_to_json(broken)), Semantics.STANDARD) == report
    )


def test_restricted_counts_agree_with_dd():
    mgr = cudd.new_manager(reorder=False)
    names = ["p", "q", "r", "s"]
    for v in names:
        mgr.declare(v, v + "'")
    pre = ["p", "r", "s"]
    post = {"p'", "q'", "r'"}
    rows = np.array(list(itertools.product((0, 1), repeat=len(pre))), dtype=np.uint8)
    rng = random.Random(11)
    support = pre + sorted(post)
    functions = [mgr.true, mgr.false, mgr.var("q'"), mgr.var("p") & ~mgr.var("r'")]
    for _ in range(40):  # random functions: unions of random cubes over the support
        f = mgr.false
        for _ in range(rng.randint(1, 6)):
            cube = mgr.true
            for v in rng.sample(support, rng.randint(1, len(support))):
                cube &= mgr.var(v) if rng.random() < 0.5 else ~mgr.var(v)
            f |= cube
        functions.append(f)
    for f in functions:
        got = verifier._restricted_counts(mgr, f, pre, rows, post)
        want = [
            mgr.count(mgr.let(dict(zip(pre, map(bool, row), strict=True)), f), nvars=len(post))
            for row in rows.tolist()
        ]
        assert got.tolist() == want, mgr.to_expr(f)
