"""The one place an exception becomes an exit status and at most one stderr line."""

from __future__ import annotations

import functools
import sys
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from teamsynth import budget
from teamsynth.errors import TeamsynthError

#: exit status of a run stopped by SIGINT (Ctrl-C), as shells report it: 128 + 2
EXIT_INTERRUPTED = 130
#: exit status of an unexpected exception: a bug in teamsynth, not in what the user gave it
EXIT_BUG = 3
#: src/teamsynth: a bug's frames in these files are ours, the one to name in its error line
_PACKAGE = Path(__file__).resolve().parents[1]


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


class Group(click.Group):
    """Ctrl-C or a bug outside any command (while click parses, say) is reported as inside."""

    def invoke(self, ctx: click.Context) -> Any:
        return reports_errors(super().invoke)(ctx)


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
