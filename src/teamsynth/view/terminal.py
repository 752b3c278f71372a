"""Consoles, progress and result rendering for the CLI. Progress and colour go to stderr."""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager

from rich.console import Console
from rich.table import Table

from teamsynth.synth.result import SynthResult, Verdict


def consoles(no_color: bool, quiet: bool) -> tuple[Console, Console]:
    """(stdout, stderr) consoles; NO_COLOR in the environment is honoured as --no-color."""
    plain = no_color or bool(os.environ.get("NO_COLOR"))  # no-color.org: set and non-empty
    # rich's no_color drops colours but still writes bold/dim escapes; no colour system, none
    system = None if plain else "auto"
    out = Console(no_color=plain, color_system=system, highlight=False, soft_wrap=True)
    err = Console(stderr=True, no_color=plain, color_system=system, highlight=False, quiet=quiet,
                  soft_wrap=True)
    return out, err


class Progress:
    """A spinner on stderr that appears only once work has lasted longer than `delay` seconds."""

    def __init__(self, console: Console, title: str, delay: float = 1.0):
        self.console = console
        self.title = title
        self.note = ""
        self.start = time.monotonic()
        self._status = None
        self._lock = threading.Lock()
        self._timer = threading.Timer(delay, self._show)
        self._timer.daemon = True

    def _text(self) -> str:
        elapsed = time.monotonic() - self.start
        return f"{self.title} {self.note} ({elapsed:.0f} s)"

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

    def __exit__(self, *exc: object) -> None:
        self._timer.cancel()
        with self._lock:
            if self._status is not None:
                self._status.stop()
            elif time.monotonic() - self.start > 1.0 and not self.console.quiet:
                # not a terminal: one plain line instead of a spinner, so logs show long work
                self.console.print(f"{self.title} done in {time.monotonic() - self.start:.1f} s")


@contextmanager
def progress(console: Console, title: str) -> Iterator[Progress]:
    with Progress(console, title) as p:
        yield p


_STYLE = {Verdict.REALIZABLE: "bold green", Verdict.UNREALIZABLE: "bold red"}


def result_summary(result: SynthResult, source: str) -> dict:
    """The fields `synthesize` reports, as plain data (also the --json object)."""
    s = result.sizes
    return {
        "spec": source,
        "verdict": result.verdict.value,
        "backend": result.backend,
        "semantics": result.semantics.value,
        "variables": s.variables,
        "winning_bdd_nodes": s.winning_bdd_nodes,
        "strategy_nodes": s.strategy_nodes,
        "realizability_s": round(result.timings.realizability_s, 4),
        "extraction_s": round(result.timings.extraction_s, 4),
        "message": result.message or None,
    }


def render_result(console: Console, summary: dict) -> None:
    table = Table(show_header=False, box=None, pad_edge=False)
    table.add_column(style="dim")
    table.add_column()
    verdict = Verdict(summary["verdict"])
    table.add_row("verdict", f"[{_STYLE.get(verdict, 'bold yellow')}]{verdict.value}[/]")
    for key in ("backend", "semantics", "variables", "winning_bdd_nodes", "strategy_nodes"):
        if summary[key] is not None:
            table.add_row(key.replace("_", " "), str(summary[key]))
    table.add_row("time", f"{summary['realizability_s']:.3f} s realizability"
                  + (f", {summary['extraction_s']:.3f} s extraction"
                     if summary["strategy_nodes"] is not None else ""))
    for key in ("strategy", "counterstrategy"):
        if summary.get(key):
            table.add_row(key, summary[key])
    if summary["message"]:
        table.add_row("note", summary["message"])
    console.print(table)


def render_team(console: Console, scenario: str, rows: list[dict], out_dir) -> None:
    """One line per agent: verdict, sizes and time; then where the files went."""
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
            f"{row['realizability_s'] + row['extraction_s']:.3f}",
        )
    console.print(table)
    console.print(f"files in {out_dir}/")
