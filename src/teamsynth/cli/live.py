"""Live mode's commands: `run --live` (the coordination layer as a service to robots) and
`robot-sim` (simulated robots and the actual world, to run it against)."""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path

import click

from teamsynth.cli.exits import EXIT_INTERRUPTED, reports_errors
from teamsynth.cli.options import (
    FiniteFloatRange,
    backend_options,
    output_options,
    path_option,
    run_options,
)
from teamsynth.cli.runs import _run_options
from teamsynth.errors import TeamsynthError
from teamsynth.io import check_outputs, write_all_atomically
from teamsynth.synth.result import SynthOptions
from teamsynth.view.terminal import consoles

TRANSPORT = click.Choice(["jsonl", "lcm"])


def _lcm_url_option(command):
    return click.option(
        "--lcm-url",
        help="The LCM URL (default udpm://239.255.76.67:7667?ttl=0, this machine only).",
    )(command)


def _end(kind: str, url: str | None, robot: bool):
    """The transport's end, or one error line saying what it needs."""
    from teamsynth.live.connect import robot_end, service_end

    try:
        return (robot_end if robot else service_end)(kind, url)
    except ImportError:
        raise TeamsynthError(
            "the lcm transport needs the lcm package: pip install 'teamsynth[live]'"
        ) from None
    except OSError as e:
        raise TeamsynthError(str(e)) from None


def _pairs(option: str, what: str, values: tuple[str, ...]) -> dict[str, float]:
    """AGENT=NUMBER values of a repeated option (`what` names the number)."""
    out = {}
    for value in values:
        name, sep, number = value.partition("=")
        try:
            out[name] = float(number)
        except ValueError:
            sep = ""
        if not sep or not name or out[name] < 0:
            raise TeamsynthError(
                f"{option} takes AGENT={what} (a number, at least 0), got '{value}'"
            )
    return out


@click.command()
@click.argument("scenario", type=click.Path())
@click.option(
    "--live",
    "transport",
    type=TRANSPORT,
    required=True,
    help="jsonl: observations on stdin, commands on stdout, one JSON object a line; "
    "lcm: LCM channels TEAMSYNTH_OBS (in) and TEAMSYNTH_CMD (out).",
)
@_lcm_url_option
@run_options(sensing="Discover a reported obstacle up to N cells away (0: when about to enter it).")
@click.option(
    "--robot-timeout",
    type=FiniteFloatRange(min=0, min_open=True),
    default=2.0,
    show_default=True,
    help="Seconds a robot may stay silent; then the run ends: operator needed, naming it.",
)
@click.option(
    "--reorder-window",
    type=FiniteFloatRange(min=0),
    default=0.003,
    show_default=True,
    help="Seconds an observation waits for earlier-stamped ones before it is applied.",
)
@path_option("--trace", "trace_path", help="Write the run's trace (JSON Lines) here.")
@click.option("--json", "as_json", is_flag=True, help="Only the end record as JSON (stderr).")
@backend_options
@output_options(quiet="No event log on stderr.")
@reports_errors
def run(
    scenario: str,
    transport: str,
    lcm_url: str | None,
    cycles: int,
    steps: int | None,
    sensing_range: int,
    assign: str,
    coordination: str,
    deadlock_ticks: int,
    robot_timeout: float,
    reorder_window: float,
    trace_path: str | None,
    as_json: bool,
    backend: str,
    synth: SynthOptions,
    quiet: bool,
    no_color: bool,
) -> None:
    """Run SCENARIO live: robots report, teamsynth's coordination layer commands.

    Each agent's next waypoint (metres, the cell's centre), its actions and holds go to its
    robot as soon as the robot reports arrival; robots advance independently. The scenario's
    hidden obstacles are not read: robots report what they sense. The README's "Connecting a
    robot" gives the message schema. The trace is simulate's, with wall-clock stamps. Exit
    status as simulate's; 130 after Ctrl-C (every robot told to hold, the trace written).

    Example: teamsynth run scenarios/door.yaml --live lcm --trace build/live.jsonl
    """
    from teamsynth.live.record import trace_jsonl
    from teamsynth.live.service import LiveOptions, LiveService
    from teamsynth.scenario.load import load_scenario
    from teamsynth.view.terminal import EventLog

    options = _run_options(
        cycles, steps, sensing_range, assign, coordination, deadlock_ticks, backend, synth
    )
    check_outputs({"--trace": trace_path}, [scenario])
    model = load_scenario(scenario)
    _, err = consoles(no_color, quiet or as_json)
    logging.basicConfig(format="teamsynth: %(message)s", level=logging.WARNING)
    live = LiveOptions(robot_timeout, reorder_window, transport, lcm_url)
    end = _end(transport, lcm_url, robot=False)
    log = EventLog(err, [a.name for a in model.agents])
    service = LiveService(model, end, options, live, on_tick=lambda tick, world: log(tick, world))
    result = service.serve()
    if trace_path:
        write_all_atomically({Path(trace_path): trace_jsonl(result.trace, service.walls)})
    record = dict(result.trace.end)
    if as_json:
        click.echo(json.dumps(record), err=True)
    else:
        pending = record.get("pending_commands", 0)
        meanwhile = (
            f" ({pending} sent while a synthesis was pending, median "
            f"{1000 * record.get('pending_latency_median_s', 0):.1f} ms)"
            if pending
            else ""
        )
        err.print(
            f"{result.outcome}: {result.message}; {record.get('commands', 0)} commands, "
            f"median latency {1000 * record.get('latency_median_s', 0):.1f} ms{meanwhile}, "
            f"{result.rejected} messages rejected",
            highlight=False,
        )
    sys.exit(result.exit_code)


@click.command("robot-sim")
@click.argument("scenario", type=click.Path())
@click.option(
    "--transport",
    type=TRANSPORT,
    default="jsonl",
    show_default=True,
    help="jsonl: commands on stdin, observations on stdout; lcm: the LCM channels.",
)
@_lcm_url_option
@click.option(
    "--speed",
    type=FiniteFloatRange(min=0, min_open=True),
    default=4.0,
    show_default=True,
    help="Cells per second of every robot not in --speed-of.",
)
@click.option(
    "--speed-of",
    multiple=True,
    metavar="AGENT=N",
    help="One robot's speed, cells per second (repeatable).",
)
@click.option(
    "--rate",
    type=FiniteFloatRange(min=0, min_open=True),
    default=20.0,
    show_default=True,
    help="Position reports per second and robot.",
)
@click.option(
    "--noise",
    type=FiniteFloatRange(min=0),
    default=0.0,
    show_default=True,
    help="Standard deviation of reported positions, metres.",
)
@click.option(
    "--drop",
    type=FiniteFloatRange(min=0, max=1),
    default=0.0,
    show_default=True,
    help="Chance that a message the robots send is lost.",
)
@click.option(
    "--delay",
    type=FiniteFloatRange(min=0),
    default=0.0,
    show_default=True,
    help="Longest random delay of a message the robots send, seconds.",
)
@click.option(
    "--action-time",
    type=FiniteFloatRange(min=0),
    default=0.0,
    show_default=True,
    help="Seconds an action (push, sense) takes.",
)
@click.option(
    "--silent",
    multiple=True,
    metavar="AGENT=S",
    help="The robot stops reporting after S seconds (repeatable; a fault to test).",
)
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of noise and faults.")
@click.option(
    "--timeout",
    type=FiniteFloatRange(min=0, min_open=True),
    help="Give up after this many seconds (exit 1).",
)
@reports_errors
def robot_sim(
    scenario: str,
    transport: str,
    lcm_url: str | None,
    speed: float,
    speed_of: tuple[str, ...],
    rate: float,
    noise: float,
    drop: float,
    delay: float,
    action_time: float,
    silent: tuple[str, ...],
    seed: int,
    timeout: float | None,
) -> None:
    """Play SCENARIO's robots and actual world for `teamsynth run --live`.

    The robots follow waypoints at their speeds, report noisy positions, sense the hidden
    obstacles within one cell, push doors and sense regions when told, and can drop or delay
    their messages. Ends when the service ends the run (exit 0), or at --timeout (exit 1).

    Example: teamsynth robot-sim scenarios/door.yaml --transport lcm --speed-of digit=2
    """
    from teamsynth.live.robot_sim import RobotSimulator, SimOptions
    from teamsynth.scenario.load import load_scenario

    model = load_scenario(scenario)
    names = {a.name for a in model.agents}
    speeds, quiet_after = _pairs("--speed-of", "N", speed_of), _pairs("--silent", "S", silent)
    for name, value in speeds.items():
        if value <= 0:
            raise TeamsynthError(f"--speed-of {name}={value:g}: a speed is more than 0")
    for name in [*speeds, *quiet_after]:
        if name not in names:
            raise TeamsynthError(f"unknown agent '{name}'; agents are: {', '.join(sorted(names))}")
    options = SimOptions(speed, speeds, rate, noise, drop, delay, action_time, quiet_after, seed)
    end = _end(transport, lcm_url, robot=True)
    try:
        outcome = RobotSimulator(model, end, options).serve(timeout)
    except KeyboardInterrupt:
        sys.exit(EXIT_INTERRUPTED)
    sys.exit(1 if outcome == "timeout" else 0)
