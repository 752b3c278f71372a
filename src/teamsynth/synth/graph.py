"""GR(1) without inputs, solved by graph search: the engine's fixpoints on explicit states.

With no inputs the environment has one move and CPre(T) is the existential predecessor,
EX T: some successor satisfies T. With no ENV_LIVENESS (a single TRUE, so ¬A = FALSE) the
innermost νX is one step, and the winning set of `fixpoint.py` becomes

    W = νZ. ⋀_j μY. EX( (J_j ∧ Z) ∨ Y )

for state goals J_j: μY is a backward breadth-first search from the states that meet J_j
with a successor in Z, and its k-th strategy layer holds the states it reaches in k steps.
This is exact, not an approximation: the same sets, so the same verdict and, by
`strategy.py`'s rules applied to the same layers, the same automaton, byte for byte (the
tests compare it with the symbolic engine's). The states are `spec.graph`'s; each search is a
few numpy operations per layer, so a map of 10^5 states takes milliseconds, not seconds.
"""

from __future__ import annotations

import time
from collections import deque
from dataclasses import dataclass

import numpy as np

from teamsynth import budget
from teamsynth.budget import Budget
from teamsynth.compiler.graph import GraphGame
from teamsynth.errors import SynthesisTimeout, check
from teamsynth.graphs import distances, reverse
from teamsynth.scenario.motion import State
from teamsynth.slugs.automaton import Automaton, AutomatonNode
from teamsynth.synth.builtin import BuiltinBackend, with_provenance
from teamsynth.synth.choice import decode
from teamsynth.synth.result import Sizes, SynthOptions, SynthResult, Timings, Verdict


@dataclass(frozen=True, eq=False)
class GraphStrategy:
    """The solved game kept in memory: its winning set and, per goal, each state's layer
    (−1: the goal cannot be reached from there)."""

    game: GraphGame
    winning: np.ndarray
    layers: tuple[np.ndarray, ...]
    outer_iterations: int

    def admits(self, values: dict, motion: State) -> bool:
        """Whether the move from the state holding `values` to `motion` obeys the spec and
        lands in the winning set (the check a safe action must pass)."""
        after = self.game.successor(self.game.state_of(values), motion)
        return after is not None and bool(self.winning[after])


def _has_successor_in(game: GraphGame, z: np.ndarray) -> np.ndarray:
    """EX Z: the states with a successor in z."""
    hits = np.concatenate(([0], np.cumsum(z[game.succ])))
    return hits[game.ptr[1:]] > hits[game.ptr[:-1]]


def winning(game: GraphGame, deadline: Budget) -> GraphStrategy:
    """νZ. ⋀_j μY. EX((J_j ∧ Z) ∨ Y), with the last iteration's layers (see the docstring)."""
    pred = reverse(game.ptr, game.succ)
    z_old = None
    z = np.ones(game.size, dtype=bool)
    found: list[np.ndarray] = []
    rounds = 0
    while z_old is None or not np.array_equal(z, z_old):
        z_old = z
        reach = _has_successor_in(game, z_old)
        # μY layer by layer: layer k holds the states k steps from J_j ∧ EX Z
        found = [distances(*pred, goal & reach, deadline.check) for goal in game.goals]
        z = np.logical_and.reduce([f >= 0 for f in found])
        rounds += 1
    return GraphStrategy(game, z, tuple(found), rounds)


def _move(strategy: GraphStrategy, state: int, rank: int) -> int | None:
    """The strategy's move for goal `rank`: into the first layer that offers one (layer 0:
    the goal holds, stay in W), the least next valuation among them; None: no move."""
    game, level = strategy.game, strategy.layers[rank]
    row = game.succ[game.ptr[state] : game.ptr[state + 1]]
    if level[state] == 0:
        allowed = row[strategy.winning[row]]
    elif level[state] > 0:
        allowed = row[level[row] == level[state] - 1]
    else:
        return None
    if allowed.size == 0:
        return None
    return int(allowed[np.argmin(game.codes[allowed])])


def _next_rank(game: GraphGame, state: int, rank: int) -> int:
    """Past every goal the move satisfies (state goals: those holding here), at most once
    round."""
    goals = game.goals
    nxt = (rank + 1) % len(goals) if goals[rank][state] else rank
    while nxt != rank and goals[nxt][state]:
        nxt = (nxt + 1) % len(goals)
    return nxt


def extract(strategy: GraphStrategy, deadline: Budget) -> Automaton:
    """The explicit strategy, as `strategy.extract` builds it from the BDDs."""
    game = strategy.game
    index: dict[tuple[int, int], int] = {}
    nodes: list[tuple[int, int]] = []
    trans: list[tuple[int, ...]] = []
    todo: deque[int] = deque()

    def node_for(state: int, rank: int) -> int:
        if (state, rank) not in index:
            index[(state, rank)] = len(nodes)
            nodes.append((state, rank))
            todo.append(index[(state, rank)])
        return index[(state, rank)]

    node_for(game.initial, 0)
    while todo:
        n = todo.popleft()
        if n % 256 == 0:
            deadline.check()
        state, rank = nodes[n]
        target = _move(strategy, state, rank)
        if target is None:
            trans.append(())
        else:
            trans.append((node_for(target, _next_rank(game, state, rank)),))
    check(len(trans) == len(nodes), "every node was expanded")
    width = len(game.variables)
    return Automaton(
        variables=game.variables,
        nodes=tuple(
            AutomatonNode(rank, decode(int(game.codes[state]), width), t)
            for (state, rank), t in zip(nodes, trans, strict=True)
        ),
        initial=1,
    )


def solve_graph(game: GraphGame, options: SynthOptions, text: str | None = None) -> SynthResult:
    """The builtin engine's verdict and strategy for an input-free game; `text` is the spec's
    slugsin, where one was written, for the automaton's provenance. The caller's budget
    holds (a command's, or a run's), cut to `options.timeout` from now."""
    start = time.monotonic()
    limits = budget.current().within(options.timeout, options.progress)
    sizes = Sizes(variables=len(game.variables))
    log = ""
    try:
        with limits.active():
            with limits.running("solving (graph search)"):
                solved = winning(game, limits)
            log = f"{solved.outer_iterations} outer iterations (graph)"
            done = time.monotonic()
            if not solved.winning[game.initial]:
                return SynthResult(
                    Verdict.UNREALIZABLE, BuiltinBackend.name, options.semantics, sizes,
                    Timings(done - start), log=log,
                )  # fmt: skip
            strategy = None
            if options.explicit:
                with limits.running("extracting the strategy"):
                    strategy = with_provenance(extract(solved, limits), text, options)
                sizes = Sizes(sizes.variables, strategy_nodes=len(strategy.nodes))
    except SynthesisTimeout as e:
        return SynthResult(
            Verdict.TIMEOUT, BuiltinBackend.name, options.semantics, sizes,
            Timings(time.monotonic() - start), message=e.message, log=log,
        )  # fmt: skip
    return SynthResult(
        Verdict.REALIZABLE, BuiltinBackend.name, options.semantics, sizes,
        Timings(done - start, time.monotonic() - done), strategy=strategy, symbolic=solved,
        log=log,
    )  # fmt: skip
