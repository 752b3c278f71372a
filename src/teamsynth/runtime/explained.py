"""Explanations in a run's terms (issue 12): the one an operator-needed outcome carries (why
the blocked agent's objective is unrealizable with what the team knows now, as `teamsynth
explain` gives it, and why no teammate can resolve it), and the environment's winning play
as a run's trace, which replay, plot and animate read."""

from __future__ import annotations

from collections.abc import Mapping

from teamsynth import __version__, budget
from teamsynth.errors import InvariantViolation, SynthesisTimeout, TeamsynthError
from teamsynth.explain.explanation import ExplainOptions, Explanation, explain_agent
from teamsynth.runtime.trace import AgentSnapshot, Tick, Trace, world_record
from teamsynth.runtime.world import World
from teamsynth.scenario.model import Objective, Patrol, Scenario
from teamsynth.scenario.motion import Pose, State

#: an explanation is worth a few seconds at the end of a run, not minutes: past this, the
#: outcome goes without one
EXPLAIN_S = 30.0


def blocked_explanation(
    world: World,
    name: str,
    objective: Objective,
    state: State,
    scout: bool,
    others: Mapping[str, State],
    other_objectives: Mapping[str, Objective],
    why_no_teammate: str,
) -> dict[str, object] | None:
    """The explanation as data (the `explain --json` schema, plus `why_no_teammate`), or
    None where there is none to give: the objective is realizable after all (the agent is
    only stuck where it stands), the spec cannot be made, or it took too long."""
    scout = scout and isinstance(objective, Patrol)
    limits = budget.current().within(EXPLAIN_S)
    try:
        with limits.active():
            e = explain_agent(
                world.scenario, name, objective, world.known(), state, scout,
                others=others, other_objectives=other_objectives,
                options=ExplainOptions(play=False),
            )  # fmt: skip
    except (SynthesisTimeout, TeamsynthError):
        return None
    if e.realizable:
        return None
    return {**e.to_json(), "why_no_teammate": why_no_teammate}


def play_trace(scenario: Scenario, e: Explanation) -> Trace:
    """The environment's winning play as a run's trace: the explained agent moves as the
    system, the teammates its spec models as the environment (goal "environment"); agents
    it does not model stand at their starts. The end record holds the explanation."""
    compiled, play = e.subject.compiled, e.play
    if compiled is None or play is None:
        raise InvariantViolation("an explanation with a play, of a scenario agent")
    enc = compiled.encoding
    top = enc.cell.bounds[1]
    ticks = []
    where = {a.name: a.start for a in scenario.agents}
    for t, (env, system) in enumerate(zip(play.inputs, play.outputs, strict=True)):
        agents = {}
        for a in scenario.agents:
            if a.name == compiled.agent:
                state = enc.state(system)
                heading = state.heading.value if isinstance(state, Pose) else None
                cell = state.cell if isinstance(state, Pose) else state
                agents[a.name] = AgentSnapshot(cell, heading, compiled.objective.describe(), 0)
                continue
            var = dict(enc.other_cells).get(a.name)
            value = None if var is None else env.get(var.name)
            if isinstance(value, int) and not isinstance(value, bool) and value <= top:
                where[a.name] = value  # else out of sight (a belief value): where last seen
            role = "environment" if var is not None else "not modelled"
            heading = a.heading.value if a.heading is not None else None
            agents[a.name] = AgentSnapshot(where[a.name], heading, role, 0)
        ticks.append(Tick(t, agents))
    header = {
        "type": "header",
        "scenario": scenario.name,
        "teamsynth": __version__,
        "backend": "builtin",
        "agents": [a.name for a in scenario.agents],
        "options": {"explain": compiled.agent},
        "world": world_record(scenario),
    }
    end = {
        "type": "end",
        "outcome": "unrealizable",
        "message": e.sentence or "",
        "ticks": len(ticks) - 1,
        "loop_from": play.loop_from,
        "explanation": e.to_json(),
    }
    return Trace(header, tuple(ticks), end)
