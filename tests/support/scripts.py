"""Executables the tests put on PATH or hand to an option: small shell scripts, and the
`slugs` stand-in (support/fake_slugs.py run by this interpreter)."""

from __future__ import annotations

import shlex
import sys
from pathlib import Path

FAKE_SLUGS = Path(__file__).resolve().parent / "fake_slugs.py"


def shell_script(path: Path, body: str) -> Path:
    """An executable /bin/sh script at `path` (its folder made) running `body`."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"#!/bin/sh\n{body}\n")
    path.chmod(0o755)
    return path


def fake_slugs_at(folder: Path, name: str = "slugs") -> Path:
    """An executable `name` in `folder` that runs the fake SLUGS with this interpreter (-S:
    the fake needs no site packages, and starts faster without them)."""
    command = f"exec {shlex.quote(sys.executable)} -S {shlex.quote(str(FAKE_SLUGS))}"
    return shell_script(folder / name, command + ' "$@"')
