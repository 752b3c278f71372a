"""The environment's winning play: one concrete play of the counterstrategy against the core.

The counterstrategy (synth.counterstrategy) is solved on the whole spec, whose guarantees
include the core's, so the system's moves keep all of its rules and the environment's all
of its assumptions. From its first initial node the
play follows, at each node, the environment's chosen input and the system's first legal
answer, until a node comes round again (the loop the environment can keep up for ever,
missing a guarantee: it meets every assumption on it) or the system has no legal answer
(a dead end: the environment's last input, which the system cannot answer, closes the play).
"""

from __future__ import annotations

import logging
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from teamsynth import budget
from teamsynth.compiler.encoding import decode
from teamsynth.explain.clauses import ClauseGame
from teamsynth.explain.core import Core
from teamsynth.slugs.automaton import Automaton
from teamsynth.synth.counterstrategy import counterstrategy

Values = dict[str, int | bool]


@dataclass(frozen=True)
class Play:
    """States in order, each split into the environment's part (inputs) and the system's
    (outputs), decoded to integers. `loop_from`: the step the last state goes back to (the
    play repeats steps loop_from… for ever), None when it ends in a dead end, whose input
    the system cannot answer is `stuck_input`. `no_start`: the system has no initial state
    for the environment's first input (then there are no steps)."""

    inputs: tuple[Values, ...]
    outputs: tuple[Values, ...]
    loop_from: int | None = None
    stuck_input: Values | None = None
    no_start: bool = False

    def to_json(self) -> dict[str, Any]:
        return {
            "steps": [
                {"environment": i, "system": o}
                for i, o in zip(self.inputs, self.outputs, strict=True)
            ],
            "loop_from": self.loop_from,
            "dead_end_input": self.stuck_input,
            "no_start": self.no_start,
        }


def winning_play(game: ClauseGame, core: Core, limit: int = 60) -> Play:
    """The environment's play against the core (module docstring); `limit` bounds the
    steps the system spends trying new states (see `follow`)."""
    # the whole spec's play: the core's alone would let the system break every rule the
    # core leaves out (a robot could jump across the map), which explains nothing
    sym = game.symbolic(game.guarantees, game.assumptions)
    with budget.current().running("computing the counterstrategy"), _quiet_dd():
        a = counterstrategy(sym, game.robotics, budget.current().check)
    return follow(a, game.spec.inputs, limit)


def follow(a: Automaton, inputs: tuple[str, ...], limit: int = 60) -> Play:
    """The play of counterstrategy `a` from its first node; the system answers with its
    first legal move to a node not yet played, for `limit` steps, then with its first legal
    move, until a node comes round again; `inputs` are the spec's input bits."""
    if not a.nodes:
        first = a.meta.get("initial_input")
        stuck = _values(inputs, first) if first is not None else None
        return Play((), (), stuck_input=stuck, no_start=True)
    seen: dict[int, int] = {}
    order: list[int] = []
    n = 0
    while n not in seen:
        seen[n] = len(order)
        order.append(n)
        answers = a.nodes[n].trans
        if not answers:
            break
        # the system tries somewhere new while it can (a longer look at what it cannot
        # escape), then its first answer, which closes the loop within `len(nodes)` steps
        fresh = [m for m in answers if m not in seen] if len(order) < limit else []
        n = fresh[0] if fresh else answers[0]
    states = [decode(a.variables, a.nodes[k].state) for k in order]
    ins = {v.split("@", 1)[0] for v in inputs}
    env = tuple({k: v for k, v in s.items() if k in ins} for s in states)
    system = tuple({k: v for k, v in s.items() if k not in ins} for s in states)
    last = order[-1]
    dead = a.meta.get("dead_ends", {}).get(str(last))
    if dead is not None:
        return Play(env, system, stuck_input=_values(inputs, dead))
    return Play(env, system, loop_from=seen.get(n))


@contextmanager
def _quiet_dd() -> Iterator[None]:
    """dd logs a warning for every `let` with nothing to substitute, which the
    counterstrategy does on a spec without inputs: a message about nothing, kept off
    the terminal."""
    logger = logging.getLogger("dd.cudd")
    level = logger.level
    logger.setLevel(logging.ERROR)
    try:
        yield
    finally:
        logger.setLevel(level)


def _values(inputs: tuple[str, ...], bits: list[int]) -> Values:
    return decode(inputs, bits)
