"""The simulate command: a scenario's run with the coordination layer, its view and its files."""

from __future__ import annotations

import dataclasses
import json
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

import click
from rich.console import Console

from teamsynth import budget
from teamsynth.budget import Budget
from teamsynth.cli.exits import reports_errors
from teamsynth.cli.options import (
    FiniteFloatRange,
    at_least,
    backend_options,
    memory_option,
    output_options,
    path_option,
    run_options,
)
from teamsynth.io import check_outputs, write_all_atomically
from teamsynth.synth.result import SynthOptions
from teamsynth.view.terminal import consoles

if TYPE_CHECKING:
    from teamsynth.runtime.executor import RunOptions
    from teamsynth.runtime.trace import Tick, Trace
    from teamsynth.runtime.world import World
    from teamsynth.scenario.model import Grid, Scenario


@click.command()
@click.argument("scenario", type=click.Path())
@run_options
@click.option(
    "--max-ticks",
    type=int,
    help="End a run that has not ended by itself after N ticks (default 10,000): a tick "
    "limit, which is not a success (exit 1).",
)
@path_option(
    "--trace",
    "trace_path",
    help="Write the run's trace (JSON Lines) here, completely or not at all.",
)
@path_option(
    "--waypoints",
    "waypoints_path",
    help="Write each agent's cell centre in metres per tick (CSV) here.",
)
@path_option(
    "--html",
    "html_path",
    help="Write a self-contained HTML replay of the run here (as `teamsynth replay`).",
)
@click.option(
    "--delay",
    type=FiniteFloatRange(min=0),
    default=0.2,
    show_default=True,
    help="Seconds each frame of the live view stays up.",
)
@click.option(
    "--json",
    "as_json",
    is_flag=True,
    help="Only the end record (outcome, ticks, syntheses, event counts) as JSON.",
)
@backend_options
@memory_option
@output_options(quiet="The plain event log even on a terminal, not the live view.")
@reports_errors
def simulate(
    scenario: str,
    cycles: int,
    steps: int | None,
    sensing_range: int,
    assign: str,
    coordination: str,
    deadlock_ticks: int,
    max_ticks: int | None,
    trace_path: str | None,
    waypoints_path: str | None,
    html_path: str | None,
    delay: float,
    as_json: bool,
    backend: str,
    synth: SynthOptions,
    memory_limit: int | None,
    quiet: bool,
    no_color: bool,
) -> None:
    """Run SCENARIO: the team patrols, discovers hidden obstacles, calls on a teammate who
    can resolve them and returns to its tasks, resynthesizing controllers as it goes.

    On a terminal a live grid view; otherwise, or with -q, one line per event. Then a
    summary. Exit status: 0 completed or the --steps limit; 1 operator needed, deadlock,
    livelock or the --max-ticks limit; 2 bad input or a tool failure (a synthesis timed out).

    Example: teamsynth simulate scenarios/door.yaml --trace build/door.jsonl
    """
    from teamsynth.runtime.executor import simulate as run_scenario
    from teamsynth.scenario.load import load_scenario
    from teamsynth.view.terminal import render_run_summary, run_summary

    options = _run_options(
        cycles, steps, sensing_range, assign, coordination, deadlock_ticks, backend, synth
    )
    if max_ticks is not None:
        at_least("--max-ticks", max_ticks, 1)
        options = dataclasses.replace(options, max_ticks=max_ticks)
    at_least("--memory-limit", memory_limit, 1)
    check_outputs(
        {"--trace": trace_path, "--waypoints": waypoints_path, "--html": html_path}, [scenario]
    )
    model = load_scenario(scenario)
    out, _ = consoles(no_color, as_json)
    # no deadline for the run (--timeout bounds each synthesis); the budget names the phase
    # of a memory error
    with (
        budget.memory_limit(memory_limit),
        Budget(phase="running the scenario").active(),
        _run_view(out, model, quiet, as_json, delay) as on_tick,
    ):
        result = run_scenario(model, options, on_tick)
    _write_run(result.trace, model.grid, scenario, trace_path, waypoints_path, html_path)
    summary = run_summary(result)
    if as_json:
        click.echo(json.dumps(summary))
    else:
        render_run_summary(out, model.name, summary)
    code = result.outcome.exit_code
    del result  # the controllers' BDDs, freed before their managers (see synthesize)
    sys.exit(code)


def _run_options(
    cycles: int,
    steps: int | None,
    sensing_range: int,
    assign: str,
    coordination: str,
    deadlock_ticks: int,
    backend: str,
    synth: SynthOptions,
) -> RunOptions:
    from teamsynth.runtime.executor import RunOptions

    for option, value, minimum in (
        ("--cycles", cycles, 1),
        ("--steps", steps, 0),
        ("--sensing-range", sensing_range, 0),
        ("--deadlock-ticks", deadlock_ticks, 1),
    ):
        at_least(option, value, minimum)
    return RunOptions(
        cycles=cycles,
        steps=steps,
        sensing_range=sensing_range,
        assign=assign,
        coordination=coordination,
        deadlock_ticks=deadlock_ticks,
        backend=backend,
        synth=synth,
    )


def _stdout_is_terminal() -> bool:
    return sys.stdout.isatty()


@contextmanager
def _run_view(
    out: Console, scenario: Scenario, quiet: bool, as_json: bool, delay: float
) -> Iterator[Callable[[Tick, World], None] | None]:
    """The on_tick callback: the live grid on a terminal, else the plain event log; none
    with --json."""
    from teamsynth.view.live import LiveView
    from teamsynth.view.terminal import EventLog

    if as_json:
        yield None
    elif not quiet and _stdout_is_terminal() and not out.is_dumb_terminal:
        with LiveView(out, delay) as view:
            yield view
    else:
        yield EventLog(out, [a.name for a in scenario.agents])


def _write_run(
    trace: Trace,
    grid: Grid,
    source: str,
    trace_path: str | None,
    waypoints_path: str | None,
    html_path: str | None,
) -> None:
    """The run's files, all of them or none (a failed or interrupted write changes none)."""
    from teamsynth.runtime.waypoints import waypoints_csv
    from teamsynth.view.html import replay_html

    render: dict[str | None, Callable[[], str]] = {
        trace_path: trace.to_jsonl,
        waypoints_path: lambda: waypoints_csv(trace, grid),
        html_path: lambda: replay_html(trace, source),
    }
    write_all_atomically({Path(p): text() for p, text in render.items() if p})
