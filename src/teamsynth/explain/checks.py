"""Sanity checks of a spec's assumptions, each a warning with its own core.

Vacuity: no play at all satisfies the assumptions (ENV_INIT, ENV_TRANS at every step and
every ENV_LIVENESS infinitely often, the outputs left free). Then A → G holds of every play
and any spec is realizable, for nothing. Core: a 1-minimal set of assumptions that is
already unsatisfiable (fewer assumptions are easier to satisfy, so ddmin applies).

Well-separation: the environment can keep its assumptions whatever the system does. Where
it cannot, a system may "win" by forcing it to break them (trap it where it has no legal
move, or keep it from its liveness) instead of meeting its guarantees. The check is a
realizability question the engine answers: the spec with SYS_LIVENESS replaced by FALSE is
realizable exactly when the system can force a violation of the assumptions from the
start. Core: a 1-minimal set of assumptions the system can still force to be broken
(breaking fewer is harder, so ddmin applies).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from teamsynth.explain.clauses import ClauseGame
from teamsynth.explain.ddmin import ddmin
from teamsynth.synth import cudd
from teamsynth.synth.fixpoint import Layers, realizable, winning_set


@dataclass(frozen=True)
class SanityWarning:
    """A failed check: `kind` is "vacuity" or "well-separation"; `core`, clause indices."""

    kind: str
    message: str
    core: tuple[int, ...]


def sanity_checks(game: ClauseGame) -> tuple[SanityWarning, ...]:
    out = []
    every = list(game.assumptions)
    if not satisfiable(game, every):
        core = ddmin(every, lambda a: not satisfiable(game, a))
        out.append(
            SanityWarning(
                "vacuity",
                "no play satisfies the assumptions: every spec with them is realizable",
                tuple(core),
            )
        )
    elif can_force_violation(game, every):
        core = ddmin(every, lambda a: can_force_violation(game, a))
        out.append(
            SanityWarning(
                "well-separation",
                "the system can force the environment to break its assumptions, "
                "and so win without meeting its guarantees",
                tuple(core),
            )
        )
    return tuple(out)


def satisfiable(game: ClauseGame, assumptions: Sequence[int]) -> bool:
    """Whether some infinite play (the outputs free) satisfies these assumptions: an
    ENV_INIT state among the fair states νZ. ⋀_i EX E[Z U (A_i ∧ Z)] of ENV_TRANS."""
    sym = game.symbolic((), assumptions)
    mgr = sym.mgr
    post = sym.post_inputs | sym.post_outputs

    def ex(target: cudd.Function) -> cudd.Function:
        return cudd.and_exists(sym.env_trans, target, post)

    z_old, z = None, mgr.true
    while z != z_old:
        z_old = z
        for a in sym.env_liveness:
            # states with a path, inside Z, to a transition that satisfies A_i into Z
            goal = a & sym.prime(z)
            y_old, y = None, mgr.false
            while y != y_old:
                y_old = y
                y = z & (ex(goal) | ex(sym.prime(y)))
            z = z & y
    return (sym.env_init & z) != mgr.false


def can_force_violation(game: ClauseGame, assumptions: Sequence[int]) -> bool:
    """Whether the system, keeping its own init and safety, can make every play break
    these assumptions (the spec with SYS_LIVENESS = FALSE is realizable)."""
    safety = [i for i in game.guarantees if game.clauses[i].section != "SYS_LIVENESS"]
    sym = game.symbolic(safety, assumptions)
    mgr = sym.mgr
    sym.sys_liveness = (mgr.false,)
    it = winning_set(sym, layers=Layers.NONE)
    return realizable(sym, it.winning, game.robotics)
