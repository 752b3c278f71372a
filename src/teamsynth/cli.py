"""The `teamsynth` command line: thin commands over the library."""

from __future__ import annotations

import atexit
import dataclasses
import functools
import gc
import json
import math
import sys
import traceback
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, cast

import click

from teamsynth import __version__, budget
from teamsynth.budget import Budget
from teamsynth.errors import Location, TeamsynthError
from teamsynth.io import check_outputs, folder_atomically, write_all_atomically, write_atomically
from teamsynth.scenario.paths import is_scenario_path
from teamsynth.slugs.nogc import cyclic_gc_paused
from teamsynth.synth.result import Semantics, SynthOptions, SynthResult
from teamsynth.view.terminal import (
    consoles,
    progress,
    render_result,
    render_team,
)

# At exit, the interpreter's last collections would scan every object still alive (the parse
# trees of a 5 MB spec: a second, which a --timeout must not add); frozen, they are skipped,
# and the operating system takes the memory back anyway.
atexit.register(gc.freeze)


#: exit status of a run stopped by SIGINT (Ctrl-C), as shells report it: 128 + 2
EXIT_INTERRUPTED = 130
#: exit status of an unexpected exception: a bug in teamsynth, not in what the user gave it
EXIT_BUG = 3
_PACKAGE = Path(__file__).resolve().parent


def reports_errors(command: Callable[..., Any]) -> Callable[..., Any]:
    """The one place an exception becomes an exit code and at most one stderr line: a
    TeamsynthError its own (2 unless it says so), RecursionError and MemoryError a tool
    failure (2), Ctrl-C 130 and silence, anything else a bug (3, traceback under --debug).
    Click's own exceptions (usage errors, --help) pass through to click."""

    @functools.wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return command(*args, **kwargs)
        except (click.ClickException, click.exceptions.Exit, click.Abort, SystemExit):
            raise
        except BaseException as e:  # noqa: B036 -- Ctrl-C too, which is not an Exception
            code = _exit_code(e)
        # exit outside the handler: SystemExit must not drag e's traceback (frames holding
        # BDDs) along as its __context__, where a collected cycle frees the manager too early
        sys.exit(code)

    return wrapper


def _exit_code(e: BaseException) -> int:
    """Say what went wrong on stderr, in one line; the exit code for it."""
    if isinstance(e, KeyboardInterrupt):
        return EXIT_INTERRUPTED
    if isinstance(e, RecursionError):
        limit = sys.getrecursionlimit()
        e = TeamsynthError(f"input nested too deeply (beyond Python's recursion limit, {limit})")
    elif isinstance(e, MemoryError):
        e = budget.memory_exceeded()
    if isinstance(e, TeamsynthError) and e.exit_code != EXIT_BUG:
        click.echo(f"error: {e}", err=True)
        return e.exit_code
    # a bug: an unexpected exception, or an invariant of ours that failed (InvariantViolation)
    if _debugging():
        traceback.print_exception(e, file=sys.stderr)
    click.echo(
        f"error: internal error, a bug in teamsynth: {_where(e)}; please report it "
        "with the command line, and its output with `teamsynth --debug`, to the "
        "teamsynth issue tracker",
        err=True,
    )
    return EXIT_BUG


def _where(e: BaseException) -> str:
    """`Type: message at teamsynth/FILE:LINE in FUNCTION`, the innermost frame of our own."""
    what = f"{type(e).__name__}: {e}" if str(e) else type(e).__name__
    ours = [
        f
        for f in traceback.extract_tb(e.__traceback__)
        if Path(f.filename).resolve().is_relative_to(_PACKAGE)
    ]
    if not ours:
        return what
    f = ours[-1]
    file = Path(f.filename).resolve().relative_to(_PACKAGE.parent).as_posix()
    return f"{what} at {file}:{f.lineno} in {f.name}"


def _debugging() -> bool:
    ctx = click.get_current_context(silent=True)
    return bool(ctx and ctx.find_root().params.get("debug"))


class FiniteFloatRange(click.FloatRange):
    """A FloatRange that also refuses nan (which passes every comparison) and infinity."""

    def convert(self, value: Any, param: Any, ctx: Any) -> Any:
        number = super().convert(value, param, ctx)
        if not math.isfinite(number):
            self.fail(f"{value!r} is not a finite number.", param, ctx)
        return number


class Group(click.Group):
    """Ctrl-C or a bug outside any command (while click parses, say) is reported as inside."""

    def invoke(self, ctx: click.Context) -> Any:
        return reports_errors(super().invoke)(ctx)


def without_cyclic_gc(command: Callable[..., Any]) -> Callable[..., Any]:
    """The cyclic collector paused for a one-shot command, outside `reports_errors`.

    A spec's millions of acyclic nodes are never worth a collection: the first pass after a
    20 MB parse costs 4 s that a --timeout would miss. Outside the error handler, so that a
    timeout's traceback (holding the whole parse) is dropped before collection resumes.
    """

    @functools.wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        with cyclic_gc_paused():
            return command(*args, **kwargs)

    return wrapper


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


def semantics_option(command: Callable[..., Any]) -> Callable[..., Any]:
    return click.option(
        "--robotics-semantics",
        is_flag=True,
        help="SLUGS's --sysInitRoboticsSemantics: every state allowed by both init sections "
        "must be winning (default: every ENV_INIT input has a winning SYS_INIT output).",
    )(command)


def backend_options(command: Callable[..., Any]) -> Callable[..., Any]:
    for option in reversed(
        [
            click.option(
                "--backend",
                type=click.Choice(["builtin", "slugs"]),
                default="builtin",
                show_default=True,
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
                "with each other interleaved) and keep it, without reordering, where it "
                "makes the transition relations no bigger than 1.5x CUDD's (builtin).",
            ),
            click.option(
                "--graph/--no-graph",
                default=True,
                show_default=True,
                help="Solve a scenario agent without inputs (others: ignore) by graph search "
                "on its states instead of BDD fixpoints: the same strategy (builtin).",
            ),
        ]
    ):
        command = option(command)
    return semantics_option(command)


#: what --memory-limit's help adds about this machine (help_pages leaves it out)
_MEMORY_HERE = (
    ""
    if budget.default_memory_limit_mib() is None
    else f", here {budget.default_memory_limit_mib()} MiB"
)


def memory_option(command: Callable[..., Any]) -> Callable[..., Any]:
    default = budget.default_memory_limit_mib()
    here = _MEMORY_HERE
    return click.option(
        "--memory-limit",
        type=int,
        default=default,
        metavar="MIB",
        help="Stop with one error line (exit 2) once the process holds more than MIB MiB, "
        f"instead of being killed by the kernel (default: half the physical memory{here}).",
    )(command)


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


@main.command()
@click.argument("spec", type=click.Path())
@click.option(
    "-o",
    "--output",
    type=click.Path(),
    help="Write slugsin here (for a scenario: a folder, one structured-slugs file per agent).",
)
@reports_errors
def compile(spec: str, output: str | None) -> None:
    """Translate structured slugs into slugsin (integers to bits, infix to prefix), or a
    scenario into one structured-slugs spec per agent.

    Example: teamsynth compile examples/corridor.structuredslugs -o corridor.slugsin
    """
    if is_scenario_path(spec):
        from teamsynth.scenario.load import load_scenario
        from teamsynth.synth.team import compile_team

        if output is None:
            raise click.UsageError("a scenario compiles to one file per agent: give -o FOLDER")
        check_outputs({}, [spec], folders={"-o": output})
        specs = compile_team(load_scenario(spec))
        write_all_atomically(
            {Path(output) / f"{agent}.structuredslugs": text for agent, text in specs.items()}
        )
        return
    from teamsynth.slugs.structured import read_structured

    check_outputs({"-o": output}, [spec])
    text = read_structured(spec)
    if output:
        write_atomically(Path(output), text)
    else:
        click.echo(text, nl=False)


@main.command()
@click.argument("scenario", type=click.Path())
@reports_errors
def check(scenario: str) -> None:
    """Validate SCENARIO and print its warnings (e.g. an obstacle no agent can resolve).

    Exit status: 0 valid (warnings or not), 2 invalid.

    Example: teamsynth check scenarios/door.yaml
    """
    from teamsynth.scenario.load import load_scenario
    from teamsynth.scenario.validate import check_scenario

    warnings = check_scenario(load_scenario(scenario))
    for w in warnings:
        click.echo(f"warning: {w}", err=True)
    click.echo(f"{scenario}: valid ({len(warnings)} warnings)")


@main.command()
@click.argument("spec", type=click.Path())
@click.option("-o", "--output", type=click.Path(), help="Write the strategy (JSON) here.")
@click.option(
    "--counterstrategy",
    type=click.Path(),
    help="If unrealizable, write the environment's winning strategy (JSON) here.",
)
@click.option(
    "--check-only",
    is_flag=True,
    help="Decide realizability only; skip building the explicit strategy.",
)
@click.option("--json", "as_json", is_flag=True, help="One JSON object on stdout.")
@backend_options
@memory_option
@output_options
@without_cyclic_gc
@reports_errors
def synthesize(
    spec: str,
    output: str | None,
    counterstrategy: str | None,
    check_only: bool,
    as_json: bool,
    backend: str,
    slugs_path: str | None,
    timeout: float | None,
    recycle: bool,
    reorder: bool,
    static_order: bool,
    graph: bool,
    robotics_semantics: bool,
    memory_limit: int | None,
    quiet: bool,
    no_color: bool,
) -> None:
    """Decide realizability of SPEC and, with -o, write its strategy. For a scenario
    (.yaml), synthesize every agent and write its .structuredslugs, .slugsin and .json into
    the folder -o (default build/<scenario name>), replacing an earlier run's files there.

    Exit status: 0 realizable (every agent), 1 unrealizable, 2 bad input or tool failure.

    Example: teamsynth synthesize examples/corridor.structuredslugs -o corridor.json
    """
    if check_only and output and not is_scenario_path(spec):
        raise click.UsageError("--check-only builds no strategy to write with -o")
    if counterstrategy and is_scenario_path(spec):
        raise click.UsageError("--counterstrategy takes a single spec, not a scenario")
    _at_least("--memory-limit", memory_limit, 1)
    out, err = consoles(no_color, quiet or as_json)
    options = SynthOptions(
        semantics=Semantics.ROBOTICS if robotics_semantics else Semantics.STANDARD,
        explicit=not check_only,
        counterstrategy=counterstrategy is not None,
        recycle=recycle,
        reorder=reorder,
        static_order=static_order,
        graph=graph,
        timeout=timeout,
        slugs_path=slugs_path,
    )
    with budget.memory_limit(memory_limit):
        if is_scenario_path(spec):
            code = _synthesize_scenario(spec, options, backend, output, as_json, out, err)
        else:
            code = _synthesize_spec(
                spec, options, backend, output, counterstrategy, as_json, out, err
            )
    # the result's BDDs were freed on return, Functions before their manager; left in this
    # frame, SystemExit's traceback keeps them alive and a later cyclic collection may free
    # the manager first
    sys.exit(code)


def _synthesize_spec(spec, options, backend, output, counterstrategy, as_json, out, err) -> int:
    from teamsynth.synth.run import synthesize_file

    check_outputs({"-o": output, "--counterstrategy": counterstrategy}, [spec])
    with progress(err, f"synthesizing {Path(spec).name}") as bar:
        result, summary = synthesize_file(
            spec, options, backend, output, counterstrategy, bar.update
        )
    if as_json:
        click.echo(json.dumps(summary))
    else:
        render_result(out, summary)
    _report_failure(spec, result)
    return result.verdict.exit_code


def _synthesize_scenario(spec, options, backend, output, as_json, out, err) -> int:
    from teamsynth.scenario.load import load_scenario
    from teamsynth.synth.team import synthesize_team

    check_outputs({}, [spec], folders={"-o": output})
    with progress(err, "synthesizing") as bar, Budget(options.timeout, bar.update).active():
        # the timeout counts from here, for the whole team (as for a single spec)
        scenario = load_scenario(spec)
        bar.title = f"synthesizing {scenario.name}"
        out_dir = Path(output) if output else Path("build") / scenario.name
        if output is None:
            check_outputs({}, [spec], folders={"-o": out_dir})
        # a second run replaces the first one's files, a stale strategy included
        own = [
            f"{a.name}{suffix}"
            for a in scenario.agents
            for suffix in (".structuredslugs", ".slugsin", ".json")
        ]
        with folder_atomically(out_dir, own) as staging:
            outcomes = synthesize_team(scenario, staging, options, backend, bar.update)
    rows = [
        {
            "agent": o.agent,
            **o.result.summary(str(out_dir / o.files[0].name)),
            "seconds": round(o.seconds, 4),
            "files": [str(out_dir / f.name) for f in o.files],
        }
        for o in outcomes
    ]
    if as_json:
        click.echo(json.dumps({"scenario": scenario.name, "agents": rows}))
    else:
        render_team(out, scenario.name, rows, out_dir)
    for o in outcomes:
        _report_failure(f"{spec} ({o.agent})", o.result)
    return max(o.result.verdict.exit_code for o in outcomes)


def _report_failure(source: str, result: SynthResult) -> None:
    """A backend that could not decide (timed out, failed, unsupported) is an error, said
    on stderr too: the stdout table may go to a file nobody reads."""
    if result.verdict.exit_code == 2:
        click.echo(f"error: {source}: {result.verdict.value}: {result.message}", err=True)


@main.command()
@click.argument("spec", type=click.Path())
@click.argument("automaton", type=click.Path())
@semantics_option
@click.option("--json", "as_json", is_flag=True, help="The report as one JSON object on stdout.")
@reports_errors
def verify(spec: str, automaton: str, robotics_semantics: bool, as_json: bool) -> None:
    """Check AUTOMATON (SLUGS's or teamsynth's JSON) against SPEC without the engine.

    Checks initial nodes, SYS_TRANS on every transition, a successor for every input
    ENV_TRANS allows, and that no reachable cycle meets every assumption but misses a
    guarantee. Exit status: 0 accepted, 1 rejected, 2 bad input.

    Example: teamsynth verify examples/corridor.structuredslugs corridor.json
    """
    from teamsynth.slugs.automaton import read_automaton
    from teamsynth.slugs.load import load_spec
    from teamsynth.synth.verify import verify as check_automaton

    a = read_automaton(automaton)
    declared = a.meta.get("semantics")
    if robotics_semantics:
        semantics = Semantics.ROBOTICS
    elif declared in {s.value for s in Semantics}:
        semantics = Semantics(declared)
    else:
        semantics = Semantics.STANDARD
    report = check_automaton(load_spec(spec), a, semantics)
    if as_json:
        click.echo(
            json.dumps(
                {
                    "ok": report.ok,
                    "semantics": semantics.value,
                    "problems": [str(p) for p in report.problems],
                }
            )
        )
    elif report.ok:
        click.echo(f"{automaton}: accepted ({len(a.nodes)} nodes, {semantics.value} semantics)")
    else:
        for p in report.problems:
            click.echo(f"{Location(automaton)}: {p}", err=True)
        click.echo(f"{automaton}: rejected ({len(report.problems)} problems)", err=True)
    sys.exit(0 if report.ok else 1)


def _at_least(option: str, value: int | None, minimum: int) -> None:
    """Range checks in the command, not in click, so a bad value is one `error:` line."""
    if value is not None and value < minimum:
        raise TeamsynthError(f"{option} must be at least {minimum}, got {value}")


def _stdout_is_terminal() -> bool:
    return sys.stdout.isatty()


def _run_options(
    cycles,
    steps,
    sensing_range,
    assign,
    coordination,
    deadlock_ticks,
    backend,
    slugs_path,
    timeout,
    recycle,
    reorder,
    static_order,
    graph,
    robotics_semantics,
):
    from teamsynth.runtime.executor import RunOptions

    for option, value, minimum in (
        ("--cycles", cycles, 1),
        ("--steps", steps, 0),
        ("--sensing-range", sensing_range, 0),
        ("--deadlock-ticks", deadlock_ticks, 1),
    ):
        _at_least(option, value, minimum)
    synth = SynthOptions(
        semantics=Semantics.ROBOTICS if robotics_semantics else Semantics.STANDARD,
        recycle=recycle,
        reorder=reorder,
        static_order=static_order,
        graph=graph,
        timeout=timeout,
        slugs_path=slugs_path,
    )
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


@contextmanager
def _run_view(out, scenario, quiet: bool, as_json: bool, delay: float):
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


@main.command()
@click.argument("scenario", type=click.Path())
@click.option(
    "--cycles",
    type=int,
    default=2,
    show_default=True,
    help="Patrol cycles (A then B) every patrolling agent completes; then the run ends.",
)
@click.option("--steps", type=int, help="End after N ticks (a step limit, exit 0).")
@click.option(
    "--sensing-range",
    type=int,
    default=0,
    show_default=True,
    help="Discover a hidden obstacle up to N cells away (0: when about to enter it).",
)
@click.option(
    "--assign",
    type=click.Choice(["nearest", "first"]),
    default="nearest",
    show_default=True,
    help="Helper choice: shortest path to a resolution state (ties by name), or the "
    "first capable agent in scenario order (Algorithm 1).",
)
@click.option(
    "--coordination",
    type=click.Choice(["resynthesis", "assignable"]),
    default="resynthesis",
    show_default=True,
    help="resynthesis: new controllers when objectives change (Algorithm 1); "
    "assignable: each spec synthesized once with wait and goal inputs the "
    "coordination layer sets (builtin backend only).",
)
@click.option(
    "--deadlock-ticks",
    type=int,
    default=20,
    show_default=True,
    help="Declare a deadlock after N ticks in which nothing moves or is resolved.",
)
@click.option(
    "--max-ticks",
    type=int,
    help="End a run that has not ended by itself after N ticks (default 10,000): a tick "
    "limit, which is not a success (exit 1).",
)
@click.option(
    "--trace",
    "trace_path",
    type=click.Path(),
    help="Write the run's trace (JSON Lines) here, completely or not at all.",
)
@click.option(
    "--waypoints",
    "waypoints_path",
    type=click.Path(),
    help="Write each agent's cell centre in metres per tick (CSV) here.",
)
@click.option(
    "--html",
    "html_path",
    type=click.Path(),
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
    slugs_path: str | None,
    timeout: float | None,
    recycle: bool,
    reorder: bool,
    static_order: bool,
    graph: bool,
    robotics_semantics: bool,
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
        cycles,
        steps,
        sensing_range,
        assign,
        coordination,
        deadlock_ticks,
        backend,
        slugs_path,
        timeout,
        recycle,
        reorder,
        static_order,
        graph,
        robotics_semantics,
    )
    if max_ticks is not None:
        _at_least("--max-ticks", max_ticks, 1)
        options = dataclasses.replace(options, max_ticks=max_ticks)
    _at_least("--memory-limit", memory_limit, 1)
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


def _write_run(trace, grid, source, trace_path, waypoints_path, html_path) -> None:
    """The run's files, all of them or none (a failed or interrupted write changes none)."""
    from teamsynth.runtime.waypoints import waypoints_csv
    from teamsynth.view.html import replay_html

    render = {
        trace_path: trace.to_jsonl,
        waypoints_path: lambda: waypoints_csv(trace, grid),
        html_path: lambda: replay_html(trace, source),
    }
    write_all_atomically({Path(p): text() for p, text in render.items() if p})


@main.command()
@click.argument("trace_path", metavar="TRACE", type=click.Path())
@click.option(
    "-o",
    "--output",
    type=click.Path(),
    help="The picture to write, .png, .svg or .pdf (default: TRACE as .png).",
)
@click.option(
    "--panels",
    is_flag=True,
    help="The paper's three panels, split at the coordination events: before the "
    "violation, while resolving, after resolution.",
)
@output_options(quiet="Print nothing; the exit status tells.")
@reports_errors
def plot(trace_path: str, output: str | None, panels: bool, quiet: bool, no_color: bool) -> None:
    """Draw TRACE as a picture: the grid with walls and obstacles as known at the end, each
    agent's path in its own colour with direction arrows, starts and objective cells, and
    the coordination events (discovered, waiting, assigned, resolved) numbered where they
    happened, with a legend and the event list.

    Exit status: 0 written, 2 the trace is unreadable, not a trace, has no world record,
    or (with --panels) has no coordination events; the format is unknown (then nothing
    is written).

    Example: teamsynth plot tests/golden/door.jsonl --panels -o build/door.png
    """
    from teamsynth.view.plot import write_plot

    target = Path(output) if output else Path(trace_path).with_suffix(".png")
    check_outputs({"-o": target}, [trace_path])
    picture = write_plot(trace_path, target, panels)
    if not quiet:
        click.echo(f"{target}: {len(picture.grids)} panel{'s' * (len(picture.grids) > 1)}")


@main.command()
@click.argument("trace_path", metavar="TRACE", type=click.Path())
@click.option(
    "-o",
    "--output",
    type=click.Path(),
    help="The animation to write, .gif, or .mp4 with ffmpeg on PATH (default: TRACE as .gif).",
)
@click.option(
    "--fps",
    type=FiniteFloatRange(min=0.5, max=50),
    default=4,
    show_default=True,
    help="Frames (ticks) per second.",
)
@output_options(quiet="Print nothing; the exit status tells.")
@reports_errors
def animate(trace_path: str, output: str | None, fps: float, quiet: bool, no_color: bool) -> None:
    """Animate TRACE, one frame per tick: the agents moving, the obstacles as the team
    knows them at that tick (hidden ones dashed until discovered), the tick's events as a
    caption and each agent's goal.

    Exit status: 0 written, 2 the trace is unreadable, not a trace or has no world record;
    the format is unknown; .mp4 without ffmpeg (then nothing is written).

    Example: teamsynth animate tests/golden/door.jsonl -o build/door.gif
    """
    from teamsynth.view.animate import write_animation

    target = Path(output) if output else Path(trace_path).with_suffix(".gif")
    check_outputs({"-o": target}, [trace_path])
    count = write_animation(trace_path, target, fps)
    if not quiet:
        click.echo(f"{target}: {count} frames at {fps:g} per second")


@main.group()
def trace() -> None:
    """Work with run traces, the JSON Lines files `teamsynth simulate --trace` writes.

    Example: teamsynth trace diff tests/golden/door.jsonl build/door.jsonl
    """


@trace.command("diff")
@click.argument("a", type=click.Path())
@click.argument("b", type=click.Path())
@output_options(quiet="Print nothing; the exit status tells.")
@reports_errors
def trace_diff(a: str, b: str, quiet: bool, no_color: bool) -> None:
    """Compare traces A and B, ignoring timing fields (names ending in _s) and the
    teamsynth version, and print a unified diff of `tick N: agent.field = value` lines.

    Exit status: 0 the same run, 1 they differ, 2 a file is unreadable or not a trace.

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


@main.command()
@click.argument("trace_path", metavar="TRACE", type=click.Path())
@click.option(
    "-o",
    "--output",
    type=click.Path(),
    help="The HTML file to write (default: TRACE with the suffix .html).",
)
@output_options(quiet="Print nothing; the exit status tells.")
@reports_errors
def replay(trace_path: str, output: str | None, quiet: bool, no_color: bool) -> None:
    """Write one self-contained HTML page that replays TRACE in a browser, offline: the
    grid with the agents, their trails and the obstacles as the team knew them; play/pause,
    a tick slider and step buttons; the event list (click one to go to its tick); each
    agent's cell, goal and objective-stack depth at the current tick.

    Exit status: 0 written, 2 the file is unreadable, not a trace, or has no world record
    (then nothing is written).

    Example: teamsynth replay build/door.jsonl -o build/door.html
    """
    from teamsynth.view.html import replay_file

    target = Path(output) if output else Path(trace_path).with_suffix(".html")
    check_outputs({"-o": target}, [trace_path])
    trace = replay_file(trace_path, target)
    if not quiet:
        click.echo(
            f"{target}: replay of {trace.header.get('scenario', '?')}, "
            f"ticks 0-{len(trace.ticks) - 1}"
        )


def command_paths(group: click.Group = main) -> list[tuple[str, ...]]:
    """Every command and subcommand, as the words after `teamsynth`, in help order."""
    paths: list[tuple[str, ...]] = []
    for name in group.list_commands(click.Context(group)):
        command = group.commands[name]
        paths.append((name,))
        if isinstance(command, click.Group):
            paths += [(name, *sub) for sub in command_paths(command)]
    return paths


def help_pages(width: int = 88) -> list[tuple[str, str]]:
    """(`teamsynth COMMAND`, its --help) for the group and every command, at a fixed width
    and without this machine's memory figure: the README's command reference, the same
    text on every machine."""
    pages = []
    with _without_machine_figures():
        for path in [(), *command_paths()]:
            ctx = click.Context(
                main,
                info_name="teamsynth",
                terminal_width=width,
                max_content_width=width,
                **main.context_settings,
            )
            command: click.Command = main
            for word in path:  # every word but the last names a group (command_paths)
                command = cast(click.Group, command).commands[word]
                ctx = click.Context(command, info_name=word, parent=ctx)
            pages.append((" ".join(("teamsynth", *path)), command.get_help(ctx)))
    return pages


@contextmanager
def _without_machine_figures() -> Iterator[None]:
    """--memory-limit's help without this machine's default while the block formats help
    (taken out before wrapping, since its digits move every line break after it)."""
    options = [
        o
        for command in main.commands.values()  # the top-level commands hold the option
        for o in command.params
        if isinstance(o, click.Option) and o.name == "memory_limit"
    ]
    saved = [o.help for o in options]
    for o in options:
        o.help = (o.help or "").replace(_MEMORY_HERE, "")
    try:
        yield
    finally:
        for o, text in zip(options, saved, strict=True):
            o.help = text
