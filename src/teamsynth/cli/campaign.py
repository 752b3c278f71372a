"""The campaign commands: run a campaign file's runs into its database, and report on one."""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click
from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)
from rich.table import Table

from teamsynth.cli.exits import reports_errors
from teamsynth.cli.options import at_least, output_options, path_option
from teamsynth.io import check_outputs, write_atomically
from teamsynth.view.terminal import consoles

if TYPE_CHECKING:
    from teamsynth.campaign.report import Summary


class _RunByDefault(click.Group):
    """`teamsynth campaign FILE` is `teamsynth campaign run FILE`."""

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        if args and args[0] not in self.commands and args[0] not in ("-h", "--help"):
            args = ["run", *args]
        return super().parse_args(ctx, args)


@click.group(cls=_RunByDefault)
def campaign() -> None:
    """Many runs of scenario variants, each in its own limited process, results in one
    DuckDB file: `teamsynth campaign CAMPAIGN.yaml` runs one (as `campaign run`),
    `teamsynth campaign report DB` summarises it.

    Example: teamsynth campaign campaigns/small.yaml --jobs 2
    """


@campaign.command("run")
@click.argument("campaign_file", metavar="CAMPAIGN", type=click.Path())
@path_option("--db", help="The results database (default build/campaigns/NAME.duckdb).")
@click.option(
    "--jobs", type=int, help="Runs at a time (default: this machine's cores, or Ray's CPUs)."
)
@click.option(
    "--engine",
    type=click.Choice(["local", "ray"]),
    default="local",
    show_default=True,
    help="local: processes on this machine; ray: Ray tasks (teamsynth[cluster]).",
)
@click.option(
    "--address", help="With --engine ray: an existing cluster's address (else a local one)."
)
@click.option(
    "--spawn",
    is_flag=True,
    help="Each run in a fresh interpreter, not a fork of a server that has imported "
    "teamsynth once (the same results, slower by Python's start-up per run).",
)
@click.option("--retry-failed", is_flag=True, help="Run again the runs that failed before.")
@path_option("--parquet", help="Also export the runs table to this Parquet file.")
@click.option("--json", "as_json", is_flag=True, help="Only the tally (runs, failed) as JSON.")
@output_options(quiet="No progress bar.")
@reports_errors
def run(
    campaign_file: str,
    db: str | None,
    jobs: int | None,
    engine: str,
    address: str | None,
    spawn: bool,
    retry_failed: bool,
    parquet: str | None,
    as_json: bool,
    quiet: bool,
    no_color: bool,
) -> None:
    """Run every combination CAMPAIGN names that its database does not hold yet. A run that
    fails or times out is recorded with its reason; rerunning skips finished runs.

    Exit status: 0 the campaign ran (whatever its runs' outcomes), 2 bad input.

    Example: teamsynth campaign run campaigns/small.yaml --jobs 2 --db build/small.duckdb
    """
    from teamsynth.campaign.execute import engine as make_engine
    from teamsynth.campaign.run import run_campaign
    from teamsynth.campaign.spec import load_campaign
    from teamsynth.campaign.store import Store

    at_least("--jobs", jobs, 1)
    spec = load_campaign(campaign_file)
    db = db or str(Path("build") / "campaigns" / f"{spec.name}.duckdb")
    check_outputs({"--parquet": parquet}, [campaign_file, db])
    chosen = make_engine(engine, jobs or os.cpu_count() or 1, address, fork=not spawn)
    out, err = consoles(no_color, quiet or as_json)
    with Store(db) as store, _progress_bar(err, spec.name) as bar:
        tally = run_campaign(
            spec, store, chosen, retry_failed, on_start=bar.start, on_record=bar.record
        )
        if parquet:
            store.export_parquet(parquet)
    if as_json:
        click.echo(json.dumps({"db": db, **vars(tally)}))
    else:
        out.print(
            f"{spec.name}: {tally.total} runs, {tally.skipped} done before, {tally.ran} run "
            f"now ({tally.failed} failed) -> {db}"
        )


class _Bar:
    """Runs done, failed, and the time left, on stderr."""

    def __init__(self, progress: Progress, name: str):
        self.progress = progress
        self.name = name
        self.failed = 0
        self.task: Any = None

    def start(self, total: int, pending: int) -> None:
        self.task = self.progress.add_task(self.name, total=pending, failed=0)

    def record(self, record: dict[str, Any]) -> None:
        from teamsynth.campaign.execute import FAILED

        self.failed += record["outcome"] in FAILED
        self.progress.update(self.task, advance=1, failed=self.failed)


@contextmanager
def _progress_bar(err: Console, name: str) -> Iterator[_Bar]:
    columns = (
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("runs, [red]{task.fields[failed]} failed"),
        TimeElapsedColumn(),
        TextColumn("left"),
        TimeRemainingColumn(),
    )
    with Progress(*columns, console=err, transient=False) as progress:
        yield _Bar(progress, name)


@campaign.command()
@click.argument("db", type=click.Path())
@click.option(
    "--by",
    multiple=True,
    metavar="COLUMN",
    help="Group by this runs-table column too, after size and team (e.g. set_coordination; "
    "repeatable).",
)
@path_option("--plot", help="Draw success rates, synthesis times and outcomes here (PNG).")
@path_option("--parquet", help="Export the runs table to this Parquet file.")
@click.option("--json", "as_json", is_flag=True, help="The summary as JSON on stdout.")
@output_options(quiet="Nothing on stderr.")
@reports_errors
def report(
    db: str,
    by: tuple[str, ...],
    plot: str | None,
    parquet: str | None,
    as_json: bool,
    quiet: bool,
    no_color: bool,
) -> None:
    """Summarise the campaign database DB: runs, success rate, median ticks and synthesis
    times by grid size and team, and how the runs ended.

    Example: teamsynth campaign report build/campaigns/small.duckdb --plot build/small.png
    """
    from teamsynth.campaign.report import picture, summary
    from teamsynth.campaign.store import Store

    check_outputs({"--plot": plot, "--parquet": parquet}, [db])
    with Store(db, read_only=True) as store:
        s = summary(store, by)
        if parquet:
            store.export_parquet(parquet)
    if plot:
        write_atomically(Path(plot), picture(s, Path(db).stem))
    out, _ = consoles(no_color, quiet)
    if as_json:
        click.echo(json.dumps(s.to_json()))
        return
    for table in summary_tables(s, Path(db).stem):
        out.print(table)


def summary_tables(s: Summary, title: str) -> list[Table]:
    """The report's two tables: the groups (size, team, --by) and the outcome counts."""
    table = Table(title=f"{title}: {s.runs} runs", caption="ticks and times: medians")
    for column in ("grid", "team", *s.by, "runs", "succeeded", "failed", "ticks",
                   "synthesis s", "resynthesis s"):  # fmt: skip
        numeric = column not in ("grid", "team", *s.by)
        table.add_column(column, justify="right" if numeric else "left")
    for g in s.groups:
        table.add_row(
            g.size, g.team, *(str(v) for v in g.by), str(g.runs),
            f"{g.succeeded} ({100 * g.success_rate:.0f}%)",
            str(g.failed), _number(g.median_ticks, "{:g}"),
            _number(g.median_synthesis_s, "{:.4f}"), _number(g.median_resynthesis_s, "{:.4f}"),
        )  # fmt: skip
    outcomes = Table(title="outcomes")
    outcomes.add_column("outcome")
    outcomes.add_column("runs", justify="right")
    for outcome, n in s.outcomes:
        outcomes.add_row(outcome, str(n))
    return [table, outcomes]


def _number(value: float | None, form: str) -> str:
    return "-" if value is None else form.format(value)
