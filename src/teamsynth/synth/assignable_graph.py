"""An assignable spec (compiler/assignable.py) solved explicitly, where that is exact.

The spec of an agent whose only inputs are the coordination layer's (`others: ignore`: wait,
assigned, goal and, for the heading model, free) is a game whose environment does little:
each step it holds the agent (wait) or not, and names a goal when none is pending. This module
solves that game on explicit states with the fixpoint's own formula, and gives the same
winning set and the same strategy layers as the BDDs (tests/test_assignable_graph.py holds the
two to each other), in a fraction of the time: the goal guarantee's fixpoint relates every pose
to every goal cell, which the BDDs find hard and arrays do not.

The states. An agent state x is a state of the agent's own game (`compiler.graph`: a motion
state and the objective's memory) with the wait and free inputs (heading: wait false and free
0…4, or wait true and free 0; omni: wait alone). The environment's goal inputs add a status:
U (no goal pending: unassigned, or assigned a goal the agent stands on) or P_g (goal g
pending, the agent elsewhere). Two U states with the same x are bisimilar (the goal's value
then constrains nothing), so a state is (status, x).

The ranks. For each guarantee J_j, at the final Z = W, the fixpoint's layers are the X-fixpoints
X_k = νX. CPre((J_j ∧ Z') ∨ Y_k' ∨ (wait ∧ X')), Y_k = ⋃_{i<k} X_i (the single assumption is
`!wait`). Let r(s) be the least k with s ∈ X_k. Then r(s) = 0 where J_j ∧ CPre(Z) holds, and
otherwise r(s) = max over the environment's moves of the least r of the system's answers, plus
one where wait is false (a held state may stay in X_k; a hold that leads back to the state
itself is that stay). The ranks are found backwards, a layer at a time, as an attractor with
counters; the strategy's move from s is the least output among the legal successors of least
rank (layer 0: when J_j holds, any successor in Z, or of rank 0 where s is held), the rule of
`strategy.py`. The goal guarantee's game forgets the objective's memory where no move and no
rank-0 state depends on it (`without_memory`: states differing only in memory are then
bisimilar), which halves a patrol's.

Where it is exact. When Z is the same for every status (a state's winning does not depend on
which goal is pending, because every goal can be reached from every winning state), the own
guarantees' ranks do not depend on the status either and are solved on x alone; the goal
guarantee's ranks are solved on (status, x) for every goal at once. Where the goal guarantee
makes Z depend on the goal pending, CPre over every status shrinks it until it is the same
for every status again (a walker stuck in a corner is lost under every status once the
environment may name another goal); `solve_assignable` answers None where that fails (a
goal that winning states cannot reach, e.g. a pocket a walker can enter and never leave), where
the spec has other inputs (a teammate observed, avoided or believed in), or where the
objective is a visit: the caller then runs the fixpoints.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from teamsynth import budget
from teamsynth.budget import Budget
from teamsynth.compiler.assignable import FREE_STEPS, AssignableAgent
from teamsynth.errors import SynthesisTimeout, check
from teamsynth.scenario.motion import State
from teamsynth.slugs.integers import integer_variable
from teamsynth.synth.assignable_game import (
    WaitGame,
    cpre,
    status_cpre,
    wait_game,
    without_memory,
)
from teamsynth.synth.assignable_ranks import INF, ranks
from teamsynth.synth.result import Sizes, SynthOptions, SynthResult, Timings, Verdict


@dataclass(frozen=True, eq=False)
class AssignableStrategy:
    """The solved game: the winning agent states (the same under every status) and, per
    guarantee in SYS_LIVENESS order, the ranks (the own guarantees' over x, the goal's over
    every status)."""

    game: WaitGame
    winning: np.ndarray
    ranks: tuple[np.ndarray, ...]
    outer_iterations: int
    #: per x, its state in the goal guarantee's ranks (x itself, or x without its memory)
    goal_states: np.ndarray

    @property
    def initial(self) -> int:
        """The initial agent state: the own game's, not held, free steps full."""
        free = FREE_STEPS if self.game.agent.free is not None else None
        return self.game.index(self.game.own.initial, False, free)

    def values(self, step: Step) -> dict[str, int | bool]:
        """Every spec variable's value in `step`'s state."""
        game, agent = self.game, self.game.agent
        enc = agent.compiled.encoding
        o = game.own_state(step.x)
        width = len(game.own.memory)
        values: dict[str, int | bool] = dict(enc.values(game.own.motion.state(o // width)))
        memory = game.own.memory[o % width]
        if enc.scout is not None:
            values[enc.scout.name] = bool(memory)
        wait, free = game.combos[step.x % game.width]
        values[agent.wait.name] = wait
        values[agent.assigned.name] = step.assigned
        values[agent.goal.name] = step.goal
        if agent.free is not None and free is not None:
            values[agent.free.name] = free
        return values

    def successors(self, step: Step, inputs: Mapping[str, int | bool]) -> np.ndarray | None:
        """The agent states the spec lets the agent move to from `step` under the next
        `inputs`; None if the inputs break the environment assumptions."""
        game, agent = self.game, self.game.agent
        wait = bool(inputs[agent.wait.name])
        assigned, goal = bool(inputs[agent.assigned.name]), int(inputs[agent.goal.name])
        if step.pending(game) and (not assigned or goal != step.goal):
            return None  # kept until reached
        if (not assigned and goal != step.goal) or goal not in self._goal_cells:
            return None
        if wait and not game.can_hold[step.x]:
            return None
        ptr, succ = game.hold if wait else game.go
        targets = succ[ptr[step.x] : ptr[step.x + 1]]
        if agent.free is not None and len(targets):
            expected = game.combos[int(targets[0]) % game.width][1]
            if int(inputs[agent.free.name]) != expected:
                return None
        return targets

    @cached_property
    def _goal_cells(self) -> frozenset[int]:
        return frozenset(int(c) for c in self.game.goals)

    def rank_of(self, j: int, x: int, assigned: bool, goal: int) -> int:
        """Guarantee j's rank of the state (x, assigned, goal)."""
        r = self.ranks[j]
        if j < len(self.game.own.goals):
            return int(r[x])
        n = len(r) // (len(self.game.goals) + 1)
        q = int(self.goal_states[x])
        cell = int(self.game.own.motion.cell[self.game.own_state(x) // len(self.game.own.memory)])
        if not assigned or cell == goal:
            return int(r[len(self.game.goals) * n + q])
        return int(r[int(self._slice[goal]) * n + q])

    @cached_property
    def _slice(self) -> dict[int, int]:
        return {int(c): i for i, c in enumerate(self.game.goals)}

    def holds(self, j: int, step: Step) -> bool:
        """Whether guarantee j holds in `step`'s state."""
        if j < len(self.game.own.goals):
            return bool(self.game.own.goals[j][self.game.own_state(step.x)])
        return not step.pending(self.game)

    def move(self, step: Step, inputs: Mapping[str, int | bool]) -> Step | None:
        """The strategy's move (`strategy.py`'s rule on these ranks), the rank advanced past
        every guarantee the state meets; None where it has none."""
        targets = self.successors(step, inputs)
        if targets is None or len(targets) == 0:
            return None
        agent = self.game.agent
        assigned, goal = bool(inputs[agent.assigned.name]), int(inputs[agent.goal.name])
        r = np.array([self.rank_of(step.rank, int(t), assigned, goal) for t in targets])
        codes = self.game.own.codes[targets // self.game.width]
        held = bool(self.game.waiting[step.x])
        allowed = np.zeros(len(targets), dtype=bool)
        if self.holds(step.rank, step):  # layer 0: any successor in W (or in X_0 when held)
            allowed = self.winning[targets] | (held & (r == 0))
        if not allowed.any():
            least = r.min()
            if least == INF:
                return None
            allowed = r == least
        chosen = int(targets[allowed][np.argmin(codes[allowed])])
        rank = step.rank
        for _ in range(len(self.ranks)):
            if not self.holds(rank, step):
                break
            rank = (rank + 1) % len(self.ranks)
        return Step(chosen, assigned, goal, rank)

    def landing(self, step: Step, inputs: Mapping[str, int | bool], motion: State) -> Step | None:
        """`step` moved to the motion state `motion` by a move the strategy did not choose, if
        the spec allows that move and it lands in W (the rank kept); else None."""
        targets = self.successors(step, inputs)
        if targets is None:
            return None
        own = self.game.own
        width = len(own.memory)
        for t in targets:
            if own.motion.state(int(t) // self.game.width // width) == motion and self.winning[t]:
                agent = self.game.agent
                assigned, goal = bool(inputs[agent.assigned.name]), int(inputs[agent.goal.name])
                return Step(int(t), assigned, goal, step.rank)
        return None


@dataclass(frozen=True)
class Step:
    """Where a run stands in the solved game: agent state, the goal inputs, the rank."""

    x: int
    assigned: bool
    goal: int
    rank: int = 0

    def pending(self, game: WaitGame) -> bool:
        """Whether a goal is pending (assigned, and the agent not on it)."""
        cell = int(game.own.motion.cell[game.own_state(self.x) // len(game.own.memory)])
        return self.assigned and cell != self.goal


def winning(game: WaitGame, deadline: Budget) -> AssignableStrategy | None:
    """νZ. ⋀_j μY. νX. CPre((J_j ∧ Z') ∨ Y' ∨ (wait ∧ X')) on explicit states, Z kept the
    same for every status; None once it cannot be (see the module docstring)."""
    width, n = game.width, game.size
    own_goals = [np.repeat(goal, width) for goal in game.own.goals]
    guarantees = len(own_goals) + 1
    solved: list[tuple[np.ndarray, np.ndarray] | None] = [None] * guarantees
    z = np.ones(n, dtype=bool)
    z_old = None
    rounds = 0
    goal_states = np.arange(n)
    while z_old is None or not np.array_equal(z, z_old):
        z_old = z
        for j in range(guarantees):
            last = solved[j]
            if last is not None and np.array_equal(last[0], z):
                continue  # solved at this Z already
            if j < len(own_goals):
                r = ranks(game, own_goals[j] & cpre(game, z), False, deadline)
                solved[j] = (z, r)
                z = z & (r < INF)
                continue
            seeds = cpre(game, z)
            on, states, reps = without_memory(game, seeds)
            r = ranks(on, seeds[reps], True, deadline)
            m = on.size
            u = r[-m:] < INF
            pending = r[:-m].reshape(-1, m) < INF
            goal_states = states
            solved[j] = (z, r)
            settled = _same_for_every_status(game, z & u[states], z[None, :] & pending[:, states])
            if settled is None:
                return None  # winning depends on the goal pending
            z = settled
        rounds += 1
    ranks_at_w = []
    for entry in solved:
        check(entry is not None and np.array_equal(entry[0], z), "every guarantee solved at W")
        ranks_at_w.append(entry[1] if entry is not None else z)
    return AssignableStrategy(game, z, tuple(ranks_at_w), rounds, goal_states)


#: CPre steps tried to make a status-dependent Z the same for every status again
SETTLE_STEPS = 8


def _same_for_every_status(game: WaitGame, zu: np.ndarray, zp: np.ndarray) -> np.ndarray | None:
    """Z ∩ Y_goal, given per status (`zu`: no goal pending, `zp`: goal g pending), made the
    same for every status again by shrinking it with CPre, which keeps it a superset of W
    (W ⊆ CPre(W)): a walker stranded where some goal cannot be reached, say, is lost
    under every status once the environment may name that goal. None if that does not
    happen within SETTLE_STEPS steps: W itself may depend on the goal pending."""
    hub = (game.goal_slice, np.arange(game.size))
    for _ in range(SETTLE_STEPS + 1):
        zp = zp.copy()
        zp[hub] = zu  # standing on its goal is no goal pending
        if np.array_equal(zp, np.broadcast_to(zu, zp.shape)):
            return zu
        cu, cp = status_cpre(game, zu, zp)
        zu, zp = zu & cu, zp & cp
    return None


def variable_count(agent: AssignableAgent) -> int:
    """The spec's number of bits (what a synthesis event reports), without writing its text."""
    enc = agent.compiled.encoding
    total = 0
    for var in (
        *enc.outputs,
        agent.wait,
        agent.assigned,
        agent.goal,
        *([agent.free] if agent.free else []),
    ):
        if var.low is None:
            total += 1
        else:
            low, high = var.bounds
            total += len(integer_variable(var.name, "input", low, high).bits)
    return total


def solve_assignable(agent: AssignableAgent, options: SynthOptions) -> SynthResult | None:
    """The builtin engine's verdict and strategy for an assignable spec by explicit search,
    or None where that is not exact (the caller then runs the fixpoints on the spec)."""
    start = time.monotonic()
    limits = budget.current().within(options.timeout, options.progress)
    sizes = Sizes(variables=variable_count(agent))
    try:
        with limits.active():
            with limits.running("solving (assignable graph search)"):
                game = wait_game(agent)
                if game is None:
                    return None
                solved = winning(game, limits)
    except SynthesisTimeout as e:
        return SynthResult(
            Verdict.TIMEOUT, "builtin", options.semantics, sizes,
            Timings(time.monotonic() - start), message=e.message,
        )  # fmt: skip
    if solved is None:
        return None
    log = f"{solved.outer_iterations} outer iterations (assignable graph)"
    elapsed = Timings(time.monotonic() - start)
    if not solved.winning[solved.initial]:
        return SynthResult(
            Verdict.UNREALIZABLE, "builtin", options.semantics, sizes, elapsed, log=log
        )
    return SynthResult(
        Verdict.REALIZABLE, "builtin", options.semantics, sizes, elapsed, symbolic=solved, log=log
    )
