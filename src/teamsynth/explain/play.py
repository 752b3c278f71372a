"""The environment's winning play: one concrete play of the counterstrategy against the core.

The counterstrategy (synth.counterstrategy) is solved on the spec's assumptions and its
guarantees but the liveness ones outside the core, so the system's moves keep all of its
init and safety rules and the environment's all of its assumptions. From its first initial node the
play follows, at each node, the environment's chosen input and the system's first legal
answer, until a node comes round again (the loop the environment can keep up for ever,
missing a guarantee: it meets every assumption on it) or the system has no legal answer
(a dead end: the environment's last input, which the system cannot answer, closes the play).
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from teamsynth import budget
from teamsynth.compiler.encoding import decode
from teamsynth.explain.clauses import ClauseGame
from teamsynth.explain.core import Core
from teamsynth.synth.choice import BitValues
from teamsynth.synth.counterstrategy import Mover, environment_winning_set, initial_states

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
    """The environment's play against the system (module docstring); `limit` bounds the
    steps the system spends trying new states. Only the one play is built: the whole
    counterstrategy graph holds every answer of the system, which on the moving-obstacle
    specs costs hundreds of times the solve."""
    # the core's liveness with every init and safety rule of the spec: the core's rules
    # alone would let the system break every other (a robot could jump across the map),
    # which explains nothing; the other liveness guarantees only make the environment's
    # fixpoint longer to solve (moving_obstacle_24x24: 3.9 s against 1.4 s)
    kept = [
        i
        for i in game.guarantees
        if game.clauses[i].section != "SYS_LIVENESS" or i in core.guarantees
    ]
    sym = game.symbolic(kept, game.assumptions)
    check = budget.current().check
    with budget.current().running("computing the counterstrategy"), _quiet_dd():
        it = environment_winning_set(sym, check)
        mover = Mover(sym, it)
        meta: dict = {}
        starts = initial_states(sym, it.losing, game.robotics, meta)
        if not starts:
            first = meta.get("initial_input")
            stuck = decode(sym.inputs, first) if first is not None else None
            return Play((), (), stuck_input=stuck, no_start=True)
        return _follow(mover, starts[0], sym.inputs, sym.pre, limit, check)


def _follow(
    mover: Mover,
    state: BitValues,
    inputs: tuple[str, ...],
    variables: tuple[str, ...],
    limit: int,
    check: Callable[[], None],
) -> Play:
    """From `state`, the environment's moves and the system's answers (module docstring)."""
    memory = mover.fresh_memory(state)
    seen: dict[tuple[BitValues, tuple[int, int]], int] = {}
    visited: set[BitValues] = set()
    states: list[BitValues] = []
    while (state, memory) not in seen:
        check()
        seen[(state, memory)] = len(states)
        states.append(state)
        visited.add(state)
        chosen, successors = mover.move(state, *memory)
        if successors is None:
            return _play(states, inputs, variables, stuck=decode(inputs, chosen))
        # somewhere new while it can, then its first answer, which closes a loop (the
        # counterstrategy's graph is finite)
        fresh = [s for s in successors if s[0] not in visited] if len(states) < limit else []
        state, after = (fresh or successors)[0]
        memory = after if after is not None else mover.fresh_memory(state)
    return _play(states, inputs, variables, loop_from=seen[(state, memory)])


def _play(
    states: list[BitValues],
    inputs: tuple[str, ...],
    variables: tuple[str, ...],
    loop_from: int | None = None,
    stuck: Values | None = None,
) -> Play:
    decoded = [decode(variables, s) for s in states]
    ins = {v.split("@", 1)[0] for v in inputs}
    env = tuple({k: v for k, v in s.items() if k in ins} for s in decoded)
    system = tuple({k: v for k, v in s.items() if k not in ins} for s in decoded)
    return Play(env, system, loop_from=loop_from, stuck_input=stuck)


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
