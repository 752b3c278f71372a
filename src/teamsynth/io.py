"""Files written so that a failure never leaves a half-written one behind, and output paths
checked before any work, so that a bad one costs nothing and overwrites nothing."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from teamsynth.errors import Location, TeamsynthError

#: a file's contents: text, whole or in pieces, or bytes (a picture, an animation)
Text = str | bytes | Iterable[str]


def write_atomically(path: Path, text: Text) -> None:
    """Write to a temporary file beside `path`, then rename it over `path`.

    `text` may come in pieces, so that a large file never sits whole in memory."""
    write_all_atomically({path: text})


def write_all_atomically(files: Mapping[Path, Text]) -> None:
    """Every file written to a temporary one beside it; only when all are complete are they
    renamed over their targets, so a failure (or an interrupt) while writing changes none.
    (Only a rename that fails after another succeeded, which takes a folder changing under
    us, can leave one file new and one old.)"""
    staged: list[tuple[str, Path]] = []
    try:
        for path, text in files.items():
            staged.append((_stage(Path(path), text), Path(path)))
        for tmp, path in staged:
            _commit(tmp, path)
    except BaseException:
        for tmp, _ in staged:
            if os.path.exists(tmp):
                os.unlink(tmp)
        raise


def _stage(path: Path, text: Text) -> str:
    """`text` in a complete temporary file beside `path`; its name."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as e:
        raise _cannot_write(path, e) from e
    try:
        if isinstance(text, bytes):
            with os.fdopen(fd, "wb") as binary:
                binary.write(text)
        else:
            with os.fdopen(fd, "w") as f:
                if isinstance(text, str):
                    f.write(text)
                else:
                    f.writelines(text)
        # mkstemp makes the file private (0600); give it the mode open() would have
        os.chmod(tmp, 0o666 & ~_umask())
    except BaseException as e:
        os.unlink(tmp)
        if isinstance(e, OSError):
            raise _cannot_write(path, e) from e
        raise
    return tmp


def _commit(tmp: str, path: Path) -> None:
    try:
        os.replace(tmp, path)
    except OSError as e:
        raise _cannot_write(path, e) from e


def _cannot_write(path: Path, e: OSError) -> TeamsynthError:
    return TeamsynthError(f"cannot write file: {e.strerror}", Location(str(path)))


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def folder_atomically(folder: Path, own_names: Iterable[str]) -> Iterator[Path]:
    """A temporary folder beside `folder` for the block to write into. When the block ends
    without error its files replace their namesakes in `folder`, and the `own_names` it did
    not write this time are removed from `folder` (an earlier run's, now stale); other files
    in `folder` stay. When it fails, `folder` is as it was."""
    try:
        folder.parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(dir=folder.parent, prefix=f".{folder.name}."))
    except OSError as e:
        raise _cannot_write(folder, e) from e
    try:
        yield staging
        written = {p.name for p in staging.iterdir()}
        try:
            folder.mkdir(exist_ok=True)
            for name in sorted(written):
                os.replace(staging / name, folder / name)
            for name in set(own_names) - written:
                (folder / name).unlink(missing_ok=True)
        except OSError as e:
            raise _cannot_write(folder, e) from e
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def check_outputs(
    files: Mapping[str, str | Path | None],
    inputs: Iterable[str | Path] = (),
    folders: Mapping[str, str | Path | None] = {},
) -> None:
    """Refuse, before any work, output paths that would fail or destroy something once the
    work is done: `files` and `folders` map an option's name to the path it was given (None:
    not given). A file must not be a folder, a folder not a file; each needs a place that can
    be written; none may be an input or another output."""
    seen: dict[str, str] = {}
    named = [(option, Path(p), False) for option, p in files.items() if p is not None]
    named += [(option, Path(p), True) for option, p in folders.items() if p is not None]
    sources = {_identity(Path(p)): str(p) for p in inputs}
    for option, path, is_folder in named:
        where = Location(str(path))
        if is_folder and path.exists() and not path.is_dir():
            raise TeamsynthError(f"{option} names a file; give a folder", where)
        if not is_folder and path.is_dir():
            raise TeamsynthError(f"{option} names a folder; give a file name", where)
        _check_writable(path, where)  # the file, or the folder's staging copy beside it
        if is_folder and path.is_dir():
            _check_writable(path / "-", where)  # the files replaced inside it
        me = _identity(path)
        if me in sources:
            raise TeamsynthError(
                f"{option} would overwrite the input {sources[me]}; give another path", where
            )
        if me in seen:
            raise TeamsynthError(
                f"{seen[me]} and {option} name the same file; give each its own", where
            )
        seen[me] = option


def _identity(path: Path) -> str:
    """The file a path names, links and `..` resolved, whether it exists or not."""
    return os.path.normcase(os.path.realpath(path))


def _check_writable(path: Path, where: Location) -> None:
    """The nearest existing ancestor of `path` must be a folder we may create files in."""
    ancestor = path.absolute().parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise TeamsynthError(f"cannot write file: {ancestor} is not a folder", where)
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise TeamsynthError(f"cannot write file: folder {ancestor} is not writable", where)


def read_text(path: str | Path, error: type[TeamsynthError] = TeamsynthError) -> str:
    """A user's file as text; unreadable or not UTF-8 becomes `error` located at the file."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise error(f"cannot read file: {e.strerror}", Location(str(path))) from e
    except UnicodeDecodeError as e:
        raise error(f"not a text file (byte {e.start} is not UTF-8)", Location(str(path))) from e
