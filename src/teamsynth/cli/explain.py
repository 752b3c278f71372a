"""`teamsynth explain`: why a spec, or a scenario agent's spec, is unrealizable."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import click

from teamsynth import budget
from teamsynth.budget import Budget
from teamsynth.cli.exits import reports_errors
from teamsynth.cli.options import (
    at_least,
    memory_option,
    output_options,
    path_option,
    semantics_option,
)
from teamsynth.errors import TeamsynthError
from teamsynth.explain.explanation import ExplainOptions, Explanation, explain, explain_agent
from teamsynth.io import check_outputs
from teamsynth.scenario.model import HiddenObstacle, Scenario
from teamsynth.scenario.paths import is_scenario_path
from teamsynth.view.terminal import consoles, progress


@click.command()
@click.argument("spec", type=click.Path())
@click.option("--agent", help="For a scenario: explain this agent only (default: every agent).")
@click.option(
    "--known",
    "known",
    multiple=True,
    metavar="CELL[:TYPE]",
    help="For a scenario: explain as if an obstacle at CELL were known (of the scenario's "
    "obstacle TYPE, else a plain obstacle); repeatable.",
)
@click.option("--checks", is_flag=True, help="Also check well-separation and vacuity.")
@click.option(
    "--all-assumptions",
    is_flag=True,
    help="List every assumption with the core instead of the ones it needs (faster).",
)
@click.option("--no-play", is_flag=True, help="Skip the environment's winning play.")
@path_option(
    "--trace",
    help="For a scenario: write the environment's winning play as a trace (JSON Lines) "
    "that replay, plot and animate read.",
)
@click.option("--timeout", type=float, help="Give up after this many seconds (exit 2).")
@click.option("--json", "as_json", is_flag=True, help="One JSON object on stdout.")
@semantics_option
@memory_option
@output_options
@reports_errors
def explain_command(
    spec: str,
    agent: str | None,
    known: tuple[str, ...],
    checks: bool,
    all_assumptions: bool,
    no_play: bool,
    trace: str | None,
    timeout: float | None,
    as_json: bool,
    robotics_semantics: bool,
    memory_limit: int | None,
    quiet: bool,
    no_color: bool,
) -> None:
    """Explain why SPEC (structured slugs or slugsin) or a SCENARIO's agents are
    unrealizable: a locally minimal core of guarantees and the assumptions it needs, each
    at its line (for a scenario, with what it came from), a sentence in the map's terms,
    and the environment's winning play.

    Exit status: 0 realizable (nothing to explain), 1 explained (unrealizable), 2 bad input.

    Example: teamsynth explain tests/scenarios/corridor.yaml --agent west
    """
    scenario_input = is_scenario_path(spec)
    if not scenario_input and (agent or known or trace):
        raise click.UsageError("--agent, --known and --trace take a scenario (.yaml)")
    check_outputs({"--trace": trace}, [spec])
    at_least("--memory-limit", memory_limit, 1)
    options = ExplainOptions(robotics_semantics, not all_assumptions, not no_play, checks)
    out, err = consoles(no_color, quiet or as_json)
    with (
        budget.memory_limit(memory_limit),
        progress(err, f"explaining {Path(spec).name}") as bar,
        Budget(timeout, bar.update).active(),
    ):
        if scenario_input:
            scenario, explanations = _explain_scenario(spec, agent, known, options)
        else:
            from teamsynth.explain.sources import spec_subject

            scenario, explanations = None, [explain(spec_subject(spec), options)]
    if trace is not None:
        _write_play(Path(trace), scenario, explanations)
    if as_json:
        data: dict[str, Any] = {"explanations": [e.to_json() for e in explanations]}
        if scenario is not None:
            data = {"scenario": scenario.name, **data}
        click.echo(json.dumps(data))
    else:
        from teamsynth.view.explanation import render_explanation

        for e in explanations:
            render_explanation(out, e)
    sys.exit(1 if any(not e.realizable for e in explanations) else 0)


def _explain_scenario(
    path: str, agent: str | None, known: tuple[str, ...], options: ExplainOptions
) -> tuple[Scenario, list[Explanation]]:
    from teamsynth.scenario.load import load_scenario

    scenario = load_scenario(path)
    names = [a.name for a in scenario.agents]
    if agent is not None and agent not in names:
        raise TeamsynthError(f"unknown agent '{agent}'; agents are: {', '.join(names)}")
    obstacles = [_known(scenario, k) for k in known]
    chosen = [agent] if agent is not None else names
    return scenario, [
        explain_agent(scenario, name, known=obstacles, options=options) for name in chosen
    ]


def _known(scenario: Scenario, text: str) -> int | HiddenObstacle:
    """A --known value: CELL or CELL:TYPE, the cell free and the type the scenario's."""
    cell_text, _, kind = text.partition(":")
    try:
        cell = int(cell_text)
    except ValueError:
        raise TeamsynthError(f"--known {text}: expected CELL or CELL:TYPE, e.g. 47:door") from None
    if not scenario.grid.free(cell):
        raise TeamsynthError(f"--known {text}: cell {cell} is not a free cell of the map")
    if not kind:
        return cell
    types = [t.name for t in scenario.obstacle_types]
    if kind not in types:
        valid = ", ".join(types) or "none"
        raise TeamsynthError(f"--known {text}: unknown obstacle type '{kind}'; types are: {valid}")
    return HiddenObstacle(cell, kind)


def _write_play(path: Path, scenario: Scenario | None, explanations: list[Explanation]) -> None:
    from teamsynth.runtime.explained import play_trace
    from teamsynth.runtime.trace import write_trace

    played = [
        e for e in explanations if e.play is not None and e.play.inputs and e.subject.compiled
    ]
    if scenario is None or not played:
        raise TeamsynthError(
            "--trace: no unrealizable agent with a play to draw (realizable, --no-play, "
            "or the environment wins before the first step)"
        )
    write_trace(path, play_trace(scenario, played[0]))
