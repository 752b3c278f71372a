"""Explicit strategy extraction, following SLUGS's construction so automata match its own.

A node is (state, rank): a full valuation of inputs and outputs, and the index of the system
liveness guarantee being pursued. For each goal j a positional strategy keeps, for every
(state, next input), only the transitions of the *first* strategy layer that offers one, i.e.
the move that gets closest to J_j. Choices are made deterministically, as SLUGS's
`determinize` does: variables in declaration order, FALSE before TRUE. So the initial nodes
are the initial winning states in lexicographic order, and a node's successors are listed
by increasing next input, each with the least next output the strategy allows.
After a move, the rank advances past every guarantee the transition satisfies (SLUGS's
stuttering avoidance), stopping when it comes back round to where it started.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable

import numpy as np

from teamsynth.errors import check
from teamsynth.slugs.automaton import Automaton, AutomatonNode
from teamsynth.synth import cudd
from teamsynth.synth.choice import decode, sorted_codes
from teamsynth.synth.exploration import explore, fits
from teamsynth.synth.fixpoint import WinningIterates
from teamsynth.synth.successors import BddArrays, Levels
from teamsynth.synth.symbolic import SymbolicSpec


def positional_strategies(sym: SymbolicSpec, it: WinningIterates) -> tuple[cudd.Function, ...]:
    """Per goal: the first layer's transitions for every (state, next input) a layer covers."""
    mgr = sym.mgr
    out = []
    for goal_layers in it.layers:
        covered = mgr.false
        strategy = mgr.false
        for target in goal_layers:
            layer = target & sym.sys_trans
            new_cases = mgr.exist(sym.post_outputs, layer) & ~covered
            strategy |= new_cases & layer
            covered |= new_cases
        out.append(strategy)
    return tuple(out)


def least_outputs(sym: SymbolicSpec, moves: cudd.Function) -> cudd.Function:
    """Keep, for every (state, next input), only the least next output (declaration order,
    FALSE first): for each output bit in turn, forbid TRUE where FALSE is still possible.

    Done once per goal on the whole positional strategy, this is SLUGS's per-state
    `determinize` over the outputs, and leaves one move per next input to enumerate.
    """
    mgr = sym.mgr
    later = [v + "'" for v in sym.outputs]
    for name in list(later):
        later.remove(name)
        low_possible = mgr.exist(set(later), mgr.let({name: False}, moves))
        moves &= ~mgr.var(name) | ~low_possible
    return moves


def extract(
    sym: SymbolicSpec,
    it: WinningIterates,
    timeout_check: Callable[[], None] | None = None,
    bulk: bool = True,
) -> Automaton:
    """The explicit strategy (Mealy automaton) in SLUGS's JSON schema; deterministic.

    With `bulk` (and states narrow enough for int64 codes), nodes are expanded a batch at
    a time on arrays (see `exploration`); otherwise one at a time on CUDD. Both give the
    same automaton, byte for byte.
    """
    # one move per (state, next input) allowed by ENV_TRANS, computed once per goal
    strategies = [
        least_outputs(sym, strategy & sym.env_trans) for strategy in positional_strategies(sym, it)
    ]
    initial = sorted_codes(sym.mgr, it.winning & sym.sys_init & sym.env_init, sym.pre)
    if bulk and fits(len(sym.pre), len(sym.sys_liveness)):
        levels = Levels.of(sym.mgr, sym.pre)
        nodes = explore(
            levels,
            len(sym.pre),
            [BddArrays.of(s, levels) for s in strategies],
            [BddArrays.of(g, levels) for g in sym.sys_liveness],
            np.array(initial, dtype=np.int64),
            timeout_check,
        )
        return Automaton(variables=sym.pre, nodes=nodes, initial=len(initial))
    return _extract_one_by_one(sym, strategies, initial, timeout_check)


def _extract_one_by_one(
    sym: SymbolicSpec,
    strategies: list[cudd.Function],
    initial: list[int],
    timeout_check: Callable[[], None] | None,
) -> Automaton:
    """`extract`, one node at a time: a cofactor of its rank's moves, then their paths."""
    mgr = sym.mgr
    pre, post = sym.pre, sym.post
    goals = sym.sys_liveness
    # many states share the same moves (the cofactor depends on few of their variables):
    # enumerate each distinct BDD once
    enumerated: dict[cudd.Function, list[int]] = {}

    def codes(u: cudd.Function) -> list[int]:
        if u not in enumerated:
            enumerated[u] = sorted_codes(mgr, u, post)
        return enumerated[u]

    # states are codes (see choice.sorted_codes) until the automaton is written
    width = len(pre)
    index: dict[tuple[int, int], int] = {}
    nodes: list[tuple[int, int]] = []
    trans: list[tuple[int, ...]] = []
    todo: deque[int] = deque()

    def node_for(state: int, rank: int) -> int:
        key = (state, rank)
        if key not in index:
            index[key] = len(nodes)
            nodes.append(key)
            todo.append(index[key])
        return index[key]

    for state in initial:
        node_for(state, 0)
    initial_nodes = len(nodes)
    while todo:
        n = todo.popleft()
        if timeout_check is not None and n % 256 == 0:
            timeout_check()
        state, rank = nodes[n]
        here = dict(zip(pre, map(bool, decode(state, width)), strict=True))
        moves = mgr.let(here, strategies[rank])
        meets: dict[int, set[int]] = {}  # goal -> the moves from here that satisfy it
        successors = []
        for target in codes(moves):
            next_rank = rank
            first = True
            while next_rank != rank or first:
                if next_rank not in meets:
                    hits = moves & mgr.let(here, goals[next_rank])
                    meets[next_rank] = set(codes(hits))
                if target not in meets[next_rank]:
                    break
                next_rank = (next_rank + 1) % len(goals)
                first = False
            successors.append(node_for(target, next_rank))
        trans.append(tuple(successors))
    check(len(trans) == len(nodes), "every node was expanded")
    return Automaton(
        variables=pre,
        nodes=tuple(
            AutomatonNode(rank, decode(state, width), t)
            for (state, rank), t in zip(nodes, trans, strict=True)
        ),
        initial=initial_nodes,
    )
