"""The commands on run traces: plot, animate, replay and trace diff."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from teamsynth.cli.exits import reports_errors
from teamsynth.cli.options import FiniteFloatRange, output_options, path_option
from teamsynth.io import check_outputs
from teamsynth.view.terminal import consoles

#: every command here prints one line at most, so quiet silences it
_silent_option = output_options(quiet="Print nothing; the exit status tells.")


def _trace_to_file(output_help: str) -> Callable[..., Any]:
    """TRACE, and -o for the file made from it (`output_help` says what file)."""

    def decorate(command: Callable[..., Any]) -> Callable[..., Any]:
        command = path_option("-o", "--output", help=output_help)(command)
        return click.argument("trace_path", metavar="TRACE", type=click.Path())(command)

    return decorate


def _target(trace_path: str, output: str | None, suffix: str) -> Path:
    """Where the command writes: -o, else TRACE with the format's suffix; checked before
    any work, as every output path is."""
    target = Path(output) if output else Path(trace_path).with_suffix(suffix)
    check_outputs({"-o": target}, [trace_path])
    return target


@click.command()
@_trace_to_file("The picture to write, .png, .svg or .pdf (default: TRACE as .png).")
@click.option(
    "--panels",
    is_flag=True,
    help="The paper's three panels, split at the coordination events: before the "
    "violation, while resolving, after resolution.",
)
@_silent_option
@reports_errors
def plot(trace_path: str, output: str | None, panels: bool, quiet: bool, no_color: bool) -> None:
    """Draw TRACE as a picture: the grid with walls and obstacles as known at the end, each
    agent's path in its own colour with direction arrows, starts and objective cells, and
    the coordination events (discovered, waiting, assigned, resolved) numbered where they
    happened, with a legend and the event list.

    Exit status: 0 written, 2 the trace is unreadable, not a trace, has no world record,
    is not a whole run (no ticks or end line, ticks out of order, an agent unknown or
    missing, a cell off the grid, an event where nothing is hidden) or (with --panels) has
    no coordination events; the format is unknown (then nothing is written).

    Example: teamsynth plot tests/golden/door.jsonl --panels -o build/door.png
    """
    from teamsynth.view.plot import write_plot

    target = _target(trace_path, output, ".png")
    picture = write_plot(trace_path, target, panels)
    if not quiet:
        click.echo(f"{target}: {len(picture.grids)} panel{'s' * (len(picture.grids) > 1)}")


@click.command()
@_trace_to_file(
    "The animation to write, .gif, or .mp4 with ffmpeg on PATH (default: TRACE as .gif)."
)
@click.option(
    "--fps",
    type=FiniteFloatRange(min=0.5, max=50),
    default=4,
    show_default=True,
    help="Frames (ticks) per second.",
)
@_silent_option
@reports_errors
def animate(trace_path: str, output: str | None, fps: float, quiet: bool, no_color: bool) -> None:
    """Animate TRACE, one frame per tick: the agents moving, the obstacles as the team
    knows them at that tick (hidden ones dashed until discovered), the tick's events as a
    caption and each agent's goal.

    Exit status: 0 written, 2 the trace is unreadable, not a trace, has no world record or
    is not a whole run (no ticks or end line, ticks out of order, an agent unknown or
    missing, a cell off the grid, an event where nothing is hidden); the format is unknown;
    .mp4 without ffmpeg (then nothing is written).

    Example: teamsynth animate tests/golden/door.jsonl -o build/door.gif
    """
    from teamsynth.view.animate import write_animation

    target = _target(trace_path, output, ".gif")
    count = write_animation(trace_path, target, fps)
    if not quiet:
        click.echo(f"{target}: {count} frames at {fps:g} per second")


@click.command()
@_trace_to_file("The HTML file to write (default: TRACE with the suffix .html).")
@_silent_option
@reports_errors
def replay(trace_path: str, output: str | None, quiet: bool, no_color: bool) -> None:
    """Write one self-contained HTML page that replays TRACE in a browser, offline: the
    grid with the agents, their trails and the obstacles as the team knew them; play/pause,
    a tick slider and step buttons; the event list (click one to go to its tick); each
    agent's cell, goal and objective-stack depth at the current tick.

    Exit status: 0 written, 2 the file is unreadable, not a trace, has no world record or
    is not a whole run (no ticks or end line, ticks out of order, an agent unknown or
    missing, a cell off the grid, an event where nothing is hidden); then nothing is
    written.

    Example: teamsynth replay build/door.jsonl -o build/door.html
    """
    from teamsynth.view.html import replay_file

    target = _target(trace_path, output, ".html")
    trace = replay_file(trace_path, target)
    if not quiet:
        click.echo(
            f"{target}: replay of {trace.header.get('scenario', '?')}, "
            f"ticks 0-{len(trace.ticks) - 1}"
        )


@click.group()
def trace() -> None:
    """Work with run traces, the JSON Lines files `teamsynth simulate --trace` writes.

    Example: teamsynth trace diff tests/golden/door.jsonl build/door.jsonl
    """


@trace.command("diff")
@click.argument("a", type=click.Path())
@click.argument("b", type=click.Path())
@_silent_option
@reports_errors
def trace_diff(a: str, b: str, quiet: bool, no_color: bool) -> None:
    """Compare traces A and B, ignoring timing fields (names ending in _s) and the
    teamsynth version, and print a unified diff of `tick N: agent.field = value` lines.

    Exit status: 0 the same run, 1 they differ, 2 a file is unreadable, not a trace, has
    no world record or is not a whole run (no ticks or end line, ticks out of order, an
    agent unknown or missing, a cell off the grid, an event where nothing is hidden).

    Example: teamsynth trace diff tests/golden/door.jsonl build/door.jsonl
    """
    from teamsynth.runtime.replay import read_replay
    from teamsynth.runtime.trace import diff
    from teamsynth.view.terminal import render_diff

    # read as plot, animate and replay read a trace: what they refuse is refused here too
    lines = diff(read_replay(a).trace, read_replay(b).trace, (a, b))
    out, _ = consoles(no_color, quiet)
    if not quiet:
        if lines:
            render_diff(out, lines)
        else:
            out.print(f"{a} and {b} are the same run (timings and version ignored)", markup=False)
    sys.exit(1 if lines else 0)
