"""An explanation in the terminal: the verdict, the core clause by clause at its line, the
sentence, the environment's winning play and the warnings."""

from __future__ import annotations

from rich.console import Console
from rich.markup import escape

from teamsynth.explain.clauses import ClauseInfo
from teamsynth.explain.describe import meaning
from teamsynth.explain.explanation import Explanation
from teamsynth.explain.play import Play

#: a play longer than this shows its first and last steps only
SHOWN_STEPS = 24


def render_explanation(console: Console, e: Explanation) -> None:
    subject = e.subject
    name = subject.source if subject.agent is None else f"{subject.source} ({subject.agent})"
    if e.realizable:
        console.print(f"{escape(name)}: [bold green]realizable[/]: nothing to explain")
    else:
        console.print(f"{escape(name)}: [bold red]unrealizable[/]")
        console.print(
            f"[dim]core: {len(e.guarantees)} guarantees, {len(e.assumptions)} assumptions "
            f"({e.solves} games solved in {e.seconds:.2f} s); each one-clause-smaller "
            "subset is realizable[/]"
        )
        _clauses(console, subject.source, "guarantees", e.guarantees)
        _clauses(console, subject.source, "assumptions it needs", e.assumptions)
        if e.sentence:
            console.print(f"[bold]{escape(e.sentence)}[/]")
        if e.play is not None:
            _play(console, e.play)
    for w in e.warnings:
        console.print(f"[bold yellow]warning[/] ({w.kind}): {escape(w.message)}")
        _clauses(console, subject.source, "its core", w.clauses)


def _clauses(console: Console, source: str, title: str, clauses: tuple[ClauseInfo, ...]) -> None:
    """Each clause at its line, with what it came from, and its formula indented below."""
    console.print(f"{title}:" if clauses else f"{title}: none")
    for c in clauses:
        what = "" if c.origin is None else f"  {escape(meaning(c.origin))}"
        where = f"{source}:{c.line}" if c.line is not None else source
        console.print(f"  [cyan]{escape(where)}[/]  [dim]{c.section}[/]{what}")
        console.print(f"      [dim]{escape(_short(c.text))}[/]")


def _play(console: Console, play: Play) -> None:
    if play.no_start:
        console.print(
            f"environment's winning play: it starts with {play.stuck_input}, "
            "which no initial state of the system answers"
        )
        return
    if play.loop_from is not None:
        last = len(play.inputs) - 1
        again = f"step {last}" if play.loop_from == last else f"steps {play.loop_from}-{last}"
        ending = f"then {again} again, for ever"
    elif play.stuck_input is not None:
        ending = f"then the environment plays {_values(play.stuck_input)}: no legal answer"
    else:
        ending = "(cut short)"
    console.print("environment's winning play (environment | system):")
    steps = list(enumerate(zip(play.inputs, play.outputs, strict=True)))
    if len(steps) > SHOWN_STEPS:
        half = SHOWN_STEPS // 2
        steps = steps[:half] + [(-1, ({}, {}))] + steps[-half:]
    for t, (env, system) in steps:
        if t < 0:
            console.print("  ...")
            continue
        mark = " <- loop" if t == play.loop_from else ""
        console.print(f"  {t:>3}  {_values(env) or '-'} | {_values(system)}{mark}")
    console.print(f"  {ending}")


def _values(values: dict) -> str:
    return " ".join(f"{k}={int(v) if isinstance(v, bool) else v}" for k, v in values.items())


def _short(text: str, width: int = 110) -> str:
    return text if len(text) <= width else text[: width - 3] + "..."
