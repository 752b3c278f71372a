"""The GR(1) winning set, as SLUGS computes it: environment first, Mealy system.

    W = νZ. ⋀_j μY. ⋁_i νX. CPre( (J_j ∧ Z') ∨ Y' ∨ (¬A_i ∧ X') )

J_j (guarantees) and A_i (assumptions) are *transition* predicates: they may mention primed
variables, and Z', Y', X' are the sets renamed to the successor state. CPre is the system's
controllable predecessor with the environment's move quantified first:

    CPre(T) = ∀ in'. ( ENV_TRANS → ∃ out'. SYS_TRANS ∧ T )

so a state whose environment has no legal move is winning (SLUGS treats the environment's
safety as an implication). The sets of transitions found in the last outer iteration are
what strategy extraction needs; they come back in `WinningIterates`.
"""

from __future__ import annotations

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
    conjoined) at
    the innermost fixpoint, for every Y-iteration and assumption i, in the order computed:
    earlier layers lead closer to J_j. `outer_iterations` counts Z-iterations. `complete` is
    False when the outer loop stopped because the initial states were lost (`lost`): then
    `winning` only contains the winning set, and the layers are of no use.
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
    warm: dict[tuple[int, int], cudd.Function],
    budget: _Budget,
    early: bool,
    prime: Callable[[cudd.Function], cudd.Function],
) -> tuple[cudd.Function, list[cudd.Function], dict[tuple[int, int], cudd.Function]]:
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
    found: dict[tuple[int, int], cudd.Function] = {}
    k = 0
    while y != y_old:
        budget.tick("Y")
        y_old = y
        towards_old = towards_goal
        towards_goal = reach_goal | prime(y_old)
        if early and towards_goal == towards_old:
            break
        for i, assumption in enumerate(sym.env_liveness):
            start = warm.get((k, i), mgr.true)
            x, paths = _innermost(sym, towards_goal, assumption, start, budget, early, prime)
            found[(k, i)] = x
            layers.append(paths)
            y = y | x
        k += 1
    return y, layers, found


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
) -> WinningIterates:
    """νZ. ⋀_j μY. ⋁_i νX. CPre((J_j ∧ Z') ∨ Y' ∨ (¬A_i ∧ X')), with its strategy layers.

    With `recycle`, each X-fixpoint starts from its value in the previous Z-iteration instead
    of TRUE: Z only shrinks, so by monotonicity that value contains the new greatest fixpoint
    and the iteration reaches the same set in fewer steps. With `per_goal`, Z shrinks after
    each guarantee instead of after all of them: Z ∧ Y_j(Z) still contains W (W ⊆ Y_j(W) ⊆
    Y_j(Z)), and a round that changes nothing has seen every j at Z = W, so the last round's
    layers are the plain loop's; a guarantee whose Z has not changed since it was last
    solved is not solved again. `early` shortens the inner loops (see `_innermost`). With
    `lost`, the loop stops once lost(Z) holds (the iterates only shrink towards W, so W is
    lost too): the verdict is then known, the iterates are not (`complete` is False).
    `start`, a set known to contain W (a looser game's winning set: explain/clauses.py), is
    where Z starts instead of TRUE: each iterate still contains W, and the loop ends at a Z
    with Z ⊆ Y_j(Z) for every j, which lies inside the greatest fixpoint W, so it is W.
    """
    budget = _Budget(deadline, progress)
    mgr = sym.mgr
    # the same sets come back to be primed (Y of one round is often Z of the next)
    prime = functools.lru_cache(maxsize=2)(sym.prime) if early else sym.prime
    warm: list[dict[tuple[int, int], cudd.Function]] = [{} for _ in sym.sys_liveness]
    solved: list[tuple[cudd.Function, cudd.Function, list[cudd.Function]] | None]
    solved = [None] * len(sym.sys_liveness)  # per guarantee: the Z it was solved at, Y, layers
    z_old = None
    z = mgr.true if start is None else start
    layers: list[list[cudd.Function]] = []
    rounds = 0
    while z != z_old:
        budget.tick(f"Z iteration {rounds + 1}")
        z_old = z
        layers = []
        for j, goal in enumerate(sym.sys_liveness):
            at = z if per_goal else z_old
            last = solved[j]
            if per_goal and last is not None and last[0] == at:
                _, y, goal_layers = last  # the same Z as last time: the same Y and layers
            else:
                y, goal_layers, found = _middle(sym, goal, at, warm[j], budget, early, prime)
                if recycle:
                    warm[j] = found
                solved[j] = (at, y, goal_layers)
            layers.append(goal_layers)
            z = z & y
        rounds += 1
        if lost is not None and z != z_old and lost(z):
            return WinningIterates(z, tuple(tuple(g) for g in layers), rounds, complete=False)
    check(z == z_old, "Z reached its fixpoint")
    return WinningIterates(z, tuple(tuple(g) for g in layers), rounds)


def realizable(sym: SymbolicSpec, winning: cudd.Function, robotics: bool) -> bool:
    """Standard: ∀ in. ENV_INIT → ∃ out. SYS_INIT ∧ W.  Robotics: ENV_INIT ∧ SYS_INIT → W."""
    mgr = sym.mgr
    if robotics:
        return (sym.env_init & sym.sys_init & ~winning) == mgr.false
    has_output = mgr.exist(set(sym.outputs), sym.sys_init & winning)
    return (sym.env_init & ~has_output) == mgr.false
