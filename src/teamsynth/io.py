"""Writing files so that a failure never leaves a half-written one behind."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterable
from pathlib import Path

from teamsynth.errors import Location, TeamsynthError


def write_atomically(path: Path, text: str | Iterable[str]) -> None:
    """Write to a temporary file beside `path`, then rename it over `path`.

    `text` may come in pieces, so that a large file never sits whole in memory."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        try:
            with os.fdopen(fd, "w") as f:
                if isinstance(text, str):
                    f.write(text)
                else:
                    f.writelines(text)
            # mkstemp makes the file private (0600); give it the mode open() would have
            os.chmod(tmp, 0o666 & ~_umask())
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise
    except OSError as e:
        raise TeamsynthError(f"cannot write file: {e.strerror}", Location(str(path))) from e


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def read_text(path: str | Path, error: type[TeamsynthError] = TeamsynthError) -> str:
    """A user's file as text; unreadable or not UTF-8 becomes `error` located at the file."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise error(f"cannot read file: {e.strerror}", Location(str(path))) from e
    except UnicodeDecodeError as e:
        raise error(f"not a text file (byte {e.start} is not UTF-8)", Location(str(path))) from e
