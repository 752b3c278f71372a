"""A disk that fills up part way through writing a command's files."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from teamsynth import io
from teamsynth.errors import TeamsynthError


def disk_full_for(monkeypatch: pytest.MonkeyPatch, fails: Callable[[Path], bool]) -> None:
    """Staging a file that `fails` picks raises as a full disk would; every other file is
    staged as usual, so what the failure leaves behind is the code's doing."""
    real_stage = io._stage

    def stage(path: Path, text: io.Text) -> str:
        if fails(path):
            raise TeamsynthError("cannot write file: disk full")
        return real_stage(path, text)

    monkeypatch.setattr(io, "_stage", stage)
