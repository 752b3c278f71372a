"""Deadlock resolution's last resort: one agent holds still while a teammate passes it.

Where the moves each strategy allows cannot part two agents that stand still (two Digits
between rooms of 3x3: each spec takes the teammate for a mover that could corner it, so the
state it would step into is losing, and each waits), the pair is resolved by two syntheses:

- the *held* agent is resynthesized to wait where it stands, modelling no teammate (it never
  moves, so it needs none);
- the *passer* is resynthesized for its own current objective with the held agent's cell a
  known blocked cell, not a moving teammate (the held agent modelled as it now behaves), its
  other teammates as before; where that is unrealizable (the held agent stands where the
  objective needs to go), to reach its next target only. Where neither is realizable the
  held agent is truly in its way, and the next pair is tried.

Each goal the passer reaches, both are resynthesized back to their own specs, modelling
each other again; the hold ends once both of those are realizable from where they stand
(before that, a spec would say they cannot meet their objectives), and otherwise goes on to
the passer's next goal. A passer that could only reach its target is not held there but
swaps roles with the held agent as soon as it stands where it can restart (a Digit stopped
facing a wall never moves again). Every controller is one the engine synthesized, and each one's
assumption about the other holds while it runs: the held agent stays, the passer keeps out of
its cell. Who passes: of the agents standing still, the one that has reached the fewest
goals, then the scenario's order; who is held: a teammate it keeps clear of, first one in
its way. Each pair is tried once until some agent reaches a goal, and a hold released
`RELEASE_TRIES` times in vain ends the run in a deadlock, so a true deadlock still ends as
one. The decisions are plain values; the executor applies them.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

from teamsynth.runtime.deadlock_resolution import Crossing
from teamsynth.runtime.events import Held, Released
from teamsynth.runtime.progress import Progress
from teamsynth.runtime.progress_choice import heading_for
from teamsynth.runtime.resynthesis import Synthesis, synthesize, undecided
from teamsynth.runtime.task_replanning import WAIT
from teamsynth.runtime.team import Team
from teamsynth.runtime.world import Obstacle, Status, World
from teamsynth.scenario.model import HiddenObstacle, Objective, Patrol, Reach
from teamsynth.scenario.motion import Pose, State, cell_of
from teamsynth.synth.backend import Backend
from teamsynth.synth.result import SynthOptions

#: ticks in a row in which no agent moved before a pair is held (fewer than the deadlock
#: bound; the runs the other rules resolve stand still for two at most)
HOLD_AFTER = 3
#: releases tried in vain (a spec unrealizable at each of the passer's goals) before the
#: run ends in a deadlock
RELEASE_TRIES = 3


@dataclass(frozen=True)
class Hold:
    """A pair being resolved: `held` stands at `cell` while `passer` passes it."""

    held: str
    passer: str
    cell: int
    #: the passer's progress when the hold began or a release was last tried
    progress: Progress
    #: releases tried in vain so far
    tries: int = 0
    #: the passer runs a spec to reach its next target only (its own objective was not
    #: realizable past the held agent): once there, the two swap roles
    reach: bool = False


#: syntheses made in vain (a hold that could not start, a release that failed): not
#: adopted, but the trace records them with the others
Spent = tuple[Synthesis, ...]


@dataclass(frozen=True)
class Engaged:
    """A hold's start: the pair's new controllers, the syntheses made (an unrealizable one
    for the passer's own objective among them, where it passes to its target only), and its
    event."""

    hold: Hold
    syntheses: tuple[Synthesis, ...]
    event: Held


@dataclass(frozen=True)
class Release:
    """A hold's end: both agents' own controllers again, the syntheses made, its event."""

    syntheses: tuple[Synthesis, ...]
    event: Released


def goals(p: Progress) -> int:
    """The goals an agent has reached on its own objective."""
    return 2 * p.cycles + p.scout + p.visited


def pairs(
    crossing: Crossing, progress: Mapping[str, Progress], tried: frozenset[tuple[str, str]]
) -> list[tuple[str, str]]:
    """The (passer, held) pairs to try, in order: passers among the agents standing still
    away from their targets, fewest goals reached first (then the scenario's order); each
    held a teammate standing still that it keeps clear of, one in its way first."""
    order, cells = crossing.order, crossing.cells
    passers = [
        n
        for n in order
        if n in crossing.still and crossing.targets[n] and cells[n] not in crossing.targets[n]
    ]
    passers.sort(key=lambda n: (goals(progress[n]), order.index(n)))
    out = []
    for p in passers:
        held = [h for h in order if h in crossing.still and h in crossing.avoids[p]]
        held.sort(key=lambda h: (not crossing.in_way(h, p), order.index(h)))
        out += [(p, h) for h in held if (p, h) not in tried]
    return out


def engage(
    team: Team,
    crossing: Crossing,
    tried: frozenset[tuple[str, str]],
    backend: Backend,
    options: SynthOptions,
) -> tuple[Engaged | None, frozenset[tuple[str, str]], Spent]:
    """The first pair whose passer can pass its held teammate standing still, the pairs
    tried so far (this one among them) and the syntheses of the pairs that could not; None
    where no pair can."""
    spent: Spent = ()
    for passer, held in pairs(crossing, team.progress, tried):
        tried = tried | {(passer, held)}
        engaged, vain = _held(team, passer, held, backend, options)
        spent += vain
        if engaged is not None:
            return engaged, tried, spent
    return None, tried, spent


def swap(
    team: Team, hold: Hold, backend: Backend, options: SynthOptions
) -> tuple[Engaged | None, Spent]:
    """The held agent passes in turn, the passer (at its target, where it cannot be
    released) held where it is now; None where it cannot be held there (a Digit stopped
    facing a wall would never move again) or the other cannot pass it, with the syntheses
    made in vain."""
    state, grid = team.states[hold.passer], team.world.scenario.grid
    if isinstance(state, Pose):
        ahead = grid.neighbour(state.cell, state.heading)
        if ahead is None or ahead in team.world.avoided(team.world.scenario.agent(hold.passer)):
            return None, ()
    return _held(team, hold.held, hold.passer, backend, options)


def _held(
    team: Team, passer: str, held: str, backend: Backend, options: SynthOptions
) -> tuple[Engaged | None, Spent]:
    """`held` waiting where it stands and `passer` passing it: its own objective where that
    is realizable with the held agent's cell blocked, else its next target only; where
    neither can be, None and the syntheses made in vain."""
    cell = cell_of(team.states[held])
    past = _past(team.world, passer, held, cell)
    own = team.objectives[passer]
    made = [_synthesis(team, passer, own, past, backend, options)]
    reach = made[-1].controller is None
    if reach:
        target = heading_for(own, vars(team.progress[passer]), "scout", "visited")
        if not target:
            return None, tuple(made)
        made.append(_synthesis(team, passer, Reach(tuple(sorted(target))), past, backend, options))
        if made[-1].controller is None:
            return None, tuple(made)
    made.append(_synthesis(team, held, WAIT, _world_alone(team.world, held), backend, options))
    if made[-1].controller is None:
        return None, tuple(made)
    hold = Hold(held, passer, cell, team.progress[passer], reach=reach)
    return Engaged(hold, tuple(made), Held(held, passer, cell)), ()


def release(
    team: Team, hold: Hold, backend: Backend, options: SynthOptions
) -> tuple[Release | None, Spent]:
    """Both agents' own controllers, modelling each other again, where both are realizable
    from where they stand now; None otherwise (the hold goes on), with the syntheses made
    in vain."""
    made = []
    for name in (hold.passer, hold.held):
        made.append(_synthesis(team, name, team.objectives[name], team.world, backend, options))
        if made[-1].controller is None:
            return None, tuple(made)
    return Release(tuple(made), released(team, hold)), ()


def released(team: Team, hold: Hold) -> Released:
    """The event of `hold`'s end, the two agents where they stand now."""
    held, passer = cell_of(team.states[hold.held]), cell_of(team.states[hold.passer])
    return Released(hold.held, hold.passer, held, passer)


def _synthesis(
    team: Team,
    name: str,
    objective: Objective,
    world: World,
    backend: Backend,
    options: SynthOptions,
) -> Synthesis:
    others, other_objectives = team.others(name)
    scout = team.progress[name].scout if isinstance(objective, Patrol) else False
    state: State = team.states[name]
    s = synthesize(world, name, objective, state, scout, backend, options, others, other_objectives)
    undecided(s)
    return s


def _past(world: World, passer: str, held: str, cell: int) -> World:
    """`world` as the passer is to see it: the held agent's cell blocked, the held agent
    itself not modelled (its other teammates as before)."""
    s, replace = world.scenario, dataclasses.replace
    agent = s.agent(passer)
    kept = tuple((a.name, agent.model_of(a.name)) for a in s.agents if a.name not in (passer, held))
    # teammates named one by one: any agent left out is ignored
    changed = replace(agent, others="ignore", teammates=kept)
    scenario = replace(s, agents=tuple(changed if a.name == passer else a for a in s.agents))
    blocked = Obstacle(HiddenObstacle(cell, "teammate"), Status.WALL)
    return replace(world, scenario=scenario, obstacles={**world.obstacles, cell: blocked})


def _world_alone(world: World, name: str) -> World:
    """`world` with agent `name` modelling no teammate."""
    s, replace = world.scenario, dataclasses.replace
    alone = {"others": "ignore", "teammates": ()}
    agents = tuple(replace(a, **alone) if a.name == name else a for a in s.agents)
    return replace(world, scenario=replace(s, agents=agents))


def passed(hold: Hold, progress: Mapping[str, Progress]) -> bool:
    """Whether the passer has reached a goal since the hold began or was last released."""
    return progress[hold.passer] != hold.progress
