"""Running the command line in-process, and the check every bad-input case shares."""

from __future__ import annotations

import re
from pathlib import Path

from click.testing import CliRunner

from teamsynth.cli import main


def run(*args: str | Path, env: dict[str, str | None] | None = None):
    """`teamsynth ARGS…` through click's runner (stdout is not a terminal there)."""
    return CliRunner().invoke(main, [str(a) for a in args], env=env)


def assert_one_error_line(result, pattern: str) -> None:
    """Exit 2, nothing on stdout, exactly one `error: …` line on stderr, no traceback."""
    assert result.exit_code == 2, result.output
    assert isinstance(result.exception, SystemExit), result.exception
    assert result.stdout == ""
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert re.fullmatch(pattern, lines[0]), lines[0]
    assert "Traceback" not in result.stderr
