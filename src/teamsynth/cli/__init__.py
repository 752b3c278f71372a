"""The `teamsynth` command line: thin commands over the library, one module per family
(synthesis, runs, traces), the exit statuses in exits.py, shared options in options.py."""

from __future__ import annotations

import click

from teamsynth import __version__
from teamsynth.cli.campaign import campaign
from teamsynth.cli.exits import Group
from teamsynth.cli.explain import explain_command
from teamsynth.cli.generate import generate
from teamsynth.cli.live import robot_sim, run
from teamsynth.cli.runs import simulate
from teamsynth.cli.synthesis import check, compile, synthesize, verify
from teamsynth.cli.traces import animate, plot, replay, trace


@click.group(cls=Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="teamsynth")
@click.option(
    "--debug", is_flag=True, help="On an internal error (exit 3), print the traceback too."
)
def main(debug: bool) -> None:
    """Correct-by-construction task planning for heterogeneous robot teams.

    Specifications are SLUGS's formats: structured slugs (.structuredslugs) or slugsin;
    scenarios (.yaml) describe a grid world and a team, compiled to one spec per agent.

    Exit status: 0 success; 1 a negative answer (unrealizable, rejected, operator needed,
    deadlock, traces differ); 2 bad input or a tool failure (timeouts included); 3 an
    internal error (a bug in teamsynth); 130 interrupted (Ctrl-C).
    """


for command in (compile, check, synthesize, verify, simulate, plot, animate, trace, replay):
    main.add_command(command)
main.add_command(explain_command, "explain")
main.add_command(generate)
main.add_command(run)
main.add_command(robot_sim)
main.add_command(campaign)
