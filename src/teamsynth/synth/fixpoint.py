"""The GR(1) winning set, as SLUGS computes it: environment first, Mealy system.

    W = νZ. ⋀_j μY. ⋁_i νX. CPre( (J_j ∧ Z') ∨ Y' ∨ (¬A_i ∧ X') )

J_j (guarantees) and A_i (assumptions) are *transition* predicates: they may mention primed
variables, and Z', Y', X' are the sets renamed to the successor state. CPre is the system's
controllable predecessor with the environment's move quantified first:

    CPre(T) = ∀ in'. ( ENV_TRANS → ∃ out'. SYS_TRANS ∧ T )

so a state whose environment has no legal move is winning (SLUGS treats the environment's
safety as an implication). The sets of transitions found in the last outer iteration are
what strategy extraction needs; they come back in `WinningIterates`. A route with fewer
CPre steps to the same W (`_middle_attractor`) serves a realizability check, and a strategy
of its own where it need not be SLUGS's (`Layers`).
"""

from __future__ import annotations

import enum
import functools
from collections.abc import Callable
from dataclasses import dataclass

from teamsynth.budget import Budget
from teamsynth.errors import check
from teamsynth.synth import cudd
from teamsynth.synth.symbolic import SymbolicSpec


@dataclass(frozen=True)
class WinningIterates:
    """The winning states and, per guarantee j, its strategy layers in order of discovery.

    `layers[j]` lists the transition sets `(J_j ∧ Z') ∨ Y' ∨ (¬A_i ∧ X')` (SYS_TRANS not yet
    conjoined) at the innermost fixpoint, for every Y-iteration and assumption i (SLUGS's
    layers; the attractor route's are of the same form, see `Layers`), in the order
    computed: earlier layers lead closer to J_j. `outer_iterations` counts Z-iterations.
    `complete` is False when the outer loop stopped because the initial states were lost
    (`lost`): then `winning` only contains the winning set, and the layers are of no use.
    """

    winning: cudd.Function
    layers: tuple[tuple[cudd.Function, ...], ...]
    outer_iterations: int
    complete: bool = True
    #: the states on which `winning` and the layers are exact, where the fixpoints ran on a
    #: smaller game (synth/influence.py): every state a play can reach, and more; None:
    #: every state
    domain: cudd.Function | None = None
    #: on `domain`, `winning` is only inside the winning set: the smaller game's system wins
    #: there without the assumptions it dropped (synth/influence.py), and where it does not,
    #: the engine solved the full game instead
    within: bool = False


class Layers(enum.Enum):
    """Which strategy layers the fixpoints find (every choice finds the same W). A solve is
    asked for one by name (`result.STRATEGY_LAYERS`: all but NONE)."""

    #: SLUGS's, per Y-step and assumption: an automaton extracted from them is SLUGS's own
    SLUGS = "slugs"
    #: the attractor route's (`_middle_attractor`), in fewer CPre steps: a winning strategy,
    #: whose moves may differ from SLUGS's (a controller stepped in memory has no need of them)
    ATTRACTOR = "attractor"
    #: none: a realizability check, by the attractor route
    NONE = "none"


class _Budget:
    """The solve's deadline and progress reporting, checked by every loop step."""

    def __init__(self, deadline: Budget | None, progress: Callable[[str], None] | None):
        self.deadline = deadline
        self.progress = progress

    def tick(self, what: str) -> None:
        if self.deadline is not None:
            self.deadline.check()
        if self.progress is not None:
            self.progress(what)


class _Bounds:
    """Sets known to contain the X-fixpoints of one guarantee, from its last solve.

    Each entry is a Y and, per assumption i, the νX found with Y' in the target. Z only
    shrinks, and νX grows with Z and with Y, so a new νX at some Y inside an entry's Y lies
    inside that entry's X: the iteration may start there instead of TRUE (same fixpoint,
    fewer steps). The entries' Ys grow along the list, so the first entry that contains Y
    is found by bisection and holds the smallest such bound.
    """

    def __init__(self) -> None:
        self.entries: list[tuple[cudd.Function, tuple[cudd.Function, ...]]] = []

    def add(self, y: cudd.Function, xs: tuple[cudd.Function, ...]) -> None:
        self.entries.append((y, xs))

    def above(self, y: cudd.Function, i: int, mgr: cudd.BDD) -> cudd.Function:
        lo, hi = 0, len(self.entries)
        while lo < hi:
            mid = (lo + hi) // 2
            if (y & ~self.entries[mid][0]) == mgr.false:
                hi = mid
            else:
                lo = mid + 1
        return self.entries[lo][1][i] if lo < len(self.entries) else mgr.true


def cpre(sym: SymbolicSpec, target: cudd.Function) -> cudd.Function:
    """∀ in'. (ENV_TRANS → ∃ out'. SYS_TRANS ∧ T), the input quantified before the output.

    Computed as ¬∃ in'. ENV_TRANS ∧ ¬(∃ out'. SYS_TRANS ∧ T): two and-exists passes, so the
    conjunctions with the (large) transition relations are never built.
    """
    sys_move = cudd.and_exists(sym.sys_trans, target, sym.post_outputs)
    return ~cudd.and_exists(sym.env_trans, ~sys_move, sym.post_inputs)


def _innermost(
    sym: SymbolicSpec,
    towards_goal: cudd.Function,
    assumption: cudd.Function,
    start: cudd.Function,
    budget: _Budget,
    early: bool,
    prime: Callable[[cudd.Function], cudd.Function],
) -> tuple[cudd.Function, cudd.Function]:
    """νX. CPre(towards_goal ∨ (¬A_i ∧ X')), from `start` ⊇ the answer; returns X and its target.

    The target (transitions that make progress or stay in X) is returned without SYS_TRANS
    conjoined: the strategy needs it only for the last Z-iteration, and conjoins it then.
    With `early`, a target equal to the last one ends the loop: X = CPre(target) is then
    already known, which saves the CPre that would only confirm it (the whole loop when
    A_i = TRUE, the target then not depending on X at all).
    """
    x_old = None
    x = start
    target: cudd.Function | None = None
    leave = ~assumption
    while x != x_old:
        budget.tick("X")
        x_old = x
        target_old = target
        # with A_i = TRUE nothing is left to stay in X by: no need to prime X
        stay = leave if early and leave == sym.mgr.false else prime(x) & leave
        target = towards_goal | stay
        if early and target == target_old:
            break
        x = cpre(sym, target)
    return x, target


def _middle(
    sym: SymbolicSpec,
    goal: cudd.Function,
    z: cudd.Function,
    bounds: _Bounds,
    budget: _Budget,
    early: bool,
    prime: Callable[[cudd.Function], cudd.Function],
) -> tuple[cudd.Function, list[cudd.Function], _Bounds]:
    """μY. ⋁_i νX. CPre((J ∧ Z') ∨ Y' ∨ (¬A_i ∧ X')); also the strategy layers for J.

    With `early`, the loop ends as soon as `towards_goal` repeats (Y's growth fell inside
    J ∧ Z'): every X, and so Y, would come out as they are. The plain loop's last round would
    only repeat the previous round's layers, which add nothing to a strategy (see strategy).
    """
    mgr = sym.mgr
    reach_goal = goal & prime(z)
    y_old = None
    y = mgr.false
    towards_goal: cudd.Function | None = None
    layers: list[cudd.Function] = []
    found = _Bounds()
    while y != y_old:
        budget.tick("Y")
        y_old = y
        towards_old = towards_goal
        towards_goal = reach_goal | prime(y_old)
        if early and towards_goal == towards_old:
            break
        xs = []
        for i, assumption in enumerate(sym.env_liveness):
            start = bounds.above(y_old, i, mgr)
            x, paths = _innermost(sym, towards_goal, assumption, start, budget, early, prime)
            xs.append(x)
            layers.append(paths)
            y = y | x
        found.add(y_old, tuple(xs))
    return y, layers, found


def _middle_attractor(
    sym: SymbolicSpec,
    goal: cudd.Function,
    z: cudd.Function,
    bounds: _Bounds,
    budget: _Budget,
    prime: Callable[[cudd.Function], cudd.Function],
    record: bool,
) -> tuple[cudd.Function, list[cudd.Function], _Bounds]:
    """`_middle`'s Y within Z (Z ∧ Y_j(Z), all W needs), in fewer CPre steps; with `record`,
    also layers a strategy can be read from as from `_middle`'s.

    `_middle` computes each νX anew at every Y-step (a dozen CPre steps from TRUE on
    Belief_Evasion). Here Y grows by attractor steps, Z ∧ CPre((J ∧ Z') ∨ Y'), one CPre
    each: that is every νX's first step from FALSE, so inside every νX of the current Y,
    and Y stays inside μY. Only where the attractor stalls is each νX computed (from
    `bounds`, down to the stalled step at most), which either adds states (plays kept in
    ¬A_i) or shows Y to be the fixpoint. Every set is taken within Z: the Z-iteration keeps
    only Z ∧ Y anyway, and W stays a fixpoint, a winning play never leaving W; the bounds
    left for the next round are tighter for it.

    The layers are the targets in the order found: each attractor step's (J ∧ Z') ∨ Y', and
    at a stall each νX's (J ∧ Z') ∨ Y' ∨ (¬A_i ∧ X'). Every state of a step has, for every
    input, a move into its target, and every state of a νX a move into its own: towards J
    through earlier layers, or staying in X while the environment keeps out of A_i. So the
    rule extraction follows (the first layer with a move) wins, as it does on SLUGS's layers.
    """
    mgr = sym.mgr
    reach_goal = goal & prime(z)
    leave = [~a for a in sym.env_liveness]
    y = mgr.false
    towards_goal: cudd.Function | None = None
    step = mgr.false
    found = _Bounds()
    layers: list[cudd.Function] = []
    while True:
        budget.tick("Y")
        towards_old, towards_goal = towards_goal, reach_goal | prime(y)
        if towards_goal != towards_old:  # else the step would come out as it is
            budget.tick("X")
            step = z & cpre(sym, towards_goal)
            if record:
                layers.append(towards_goal)
        if (step & ~y) != mgr.false:
            y = y | step
            continue
        # with A_i = TRUE, νX is the step itself
        xs = tuple(
            step
            if out == mgr.false
            else _greatest(
                sym, z, towards_goal, out, z & bounds.above(y, i, mgr), step, budget, prime
            )
            for i, out in enumerate(leave)
        )
        found.add(y, xs)
        grown = functools.reduce(lambda u, v: u | v, xs, y)
        if grown == y:
            return y, layers, found
        if record:  # (a stall that adds no state adds no layer a state of Y would take)
            stays = zip(xs, leave, strict=True)
            layers += [towards_goal | (prime(x) & o) for x, o in stays if o != mgr.false]
        y = grown


def _greatest(
    sym: SymbolicSpec,
    z: cudd.Function,
    towards_goal: cudd.Function,
    leave: cudd.Function,
    start: cudd.Function,
    floor: cudd.Function,
    budget: _Budget,
    prime: Callable[[cudd.Function], cudd.Function],
) -> cudd.Function:
    """νX. Z ∧ CPre(towards_goal ∨ (¬A_i ∧ X')), known to lie between `floor` and `start`:
    an iterate equal to the floor is the fixpoint, one CPre before it would repeat."""
    x = start
    while x != floor:
        budget.tick("X")
        x_new = z & cpre(sym, towards_goal | (prime(x) & leave))
        if x_new == x:
            break
        x = x_new
    return x


def winning_set(
    sym: SymbolicSpec,
    recycle: bool = True,
    deadline: Budget | None = None,
    progress: Callable[[str], None] | None = None,
    *,
    early: bool = True,
    per_goal: bool = True,
    lost: Callable[[cudd.Function], bool] | None = None,
    start: cudd.Function | None = None,
    layers: Layers = Layers.SLUGS,
) -> WinningIterates:
    """νZ. ⋀_j μY. ⋁_i νX. CPre((J_j ∧ Z') ∨ Y' ∨ (¬A_i ∧ X')), with its strategy layers.

    With `recycle`, each X-fixpoint starts from a set found in the previous Z-iteration
    instead of TRUE (see `_Bounds`): Z only shrinks, so by monotonicity that set contains
    the new greatest fixpoint and the iteration reaches the same set in fewer steps. With
    `per_goal`, Z shrinks after
    each guarantee instead of after all of them: Z ∧ Y_j(Z) still contains W (W ⊆ Y_j(W) ⊆
    Y_j(Z)), and a round that changes nothing has seen every j at Z = W, so the last round's
    layers are the plain loop's; a guarantee whose Z has not changed since it was last
    solved is not solved again. `early` shortens the inner loops (see `_innermost`). With
    `lost`, the loop stops once lost(Z) holds (the iterates only shrink towards W, so W is
    lost too): the verdict is then known, the iterates are not (`complete` is False).
    `start`, a set known to contain W (a looser game's winning set: explain/clauses.py), is
    where Z starts instead of TRUE: each iterate still contains W, and the loop ends at a Z
    with Z ⊆ Y_j(Z) for every j, which lies inside the greatest fixpoint W, so it is W.
    `layers` says which strategy layers come back: SLUGS's, or the attractor route's
    (`_middle_attractor`), which reaches the same W in fewer steps, or none (that route).
    """
    budget = _Budget(deadline, progress)
    mgr = sym.mgr
    # the same sets come back to be primed (Y of one round is often Z of the next)
    prime = functools.lru_cache(maxsize=2)(sym.prime) if early else sym.prime
    warm = [_Bounds() for _ in sym.sys_liveness]
    solved: list[tuple[cudd.Function, cudd.Function, list[cudd.Function]] | None]
    solved = [None] * len(sym.sys_liveness)  # per guarantee: the Z it was solved at, Y, layers
    z_old = None
    z = mgr.true if start is None else start
    goal_layers: list[cudd.Function] = []
    found_layers: list[list[cudd.Function]] = []
    rounds = 0
    while z != z_old:
        budget.tick(f"Z iteration {rounds + 1}")
        z_old = z
        found_layers = []
        for j, goal in enumerate(sym.sys_liveness):
            at = z if per_goal else z_old
            last = solved[j]
            if per_goal and last is not None and last[0] == at:
                _, y, goal_layers = last  # the same Z as last time: the same Y and layers
            else:
                if layers is Layers.SLUGS:
                    y, goal_layers, found = _middle(sym, goal, at, warm[j], budget, early, prime)
                else:
                    y, goal_layers, found = _middle_attractor(
                        sym, goal, at, warm[j], budget, prime, layers is Layers.ATTRACTOR
                    )
                if recycle:
                    warm[j] = found
                solved[j] = (at, y, goal_layers)
            found_layers.append(goal_layers)
            z = z & y
        rounds += 1
        if lost is not None and z != z_old and lost(z):
            return WinningIterates(z, tuple(tuple(g) for g in found_layers), rounds, complete=False)
    check(z == z_old, "Z reached its fixpoint")
    return WinningIterates(z, tuple(tuple(g) for g in found_layers), rounds)


def realizable(sym: SymbolicSpec, winning: cudd.Function, robotics: bool) -> bool:
    """Standard: ∀ in. ENV_INIT → ∃ out. SYS_INIT ∧ W.  Robotics: ENV_INIT ∧ SYS_INIT → W."""
    mgr = sym.mgr
    if robotics:
        return (sym.env_init & sym.sys_init & ~winning) == mgr.false
    has_output = mgr.exist(set(sym.outputs), sym.sys_init & winning)
    return (sym.env_init & ~has_output) == mgr.false
