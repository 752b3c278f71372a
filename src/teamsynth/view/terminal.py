"""Consoles, progress and result rendering for the CLI. Progress and colour go to stderr."""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Literal

from rich.console import Console
from rich.status import Status
from rich.table import Table
from rich.text import Text

from teamsynth.runtime.events import (
    Deadlock,
    Discovered,
    Event,
    GoalReached,
    HelperAssigned,
    HelpRequested,
    InputsSet,
    MoveReplaced,
    OperatorNeeded,
    Resolved,
    Synthesis,
)
from teamsynth.synth.result import Verdict

if TYPE_CHECKING:
    from teamsynth.runtime.executor import RunResult
    from teamsynth.runtime.trace import Tick
    from teamsynth.runtime.world import World


def consoles(no_color: bool, quiet: bool) -> tuple[Console, Console]:
    """(stdout, stderr) consoles; NO_COLOR in the environment is honoured as --no-color."""
    plain = no_color or bool(os.environ.get("NO_COLOR"))  # no-color.org: set and non-empty
    # rich's no_color drops colours but still writes bold/dim escapes; no colour system, none
    system: Literal["auto"] | None = None if plain else "auto"
    out = Console(no_color=plain, color_system=system, highlight=False, soft_wrap=True)
    err = Console(
        stderr=True,
        no_color=plain,
        color_system=system,
        highlight=False,
        quiet=quiet,
        soft_wrap=True,
    )
    return out, err


class Progress:
    """A spinner on stderr that appears only once work has lasted longer than `delay` seconds."""

    def __init__(self, console: Console, title: str, delay: float = 1.0):
        self.console = console
        self.title = title
        self.note = ""
        self.start = time.monotonic()
        self._status: Status | None = None
        self._lock = threading.Lock()
        self._timer = threading.Timer(delay, self._show)
        self._timer.daemon = True

    def _text(self) -> str:
        elapsed = time.monotonic() - self.start
        # the note is the phase in words, e.g. 'parsing the slugsin (formula 120 of 9,000)'
        doing = f": {self.note}" if self.note else ""
        return f"{self.title}{doing} ({elapsed:.0f} s)"

    def _show(self) -> None:
        with self._lock:
            if self._status is None and not self.console.quiet and self.console.is_terminal:
                self._status = self.console.status(self._text())
                self._status.start()

    def update(self, note: str) -> None:
        self.note = note
        if self._status is not None:
            self._status.update(self._text())

    def __enter__(self) -> Progress:
        self._timer.start()
        return self

    def __exit__(self, failed: object, *exc: object) -> None:
        self._timer.cancel()
        with self._lock:
            if self._status is not None:
                self._status.stop()
            elif failed is None and time.monotonic() - self.start > 1.0 and not self.console.quiet:
                # not a terminal: one plain line instead of a spinner, so logs show long work
                # (only work that ended well is "done": not a failure, not a Ctrl-C)
                self.console.print(f"{self.title} done in {time.monotonic() - self.start:.1f} s")


@contextmanager
def progress(console: Console, title: str) -> Iterator[Progress]:
    with Progress(console, title) as p:
        yield p


_STYLE = {Verdict.REALIZABLE: "bold green", Verdict.UNREALIZABLE: "bold red"}


def render_result(console: Console, summary: dict) -> None:
    table = Table(show_header=False, box=None, pad_edge=False)
    table.add_column(style="dim")
    table.add_column()
    verdict = Verdict(summary["verdict"])
    table.add_row("verdict", f"[{_STYLE.get(verdict, 'bold yellow')}]{verdict.value}[/]")
    for key in ("backend", "semantics", "variables", "winning_bdd_nodes", "strategy_nodes"):
        if summary[key] is not None:
            table.add_row(key.replace("_", " "), str(summary[key]))
    table.add_row(
        "time",
        f"{summary['realizability_s']:.3f} s realizability"
        + (
            f", {summary['extraction_s']:.3f} s extraction"
            if summary["strategy_nodes"] is not None
            else ""
        ),
    )
    for key in ("strategy", "counterstrategy"):
        if summary.get(key):
            table.add_row(key, summary[key])
    if summary["message"]:
        table.add_row("note", summary["message"])
    console.print(table)


def render_team(console: Console, scenario: str, rows: list[dict], out_dir: Path) -> None:
    """One line per agent: verdict, sizes and all the time it took (compiling the texts,
    solving, writing); then where the files went."""
    table = Table(title=f"scenario {scenario}", title_justify="left")
    for name in ("agent", "verdict", "variables", "strategy nodes", "time (s)"):
        table.add_column(name, justify="left" if name in ("agent", "verdict") else "right")
    for row in rows:
        verdict = Verdict(row["verdict"])
        table.add_row(
            row["agent"],
            f"[{_STYLE.get(verdict, 'bold yellow')}]{verdict.value}[/]",
            str(row["variables"]),
            "" if row["strategy_nodes"] is None else str(row["strategy_nodes"]),
            f"{row['seconds']:.3f}",
        )
    console.print(table)
    console.print(f"files in {out_dir}/")


# --- simulation: the plain event log and the summary ------------------------------------------

#: the plain log's column for events that belong to the team rather than to one agent
TEAM = "team"


_EVENT_STYLE: dict[type[Event], str] = {
    Discovered: "bold yellow",
    MoveReplaced: "yellow",
    HelpRequested: "yellow",
    HelperAssigned: "cyan",
    InputsSet: "cyan",
    Resolved: "bold green",
    GoalReached: "green",
    OperatorNeeded: "bold red",
    Deadlock: "bold red",
    Synthesis: "dim",
}


def event_words(e: Event) -> tuple[str, str]:
    """(who, what) for one event, e.g. ("quad", "discovered door at 47 from 46"); the team's
    events (the stack, a deadlock) are the team's."""
    return e.actor or TEAM, e.describe()


def event_text(e: Event, width: int = 0) -> Text:
    """One event as `who  what`, `who` padded to `width`, styled by kind."""
    who, what = event_words(e)
    text = Text(f"{who:<{width}}  ")
    text.append(what, style=_EVENT_STYLE.get(type(e), ""))
    return text


def log_line(tick: int, e: Event, width: int = 0) -> Text:
    """A line of the plain event log: `tick 12  quad   discovered door at 47 from 46`."""
    return Text(f"tick {tick}  ").append_text(event_text(e, width))


#: events the plain log and the animation's caption leave out (the summary still counts them)
LOG_QUIET: frozenset[type[Event]] = frozenset({Synthesis})

_OUTCOME_STYLE = {
    "completed": "bold green",
    "step limit": "bold",
    "operator needed": "bold red",
    "deadlock": "bold red",
}


def run_summary(result: RunResult) -> dict:
    """What `simulate` reports at the end, as plain data (also its --json object): the
    trace's end record, the number of events of each kind and the longest synthesis."""
    from teamsynth.runtime.trace import summary_counts

    longest = max((s.seconds for s in result.syntheses), default=0.0)
    return {
        **result.trace.end,
        "events": summary_counts(e for _, e in result.trace.events()),
        "synthesis_max_s": round(longest, 6),
    }


def render_run_summary(console: Console, scenario: str, summary: dict) -> None:
    table = Table(title=f"simulation {scenario}", title_justify="left", show_header=False)
    table.add_column(style="dim")
    table.add_column()
    outcome = str(summary.get("outcome"))
    table.add_row("outcome", Text(outcome, style=_OUTCOME_STYLE.get(outcome, "bold yellow")))
    table.add_row("message", Text(str(summary.get("message", ""))))
    table.add_row("ticks", str(summary.get("ticks")))
    total, longest = summary.get("synthesis_s", 0.0), summary.get("synthesis_max_s", 0.0)
    table.add_row(
        "syntheses", f"{summary.get('syntheses')} ({total:.3f} s in all, longest {longest:.3f} s)"
    )
    counts = summary.get("events", {})
    table.add_row("events", str(sum(counts.values())))
    for kind, n in counts.items():
        table.add_row(f"  {kind.replace('_', ' ')}", str(n))
    console.print(table)


def render_diff(console: Console, lines: list[str]) -> None:
    """A unified diff, additions green and removals red where the console has colour."""
    for line in lines:
        if line.startswith(("---", "+++")):
            style = "bold"
        elif line.startswith("@@"):
            style = "cyan"
        elif line.startswith("+"):
            style = "green"
        elif line.startswith("-"):
            style = "red"
        else:
            style = ""
        console.print(Text(line, style=style))


class EventLog:
    """The on_tick callback of a run without the live view: one plain line per event."""

    def __init__(
        self,
        console: Console,
        agents: list[str],
        quiet_kinds: frozenset[type[Event]] = LOG_QUIET,
    ):
        self.console = console
        self.width = max([len(TEAM), *(len(a) for a in agents)])
        self.quiet_kinds = quiet_kinds

    def __call__(self, tick: Tick, world: World) -> None:
        for e in tick.events:
            if type(e) not in self.quiet_kinds:
                self.console.print(log_line(tick.tick, e, self.width))
