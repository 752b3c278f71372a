"""A locally minimal unrealizable core, by delta debugging over clauses.

First the guarantees: with every assumption kept, ddmin finds a subset of the system's
clauses (SYS_INIT, each SYS_TRANS line, each SYS_LIVENESS) that is still unrealizable and
each of whose one-clause-smaller subsets is realizable. Then the assumptions that core
needs: fewer assumptions only help the environment, so the core stays unrealizable under
any subset of them; what the assumptions do is keep the core's *smaller* subsets
realizable (without the teammate's motion rule, say, the environment could put it anywhere,
and a much smaller core would already lose). So the second ddmin finds a 1-minimal subset
of the assumptions under which every one-clause-smaller subset of the core is still
realizable: under it, too, the core is unrealizable and locally minimal.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

from teamsynth import budget
from teamsynth.explain.clauses import ClauseGame, ClauseInfo
from teamsynth.explain.ddmin import ddmin


@dataclass(frozen=True)
class Core:
    """Indices into the game's clauses; `solves` games were solved to find them."""

    guarantees: tuple[int, ...]
    assumptions: tuple[int, ...]
    solves: int
    seconds: float

    def clauses(self, game: ClauseGame) -> tuple[ClauseInfo, ...]:
        return tuple(game.clauses[i] for i in self.guarantees + self.assumptions)


def find_core(game: ClauseGame, assumptions: bool = True) -> Core | None:
    """The core of an unrealizable game, None for a realizable one. Without `assumptions`
    the second step is skipped and every assumption is reported as needed."""
    began, solves = time.monotonic(), game.solves
    every = game.assumptions
    with budget.current().running("deciding realizability"):
        if game.realizable(game.guarantees, every):
            return None
    with budget.current().running("finding the core of the guarantees"):
        core = ddmin(game.guarantees, lambda g: not game.realizable(g, every))
    needed: list[int] = list(every)
    if assumptions:
        order = list(core)

        def keeps_smaller_realizable(a: list[int]) -> bool:
            # the clause whose removal last lost is tried first: it tends to lose again,
            # and a losing game stops early where a winning one is solved to the end
            for g in order:
                if not game.realizable([x for x in core if x != g], a):
                    order.remove(g)
                    order.insert(0, g)
                    return False
            return True

        with budget.current().running("finding the assumptions the core needs"):
            needed = ddmin(every, keeps_smaller_realizable)
    return Core(tuple(core), tuple(needed), game.solves - solves, time.monotonic() - began)


def problems(game: ClauseGame, core: Core) -> list[str]:
    """What is wrong with `core` as a locally minimal core (empty when it is one), each
    question solved afresh: the core unrealizable under every assumption and under its own,
    each one-clause-smaller subset realizable under its own assumptions."""
    fresh = ClauseGame(game.spec, game.clauses, game.robotics)
    out = []
    for name, a in (("every assumption", fresh.assumptions), ("its assumptions", core.assumptions)):
        if fresh.realizable(core.guarantees, a):
            out.append(f"the core is realizable under {name}")
    for g in core.guarantees:
        smaller = [x for x in core.guarantees if x != g]
        if not fresh.realizable(smaller, core.assumptions):
            c = game.clauses[g]
            out.append(f"without {c.section} line {c.line} the core is still unrealizable")
    return out
