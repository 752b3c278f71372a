"""One campaign run, in its own process: `python -m teamsynth.campaign.worker TASK_JSON`.

Builds the scenario (generated from its parameters, or read from its file), sets every
agent's teammate model when the run says, simulates it under the run's memory limit and
prints one JSON object: what the scenario is, how the run ended and what happened in it.
Its BDD managers live and die in this process; the parent gets plain numbers and names.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time
from typing import Any

from teamsynth import budget
from teamsynth.campaign.tasks import Task, family_of
from teamsynth.errors import MemoryLimitExceeded, SynthesisTimeout, TeamsynthError
from teamsynth.scenario.model import Motion, Scenario


def scenario_of(task: Task) -> Scenario:
    """The task's scenario, with the run's teammate model for every agent if it sets one."""
    from teamsynth.scenario.generate import generated
    from teamsynth.scenario.load import load_scenario

    if "family" in task.scenario:
        try:
            _, scenario = generated(family_of(task.scenario["family"]))
        except ValueError as e:
            raise TeamsynthError(str(e)) from e
    else:
        scenario = load_scenario(task.scenario["file"])
    others = task.settings.get("others")
    if others is None:
        return scenario
    agents = tuple(dataclasses.replace(a, others=others, teammates=()) for a in scenario.agents)
    return dataclasses.replace(scenario, agents=agents)


def facts(scenario: Scenario) -> dict[str, Any]:
    """The scenario's shape, for grouping results whatever made it."""
    return {
        "scenario": scenario.name,
        "rows": scenario.grid.rows,
        "cols": scenario.grid.cols,
        "agents": len(scenario.agents),
        "fliers": sum(a.motion is Motion.OMNI for a in scenario.agents),
        "walkers": sum(a.motion is Motion.HEADING for a in scenario.agents),
        "hidden": len(scenario.hidden),
    }


def run(task: Task) -> dict[str, Any]:
    """The run's record (outcome, reason, counts, synthesis times, facts of the scenario)."""
    from teamsynth.runtime.executor import RunOptions, simulate

    start = time.perf_counter()
    record: dict[str, Any] = {}
    s = task.settings
    options = RunOptions(
        cycles=s["cycles"],
        sensing_range=s["sensing_range"],
        assign=s["assign"],
        coordination=s["coordination"],
        deadlock_ticks=s["deadlock_ticks"],
        max_ticks=s["max_ticks"],
    )
    try:
        with budget.memory_limit(task.limits.memory_mib), budget.Budget(phase="running").active():
            scenario = scenario_of(task)
            record.update(facts(scenario))
            ready = time.perf_counter()
            result = simulate(scenario, options)
    except TeamsynthError as e:
        outcome = {SynthesisTimeout: "timeout", MemoryLimitExceeded: "memory limit"}.get(
            type(e), "error"
        )
        record.update(outcome=outcome, reason=str(e), run_s=time.perf_counter() - start)
        return record
    record.update(trace_record(result.trace))
    record.update(
        outcome=result.outcome.value,
        success=result.outcome.exit_code == 0,
        reason=result.message,
        setup_s=ready - start,
        run_s=time.perf_counter() - start,
    )
    return record


def trace_record(trace: Any) -> dict[str, Any]:
    """Counts and times read off the run's trace events (the interface that stays put)."""
    times: list[float] = []
    firsts: list[float] = []
    resynthesis: list[float] = []
    seen: set[str] = set()
    for _, e in trace.events("synthesis"):
        times.append(e.time_s)
        (resynthesis if e.agent in seen else firsts).append(e.time_s)
        seen.add(e.agent)
    helpers = [f"{e.agent}@{e.cell}" for _, e in trace.events("helper_assigned")]
    return {
        "ticks": trace.end.get("ticks", len(trace.ticks)),
        "syntheses": len(times),
        "synthesis_times": times,
        "first_synthesis_times": firsts,
        "resynthesis_times": resynthesis,
        "synthesis_s": sum(times),
        "helpers": helpers,
        "help_requests": len(trace.events("help_requested")),
        "discovered": len(trace.events("discovered")),
        "resolved": len(trace.events("resolved")),
    }


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    task = Task.from_json(args[0])
    sys.stdout.write(json.dumps(run(task)) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
