"""The assignable variant of an agent's spec: synthesized once, steered by inputs.

The paper's alternative to resynthesis: the coordination layer sets inputs instead of
changing the specification. On top of the agent's own spec (`compile_agent`):

- `wait_<a>` (input): while true the agent stays in its cell (Digit stops). The environment
  must release it again (ENV_LIVENESS `!wait`), and for the heading model may only hold an
  agent that faces a free cell, since a stopped Digit can only restart straight ahead.
- `assigned_<a>`, `goal_<a>` (inputs): a runtime-assignable goal location, a liveness
  guarantee `[]<> (!assigned | cell = goals[goal])`. Once assigned, the assignment stays
  until the agent reaches the goal (ENV_TRANS); unassigned, `goal` keeps its value, so it
  adds no successors. `goal` is an index into the cells the runtime can send the agent to
  (`assignable_goals`: resolution states), not a cell: the guarantee's layers relate pose
  and goal, so every goal the input can name is one more reachability game on the map (on
  Digit's door spec the solve went from 1.1 s to 0.3 s, on a 25×25 building from over 300 s
  to about 20 s).

Limits (the README says them too): the spec never learns obstacles. A door is no obstacle to
the agents that can open it and the others are held by `wait` until it is open; but a region
sensed not traversable stays unknown to a spec synthesized before it: the runtime's safe
action replanning turns the agent away each time its strategy heads there, which is enough
on the scouting map and not on the chain map (the run ends in a deadlock).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

from teamsynth.compiler.compile import CompiledAgent, compile_agent
from teamsynth.compiler.gr1 import Line, Var, comment
from teamsynth.errors import TeamsynthError
from teamsynth.scenario.model import Motion, Reach, Scenario
from teamsynth.scenario.motion import HEADINGS

#: heading model: steps an agent moves freely between two waits (see `free_<a>`)
FREE_STEPS = 4


@dataclass(frozen=True)
class AssignableAgent:
    compiled: CompiledAgent
    wait: Var
    assigned: Var
    goal: Var

    #: heading model only: the input counting free steps since the last wait
    free: Var | None = None
    #: the cells the goal input can name, by value of `goal` (see `assignable_goals`)
    goals: tuple[int, ...] = ()

    def goal_value(self, cell: int) -> int:
        """The goal input's value that names `cell`."""
        if cell not in self.goals:
            known = ", ".join(map(str, self.goals)) or "none"
            raise TeamsynthError(
                f"the assignable spec's {self.goal.name} cannot name cell {cell}; "
                f"it names the cells: {known}"
            )
        return self.goals.index(cell)

    def next_inputs(
        self, current: Mapping[str, int | bool], wait: bool, goal: int | None
    ) -> dict[str, int | bool]:
        """The next values of the inputs for a request to hold the agent (`wait`) or send it
        to `goal`, made to obey the environment assumptions: an assignment stays until its
        goal is reached; a heading agent is held only facing a free cell and after
        FREE_STEPS free steps. `current` holds every variable's current value."""
        enc, grid = self.compiled.encoding, self.compiled.grid
        cell = int(current[enc.cell.name])
        held = int(current[self.goal.name])
        if current[self.assigned.name] and cell != self.goals[held]:
            goal = self.goals[held]  # kept until reached
        if wait and self.free is not None and enc.heading is not None:
            facing = grid.neighbour(cell, HEADINGS[int(current[enc.heading.name])])
            rested = current[self.wait.name] or current[self.free.name] == FREE_STEPS
            wait = facing is not None and bool(rested)
        values: dict[str, int | bool] = {
            self.wait.name: wait,
            self.assigned.name: goal is not None,
            self.goal.name: held if goal is None else self.goal_value(goal),
        }
        if self.free is not None:
            count = int(current[self.free.name])
            values[self.free.name] = 0 if wait else min(count + 1, FREE_STEPS)
        return values


def assignable_goals(scenario: Scenario, agent_name: str) -> tuple[int, ...]:
    """Every cell the runtime can send the agent to: the resolution states of the scenario's
    hidden obstacles (a helper's goal) and the targets of the agent's own reach objective.
    The goal input ranges over these only: each goal is a game of its own on the whole map
    (the guarantee's layers are a distance relation of pose and goal), so a goal the runtime
    never sets would only make synthesis slower."""
    cells = {c for h in scenario.hidden for c in scenario.resolution_states(h)}
    objective = scenario.agent(agent_name).objective
    if isinstance(objective, Reach):
        cells.update(objective.targets)
    return tuple(sorted(cells))


def compile_assignable(scenario: Scenario, agent_name: str) -> AssignableAgent:
    """The agent's own spec with the wait and goal inputs (see the module docstring)."""
    # a stay or a finished visit must not trap the agent where a goal can be assigned
    compiled = compile_agent(scenario, agent_name, settle=False)
    enc, gr1, grid = compiled.encoding, compiled.gr1, scenario.grid
    a, c = agent_name, enc.cell
    wait, assigned = Var(f"wait_{a}"), Var(f"assigned_{a}")
    goals = assignable_goals(scenario, agent_name)
    # the goal is an index into `goals`, not a cell: the game then has one goal per cell the
    # runtime can set, not one per cell of the map (two values at least, for a bit to exist)
    goal = Var(f"goal_{a}", 0, max(len(goals) - 1, 1))
    reached = " | ".join(f"({goal.name} = {i} & {c.name} = {g})" for i, g in enumerate(goals))
    reached = f"({reached or 'FALSE'})"
    named = " | ".join(f"{goal.name}' = {i}" for i in range(len(goals))) or "FALSE"
    env_trans = [
        comment("assignable goal: kept until reached, one of the goals; unchanged unassigned"),
        comment("(goal = i names the cell " + ", ".join(map(str, goals)) + " in this order)"),
        Line(f"{assigned.name} & !{reached} -> {assigned.name}' & {goal.name}' = {goal.name}"),
        Line(f"!{assigned.name}' -> {goal.name}' = {goal.name}"),
        Line(f"{assigned.name}' -> ({named})"),
    ]
    extra_inputs: list[Var] = []
    extra_init: list[Line] = []
    free = None
    if enc.motion is Motion.HEADING and enc.heading is not None:
        free = Var(f"free_{a}", 0, FREE_STEPS)
        # per heading, the few cells that face a wall, rather than every pose that does not:
        # the same rule on the agent's poses, and a BDD built in a third of the time on a
        # 25x25 building
        facing_wall = {
            i: [cell for cell in grid.free_cells if grid.neighbour(cell, h) is None]
            for i, h in enumerate(HEADINGS)
        }
        env_trans += [
            comment("wait only while the agent faces a free cell (it restarts straight ahead)"),
            *(
                Line(
                    f"{wait.name}' & {enc.heading.name} = {i} -> "
                    f"!({' | '.join(f'{c.name} = {cell}' for cell in cells)})"
                )
                for i, cells in facing_wall.items()
                if cells
            ),
            comment(
                f"and only after {FREE_STEPS} free steps: a stopped Digit restarts straight, so "
                "waits every other step would keep it from ever turning"
            ),
            Line(f"{wait.name}' -> {free.name}' = 0"),
            *(
                Line(
                    f"!{wait.name}' & {free.name} = {i} -> {free.name}' = {min(i + 1, FREE_STEPS)}"
                )
                for i in range(FREE_STEPS + 1)
            ),
            Line(f"!{wait.name} & {wait.name}' -> {free.name} = {FREE_STEPS}"),
        ]
        extra_inputs.append(free)
        extra_init.append(Line(f"{free.name} = {FREE_STEPS}"))
    gr1 = dataclasses.replace(
        gr1,
        inputs=(*gr1.inputs, wait, assigned, goal, *extra_inputs),
        env_init=(
            *gr1.env_init,
            Line(f"!{wait.name}"),
            Line(f"!{assigned.name}"),
            Line(f"{goal.name} = 0"),
            *extra_init,
        ),
        env_trans=(*gr1.env_trans, *env_trans),
        env_liveness=(*gr1.env_liveness, Line(f"!{wait.name}")),
        sys_trans=(
            *gr1.sys_trans,
            comment("wait: stay in the cell"),
            Line(f"{wait.name}' -> {c.name}' = {c.name}"),
        ),
        sys_liveness=(*gr1.sys_liveness, Line(f"!{assigned.name} | {reached}")),
        header=(*gr1.header, "assignable: inputs wait, assigned and goal are set at run time"),
    )
    extended = dataclasses.replace(compiled, make_gr1=lambda: gr1)
    return AssignableAgent(extended, wait, assigned, goal, free, goals)
