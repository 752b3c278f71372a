"""The commands on specifications: compile, check, synthesize and verify."""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

import click
from rich.console import Console

from teamsynth import budget
from teamsynth.budget import Budget
from teamsynth.cli.cyclic_gc import without_cyclic_gc
from teamsynth.cli.exits import reports_errors
from teamsynth.cli.options import (
    at_least,
    backend_options,
    memory_option,
    output_options,
    path_option,
    semantics_option,
)
from teamsynth.errors import Location
from teamsynth.io import check_outputs, folder_atomically, write_all_atomically, write_atomically
from teamsynth.scenario.paths import is_scenario_path
from teamsynth.synth.result import Semantics, SynthOptions, SynthResult, Verdict
from teamsynth.view.terminal import consoles, progress, render_result, render_team


@click.command()
@click.argument("spec", type=click.Path())
@path_option(
    "-o",
    "--output",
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


@click.command()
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
    n = len(warnings)
    click.echo(f"{scenario}: valid ({n} warning{'' if n == 1 else 's'})")


@click.command()
@click.argument("spec", type=click.Path())
@path_option("-o", "--output", help="Write the strategy (JSON) here.")
@path_option(
    "--counterstrategy",
    help="If unrealizable, write the environment's winning strategy (JSON) here.",
)
@click.option(
    "--check-only",
    is_flag=True,
    help="Decide realizability only, by a faster route than a strategy's (no strategy built).",
)
@click.option("--json", "as_json", is_flag=True, help="One JSON object on stdout.")
@click.option(
    "--explain",
    is_flag=True,
    help="If unrealizable, also say why, as `teamsynth explain` does (in --json: explanation).",
)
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
    explain: bool,
    backend: str,
    synth: SynthOptions,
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
    at_least("--memory-limit", memory_limit, 1)
    out, err = consoles(no_color, quiet or as_json)
    options = dataclasses.replace(
        synth,
        explicit=not check_only,
        verdict_only=check_only,
        counterstrategy=counterstrategy is not None,
    )
    with budget.memory_limit(memory_limit):
        if is_scenario_path(spec):
            code = _synthesize_scenario(spec, options, backend, output, as_json, out, err, explain)
        else:
            code = _synthesize_spec(
                spec, options, backend, output, counterstrategy, as_json, out, err, explain
            )
    # the result's BDDs were freed on return, Functions before their manager; left in this
    # frame, SystemExit's traceback keeps them alive and a later cyclic collection may free
    # the manager first
    sys.exit(code)


def _synthesize_spec(
    spec: str,
    options: SynthOptions,
    backend: str,
    output: str | None,
    counterstrategy: str | None,
    as_json: bool,
    out: Console,
    err: Console,
    explain: bool = False,
) -> int:
    from teamsynth.synth.run import synthesize_file

    check_outputs({"-o": output, "--counterstrategy": counterstrategy}, [spec])
    with progress(err, f"synthesizing {Path(spec).name}") as bar:
        result, summary = synthesize_file(
            spec, options, backend, output, counterstrategy, bar.update
        )
    why = None
    if explain and result.verdict is Verdict.UNREALIZABLE:
        from teamsynth.explain.sources import spec_subject

        with progress(err, f"explaining {Path(spec).name}"):
            why = _explained(spec_subject(spec), options)
        summary["explanation"] = why.to_json()
    if as_json:
        click.echo(json.dumps(summary))
    else:
        render_result(out, summary)
        if why is not None:
            from teamsynth.view.explanation import render_explanation

            render_explanation(out, why)
    _report_failure(spec, result)
    return result.verdict.exit_code


def _synthesize_scenario(
    spec: str,
    options: SynthOptions,
    backend: str,
    output: str | None,
    as_json: bool,
    out: Console,
    err: Console,
    explain: bool = False,
) -> int:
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
    whys = []
    if explain:
        from teamsynth.compiler.compile import compile_agent
        from teamsynth.explain.sources import agent_subject

        with progress(err, f"explaining {scenario.name}"):
            for row, o in zip(rows, outcomes, strict=True):
                if o.result.verdict is Verdict.UNREALIZABLE:
                    subject = agent_subject(scenario, compile_agent(scenario, o.agent))
                    whys.append(_explained(subject, options))
                    row["explanation"] = whys[-1].to_json()
    if as_json:
        click.echo(json.dumps({"scenario": scenario.name, "agents": rows}))
    else:
        render_team(out, scenario.name, rows, out_dir)
        from teamsynth.view.explanation import render_explanation

        for why in whys:
            render_explanation(out, why)
    for o in outcomes:
        _report_failure(f"{spec} ({o.agent})", o.result)
    return max(o.result.verdict.exit_code for o in outcomes)


def _explained(subject, options: SynthOptions):  # -> explain.explanation.Explanation
    """`teamsynth explain`'s answer for a spec `synthesize` found unrealizable."""
    from teamsynth.explain.explanation import ExplainOptions, explain

    return explain(subject, ExplainOptions(robotics=options.semantics is Semantics.ROBOTICS))


def _report_failure(source: str, result: SynthResult) -> None:
    """A backend that could not decide (timed out, failed, unsupported) is an error, said
    on stderr too: the stdout table may go to a file nobody reads."""
    if result.verdict.exit_code == 2:
        click.echo(f"error: {source}: {result.verdict.value}: {result.message}", err=True)


@click.command()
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
