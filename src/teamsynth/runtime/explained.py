"""The explanation an operator-needed outcome carries (issue 12): why the blocked agent's
objective is unrealizable with what the team knows now, as `teamsynth explain` gives it
(its core, mapped to the scenario, and a sentence), and why no teammate can resolve it."""

from __future__ import annotations

from collections.abc import Mapping

from teamsynth import budget
from teamsynth.errors import SynthesisTimeout, TeamsynthError
from teamsynth.explain.explanation import ExplainOptions, explain_agent
from teamsynth.runtime.world import World
from teamsynth.scenario.model import Objective, Patrol
from teamsynth.scenario.motion import State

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
