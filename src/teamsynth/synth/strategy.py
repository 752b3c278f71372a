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
from collections.abc import Callable, Iterable

from teamsynth.errors import SynthesisTimeout, check
from teamsynth.slugs.automaton import Automaton, AutomatonNode
from teamsynth.synth import cudd
from teamsynth.synth.fixpoint import WinningIterates
from teamsynth.synth.symbolic import SymbolicSpec

State = tuple[int, ...]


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


def _least(mgr: cudd.BDD, u: cudd.Function, names: Iterable[str]) -> tuple[dict[str, bool], cudd.Function]:
    """The least valuation of `names` (in order, FALSE first) satisfying u, and u under it."""
    values: dict[str, bool] = {}
    for name in names:
        low = mgr.let({name: False}, u)
        if low != mgr.false:
            values[name], u = False, low
        else:
            values[name], u = True, mgr.let({name: True}, u)
    return values, u


def _all_sorted(mgr: cudd.BDD, u: cudd.Function, names: tuple[str, ...]) -> list[State]:
    """Every valuation of `names` satisfying u (u mentions only those), in lexicographic order."""
    picks = mgr.pick_iter(u, care_vars=set(names))
    return sorted(tuple(int(p[n]) for n in names) for p in picks)


def extract(
    sym: SymbolicSpec,
    it: WinningIterates,
    timeout_check: Callable[[], None] | None = None,
) -> Automaton:
    """The explicit strategy (Mealy automaton) in SLUGS's JSON schema; deterministic."""
    mgr = sym.mgr
    pre, post = sym.pre, sym.post
    post_in = tuple(v + "'" for v in sym.inputs)
    post_out = tuple(v + "'" for v in sym.outputs)
    strategies = positional_strategies(sym, it)
    goals = sym.sys_liveness
    index: dict[tuple[State, int], int] = {}
    nodes: list[tuple[State, int]] = []
    trans: list[tuple[int, ...]] = []
    todo: deque[int] = deque()

    def node_for(state: State, rank: int) -> int:
        key = (state, rank)
        if key not in index:
            index[key] = len(nodes)
            nodes.append(key)
            todo.append(index[key])
        return index[key]

    for state in _all_sorted(mgr, it.winning & sym.sys_init & sym.env_init, pre):
        node_for(state, 0)
    initial = len(nodes)
    while todo:
        n = todo.popleft()
        if timeout_check is not None and n % 256 == 0:
            timeout_check()
        state, rank = nodes[n]
        here = dict(zip(pre, map(bool, state), strict=True))
        moves = mgr.let(here, strategies[rank] & sym.env_trans)
        successors = []
        for inputs in _all_sorted(mgr, mgr.exist(set(post_out), moves), post_in):
            chosen = dict(zip(post_in, map(bool, inputs), strict=True))
            outputs, _ = _least(mgr, mgr.let(chosen, moves), post_out)
            chosen.update(outputs)
            step = here | chosen
            next_rank = rank
            first = True
            while (next_rank != rank or first) and mgr.let(step, goals[next_rank]) == mgr.true:
                next_rank = (next_rank + 1) % len(goals)
                first = False
            target = tuple(int(chosen[v]) for v in post)
            successors.append(node_for(target, next_rank))
        trans.append(tuple(successors))
    check(len(trans) == len(nodes), "every node was expanded")
    return Automaton(
        variables=pre,
        nodes=tuple(
            AutomatonNode(rank, state, t) for (state, rank), t in zip(nodes, trans, strict=True)
        ),
        initial=initial,
    )


__all__ = ["extract", "positional_strategies", "SynthesisTimeout"]
