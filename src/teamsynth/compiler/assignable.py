"""The assignable variant of an agent's spec: synthesized once, steered by inputs.

The paper's alternative to resynthesis: the coordination layer sets inputs instead of
changing the specification. On top of the agent's own spec (`compile_agent`):

- `wait_<a>` (input): while true the agent stays in its cell (Digit stops). The environment
  must release it again (ENV_LIVENESS `!wait`), and for the heading model may only hold an
  agent that faces a free cell, since a stopped Digit can only restart straight ahead.
- `assigned_<a>`, `goal_<a>` (inputs): a runtime-assignable goal location, a liveness
  guarantee `[]<> (!assigned | cell = goal)`. Once assigned, the assignment stays until the
  agent reaches the goal (ENV_TRANS), and a goal is a free cell; unassigned, `goal` keeps its
  value, so it adds no successors.

The spec is written as text for any backend; for an agent with no other inputs the builtin
engine solves the same game on explicit states instead (`synth/assignable_graph.py`), with
the fixpoints' winning set and moves, in a fraction of their time.

Limits (the README says them too): the spec never learns obstacles. A door is no obstacle to
the agents that can open it and the others are held by `wait` until it is open; but a region
sensed not traversable stays unknown to a spec synthesized before it: the runtime's safe
action replanning turns the agent away each time its strategy heads there, which is enough
on the scouting map and not on the chain map (the run ends in a livelock).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

from teamsynth.compiler.compile import CompiledAgent, compile_agent
from teamsynth.compiler.gr1 import Line, Var, comment
from teamsynth.scenario.model import Motion, Scenario
from teamsynth.scenario.motion import HEADINGS, cell_of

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

    def next_inputs(
        self, current: Mapping[str, int | bool], wait: bool, goal: int | None
    ) -> dict[str, int | bool]:
        """The next values of the inputs for a request to hold the agent (`wait`) or send it
        to `goal`, made to obey the environment assumptions: an assignment stays until its
        goal is reached; a heading agent is held only facing a free cell and after
        FREE_STEPS free steps. `current` holds every variable's current value."""
        enc, grid = self.compiled.encoding, self.compiled.grid
        cell = int(current[enc.cell.name])
        if current[self.assigned.name] and cell != current[self.goal.name]:
            goal = int(current[self.goal.name])  # kept until reached
        if wait and self.free is not None and enc.heading is not None:
            facing = grid.neighbour(cell, HEADINGS[int(current[enc.heading.name])])
            rested = current[self.wait.name] or current[self.free.name] == FREE_STEPS
            wait = facing is not None and bool(rested)
        values: dict[str, int | bool] = {
            self.wait.name: wait,
            self.assigned.name: goal is not None,
            self.goal.name: int(current[self.goal.name]) if goal is None else goal,
        }
        if self.free is not None:
            count = int(current[self.free.name])
            values[self.free.name] = 0 if wait else min(count + 1, FREE_STEPS)
        return values


def compile_assignable(scenario: Scenario, agent_name: str) -> AssignableAgent:
    """The agent's own spec with the wait and goal inputs (see the module docstring)."""
    # a stay or a finished visit must not trap the agent where a goal can be assigned
    compiled = compile_agent(scenario, agent_name, settle=False)
    enc, gr1, grid = compiled.encoding, compiled.gr1, scenario.grid
    a, c = agent_name, enc.cell
    wait, assigned = Var(f"wait_{a}"), Var(f"assigned_{a}")
    goal = Var(f"goal_{a}", c.low, c.high)
    here = cell_of(compiled.start)
    low, high = c.bounds
    walls = [w for w in range(low, high + 1) if w in grid.walls]
    env_trans = [
        comment("assignable goal: kept until reached, always a free cell; unchanged unassigned"),
        Line(
            f"{assigned.name} & !({c.name} = {goal.name}) -> {assigned.name}' & "
            f"{goal.name}' = {goal.name}"
        ),
        Line(f"!{assigned.name}' -> {goal.name}' = {goal.name}"),
        *(Line(f"!({goal.name}' = {w})") for w in walls),
    ]
    extra_inputs: list[Var] = []
    extra_init: list[Line] = []
    free = None
    if enc.motion is Motion.HEADING and enc.heading is not None:
        free = Var(f"free_{a}", 0, FREE_STEPS)
        facing_free = [
            f"({c.name} = {cell} & {enc.heading.name} = {HEADINGS.index(h)})"
            for cell in grid.free_cells
            for h in HEADINGS
            if grid.neighbour(cell, h) is not None
        ]
        env_trans += [
            comment("wait only while the agent faces a free cell (it restarts straight ahead)"),
            Line(f"{wait.name}' -> ({' | '.join(facing_free)})"),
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
            Line(f"{goal.name} = {here}"),
            *extra_init,
        ),
        env_trans=(*gr1.env_trans, *env_trans),
        env_liveness=(*gr1.env_liveness, Line(f"!{wait.name}")),
        sys_trans=(
            *gr1.sys_trans,
            comment("wait: stay in the cell"),
            Line(f"{wait.name}' -> {c.name}' = {c.name}"),
        ),
        sys_liveness=(*gr1.sys_liveness, Line(f"!{assigned.name} | {c.name} = {goal.name}")),
        header=(*gr1.header, "assignable: inputs wait, assigned and goal are set at run time"),
    )
    extended = dataclasses.replace(compiled, make_gr1=lambda: gr1)
    return AssignableAgent(extended, wait, assigned, goal, free)
