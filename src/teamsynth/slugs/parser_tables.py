"""A Lark LALR parser whose tables are worked out once per user, not once per process.

Working out the tables of the infix grammar took 0.08 s of every process's first compile
(a fifth of compiling a belief Digit's spec); loading them takes 3 ms. They are kept in the
user's cache folder (`$XDG_CACHE_HOME/teamsynth`, else `~/.cache/teamsynth`), under a key of
the grammar, the parser's options and the Lark and Python versions, so a changed grammar or
an upgraded Lark works them out anew. The file is Lark's own (pickled) save, trusted as the
user's other files are; it is written to a temporary file and renamed, so a reader never
meets half of one, and a file that cannot be read or written only costs the 0.08 s.
"""

from __future__ import annotations

import hashlib
import io
import os
import sys
import tempfile
from pathlib import Path

import lark
from lark import Lark

_KEY_LINE_END = b"\n"


def cached_lalr(grammar: str, name: str, **options: object) -> Lark:
    """`Lark(grammar, parser="lalr", **options)`, its tables loaded from the cache if they
    were saved for this grammar and these options; else worked out, and saved for next time."""
    key = _key(grammar, options)
    path = _folder() / f"{name}.lark"
    loaded = _load(path, key)
    if loaded is not None:
        return loaded
    parser = Lark(grammar, parser="lalr", **options)
    _save(parser, path, key)
    return parser


def _key(grammar: str, options: dict[str, object]) -> bytes:
    described = repr(sorted((k, repr(v)) for k, v in options.items()))
    what = "\0".join((grammar, described, lark.__version__, sys.version))
    return hashlib.sha256(what.encode()).hexdigest().encode()


def _folder() -> Path:
    root = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(root) / "teamsynth"


def _load(path: Path, key: bytes) -> Lark | None:
    try:
        with path.open("rb") as f:
            if f.readline() != key + _KEY_LINE_END:
                return None
            return Lark.load(f)
    except Exception:  # missing, unreadable, or from another version: work them out
        return None


def _save(parser: Lark, path: Path, key: bytes) -> None:
    data = io.BytesIO()
    parser.save(data)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(key + _KEY_LINE_END)
                f.write(data.getvalue())
            os.replace(tmp, path)
        except BaseException:
            os.unlink(tmp)
            raise
    except OSError:  # a read-only home: the next process works them out again
        pass
