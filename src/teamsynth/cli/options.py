"""Options that several commands share, as decorators, and the checks of their values."""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any

import click

from teamsynth import budget
from teamsynth.errors import TeamsynthError
from teamsynth.synth.result import STRATEGY_LAYERS, Semantics, StrategyLayers, SynthOptions


class FiniteFloatRange(click.FloatRange):
    """A FloatRange that also refuses nan (which passes every comparison) and infinity."""

    def convert(self, value: Any, param: Any, ctx: Any) -> Any:
        number = super().convert(value, param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number.", param, ctx)
        return number


def one_of(flag: str, choices: list[str], help: str) -> Callable[..., Any]:
    """An option taking one of `choices`, the first its default (shown in --help)."""
    return click.option(
        flag, type=click.Choice(choices), default=choices[0], show_default=True, help=help
    )


def at_least(option: str, value: int | None, minimum: int) -> None:
    """Range checks in the command, not in click, so a bad value is one `error:` line."""
    if value is not None and value < minimum:
        raise TeamsynthError(f"{option} must be at least {minimum}, got {value}")


def path_option(*names: str, help: str) -> Callable[..., Any]:
    """An option naming a file: click only takes the text, since check_outputs (or the
    reader) says what is wrong with it in one `error:` line."""
    return click.option(*names, type=click.Path(), help=help)


def output_options(
    command: Callable[..., Any] | None = None, *, quiet: str = "No progress on stderr."
) -> Callable[..., Any]:
    """--no-color and -q/--quiet; `@output_options(quiet=...)` says what quiet means."""
    if command is None:
        return functools.partial(output_options, quiet=quiet)
    command = click.option(
        "--no-color", is_flag=True, help="No colour (NO_COLOR is honoured too)."
    )(command)
    command = click.option("-q", "--quiet", is_flag=True, help=quiet)(command)
    return command


def run_options(
    command: Callable[..., Any] | None = None,
    *,
    sensing: str = "Discover a hidden obstacle up to N cells away (0: when about to enter it).",
) -> Callable[..., Any]:
    """The options of a run, simulated or live: --cycles, --steps, --sensing-range, --assign,
    --coordination, --deadlock-ticks; `sensing` says what --sensing-range discovers."""
    if command is None:
        return functools.partial(run_options, sensing=sensing)
    for option in reversed(
        (
            click.option(
                "--cycles",
                type=int,
                default=2,
                show_default=True,
                help="Patrol cycles (A then B) every patrolling agent completes; then the run "
                "ends.",
            ),
            click.option("--steps", type=int, help="End after N ticks (a step limit, exit 0)."),
            click.option("--sensing-range", type=int, default=0, show_default=True, help=sensing),
            one_of(
                "--assign",
                ["nearest", "first"],
                help="Helper choice: shortest path to a resolution state (ties by name), or "
                "the first capable agent in scenario order (Algorithm 1).",
            ),
            one_of(
                "--coordination",
                ["resynthesis", "assignable"],
                help="resynthesis: new controllers when objectives change (Algorithm 1); "
                "assignable: each spec synthesized once with wait and goal inputs the "
                "coordination layer sets (builtin backend only).",
            ),
            click.option(
                "--deadlock-ticks",
                type=int,
                default=20,
                show_default=True,
                help="Declare a deadlock after N ticks in which nothing moves or is resolved.",
            ),
        )
    ):
        command = option(command)
    return command


def semantics_option(command: Callable[..., Any]) -> Callable[..., Any]:
    return click.option(
        "--robotics-semantics",
        is_flag=True,
        help="SLUGS's --sysInitRoboticsSemantics: every state allowed by both init sections "
        "must be winning (default: every ENV_INIT input has a winning SYS_INIT output).",
    )(command)


def chosen_semantics(robotics_semantics: bool) -> Semantics:
    """The semantics --robotics-semantics chooses."""
    return Semantics.ROBOTICS if robotics_semantics else Semantics.STANDARD


def backend_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """The engine's options, handed to the command as `backend` (its name) and `synth`
    (SynthOptions with --robotics-semantics, --timeout, --slugs and the switches), so each
    command adds only what is its own (dataclasses.replace)."""

    @functools.wraps(command)
    def gathered(
        *args: Any,
        slugs_path: str | None,
        timeout: float | None,
        recycle: bool,
        reorder: bool,
        static_order: bool,
        graph: bool,
        layers: StrategyLayers | None,
        robotics_semantics: bool,
        **kwargs: Any,
    ) -> Any:
        synth = SynthOptions(
            semantics=chosen_semantics(robotics_semantics),
            recycle=recycle,
            reorder=reorder,
            static_order=static_order,
            graph=graph,
            strategy_layers=layers,
            timeout=timeout,
            slugs_path=slugs_path,
        )
        return command(*args, synth=synth, **kwargs)

    for option in reversed(
        [
            one_of(
                "--backend",
                ["builtin", "slugs"],
                help="builtin: teamsynth's engine on CUDD; slugs: an external SLUGS binary.",
            ),
            click.option(
                "--slugs",
                "slugs_path",
                type=click.Path(),
                help="The slugs binary (else $TEAMSYNTH_SLUGS, else slugs on PATH).",
            ),
            click.option(
                "--timeout",
                type=FiniteFloatRange(min=0, min_open=True),
                metavar="S",
                help="Give up after S seconds (exit 2): for synthesize the whole command, "
                "reading and parsing included; for simulate each synthesis.",
            ),
            click.option(
                "--recycle/--no-recycle",
                default=True,
                show_default=True,
                help="Warm-start inner fixpoints from the previous outer iteration (builtin).",
            ),
            click.option(
                "--reorder/--no-reorder",
                default=True,
                show_default=True,
                help="CUDD's dynamic variable reordering during the fixpoints (builtin).",
            ),
            click.option(
                "--static-order/--no-static-order",
                default=True,
                show_default=True,
                help="Start from a variable order read off the formulas (integers compared "
                "with each other interleaved; or the state the liveness conditions read "
                "above the next state) and keep the smaller, without reordering, where it "
                "makes the transition relations no bigger than 2x CUDD's (builtin).",
            ),
            click.option(
                "--graph/--no-graph",
                default=True,
                show_default=True,
                help="Solve a scenario agent without inputs (others: ignore) by graph search "
                "on its states instead of BDD fixpoints: the same strategy (builtin).",
            ),
            click.option(
                "--layers",
                type=click.Choice(STRATEGY_LAYERS),
                help="The strategy the fixpoints yield (builtin): slugs, SLUGS's own (the "
                "same automaton); attractor, a winning strategy in fewer fixpoint steps "
                "(the realizability check's route), whose moves may differ from SLUGS's. "
                "Default: slugs for an automaton (-o), attractor for a run's controllers "
                "that model teammates.",
            ),
        ]
    ):
        gathered = option(gathered)
    return semantics_option(gathered)


#: what --memory-limit's help adds about this machine (help_pages leaves it out)
MEMORY_HERE = (
    ""
    if budget.default_memory_limit_mib() is None
    else f", here {budget.default_memory_limit_mib()} MiB"
)


def memory_option(command: Callable[..., Any]) -> Callable[..., Any]:
    default = budget.default_memory_limit_mib()
    here = MEMORY_HERE
    return click.option(
        "--memory-limit",
        type=int,
        default=default,
        metavar="MIB",
        help="Stop with one error line (exit 2) once the process holds more than MIB MiB, "
        f"instead of being killed by the kernel (default: half the physical memory{here}).",
    )(command)
