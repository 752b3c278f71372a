"""One root error with a source location; the CLI maps each class to an exit code."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Location:
    """Where in a user's file something went wrong (1-based line and column)."""

    file: str
    line: int | None = None
    col: int | None = None

    def __str__(self) -> str:
        parts = [self.file]
        if self.line is not None:
            parts.append(str(self.line))
            if self.col is not None:
                parts.append(str(self.col))
        return ":".join(parts)


class TeamsynthError(Exception):
    """Root of every error teamsynth reports to a user; exit code 2 unless a child says so."""

    exit_code = 2

    def __init__(self, message: str, location: Location | None = None):
        super().__init__(message)
        self.message = message
        self.location = location

    def located(self, location: Location) -> TeamsynthError:
        """The same error with a location filled in (keeps an existing one)."""
        if self.location is None:
            self.location = location
        return self

    def __str__(self) -> str:
        return f"{self.location}: {self.message}" if self.location else self.message


class ScenarioError(TeamsynthError):
    """A scenario file that is not valid (located at the user's line and column)."""


class SpecSyntaxError(TeamsynthError):
    """A structured-slugs or slugsin file that cannot be read."""


class AutomatonFormatError(TeamsynthError):
    """A JSON automaton that is not in SLUGS's schema."""


class BackendNotFound(TeamsynthError):
    """The requested synthesizer (e.g. a `slugs` binary) is not available."""


class BackendFailure(TeamsynthError):
    """The synthesizer ran but failed or said something we cannot read."""


class SynthesisTimeout(TeamsynthError):
    """The work did not finish within the time allowed (`--timeout`)."""


class MemoryLimitExceeded(TeamsynthError):
    """The work needed more memory than allowed (`--memory-limit`)."""


class UnsupportedSpec(TeamsynthError):
    """A specification that uses a feature the chosen backend does not implement."""


class InvariantViolation(TeamsynthError):
    """An internal invariant failed: a bug in teamsynth, never the user's fault."""

    exit_code = 3


def check(condition: bool, what: str) -> None:
    """Raise InvariantViolation unless `condition` holds (unlike `assert`, survives `python -O`)."""
    if not condition:
        raise InvariantViolation(f"internal invariant failed: {what}")
