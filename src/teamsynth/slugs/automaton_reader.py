"""Reading a JSON automaton (SLUGS's schema, any valid layout) into arrays, a window at a time.

A large strategy's file runs to gigabytes, and `json.load` would hold each of its nodes as
Python dicts and lists, many times the file's size. This reader keeps a window of the text
and fills flat arrays as it goes, by one of two routes that give the same arrays:

- runs of node lines in the layout teamsynth writes, one node a line
  (`  "7": {"rank": 0, "state": [0, 1], "trans": [3, 4]},`), are checked against that
  layout and converted a block at a time on numpy arrays;
- anything else (SLUGS's own layout, other spacing or key order, escapes, a last node
  without a comma, a malformed node) is read one node at a time by json's decoder
  (`raw_decode`), which also gives syntax errors their line and column.

The schema checks, and their wording, are the same whichever route a node took; they are
made once the whole text has been read, so that (as with `json.loads`) a syntax error
anywhere comes before a schema error, and a node's ids can be checked against the count.
"""

from __future__ import annotations

import codecs
import json
from dataclasses import dataclass
from typing import Any, BinaryIO

import numpy as np

from teamsynth.errors import AutomatonFormatError, Location
from teamsynth.graphs import gather

#: characters read from the file at a time
CHUNK = 1 << 22
#: node lines converted per block (the block's temporaries are a few times its size)
_FAST_BLOCK = 1 << 22
#: bytes of each piece of a column being read (above the allocator's mmap threshold)
_PIECE = 1 << 26
#: slow-route nodes gathered before they are turned into arrays
_PENDING = 1 << 12
_WHITESPACE = " \t\n\r"
_DECODER = json.JSONDecoder()
#: node ids are stored in int32: no file holds 2**31 nodes, and a larger id is out of range
_ID_CEILING = np.iinfo(np.int32).max
_DIGITS_TO_SPACES = bytes(c if 48 <= c <= 57 else 32 for c in range(256))


@dataclass(frozen=True)
class NodeArrays:
    """What the reader returns: the top level's other keys and the nodes, ordered by id.

    `bits[v, i]` is variable v's value at node i (one row per variable, so that a
    variable's values over all nodes are contiguous); node i's successors are
    `targets[offsets[i]:offsets[i + 1]]`."""

    header: dict[str, Any]
    bits: np.ndarray  # uint8, variables × nodes
    ranks: np.ndarray  # int64
    offsets: np.ndarray  # int64, nodes + 1
    targets: np.ndarray  # int32


def read_node_arrays(stream: BinaryIO, source: str) -> NodeArrays:
    """Parse the automaton in `stream` (UTF-8 bytes); AutomatonFormatError when it is not
    JSON or not SLUGS's schema, located at `source`."""
    text = _Text(stream, source)
    header, nodes = _top_level(text)
    return _checked(header, nodes, Location(source))


# ----------------------------------------------------------------------------------------
# The text window and JSON's punctuation


class _Text:
    """`buf[pos:]` is the text not yet parsed; what lies before `buf` is only counted
    (its lines, where its last line began), for the line and column of an error."""

    def __init__(self, stream: BinaryIO, source: str):
        self.stream = stream
        self.source = source
        self.decoder = codecs.getincrementaldecoder("utf-8")()
        self.bytes_read = 0
        self.buf = ""
        self.pos = 0
        self.eof = False
        self.base = 0  # characters before buf
        self.lines_before = 0
        self.last_newline = -1  # absolute index of the last newline before buf

    def fill(self, ahead: int = CHUNK) -> None:
        """Make `ahead` characters available after pos (fewer only at the end)."""
        while not self.eof and len(self.buf) - self.pos < ahead:
            done = self.buf[: self.pos]
            newlines = done.count("\n")
            if newlines:
                self.lines_before += newlines
                self.last_newline = self.base + done.rindex("\n")
            self.base += self.pos
            raw = self.stream.read(CHUNK)
            pending = len(self.decoder.getstate()[0])
            try:
                more = self.decoder.decode(raw, final=not raw)
            except UnicodeDecodeError as e:
                at = self.bytes_read - pending + e.start
                raise AutomatonFormatError(
                    f"not a text file (byte {at} is not UTF-8)", Location(self.source)
                ) from e
            self.bytes_read += len(raw)
            self.eof = not raw
            self.buf = self.buf[self.pos :] + more
            self.pos = 0

    def error(self, message: str, at: int | None = None) -> AutomatonFormatError:
        """`message` located at buf[at] (default: pos), as json.loads locates it."""
        at = self.pos if at is None else at
        line = self.lines_before + self.buf.count("\n", 0, at) + 1
        newline = self.buf.rfind("\n", 0, at)
        col = at - newline if newline >= 0 else self.base + at - self.last_newline
        return AutomatonFormatError(f"not JSON: {message}", Location(self.source, line, col))

    def peek(self) -> str:
        """The next character that is not whitespace ('' at the end); pos moves onto it."""
        while True:
            self.fill(1)
            buf, pos = self.buf, self.pos
            while pos < len(buf) and buf[pos] in _WHITESPACE:
                pos += 1
            self.pos = pos
            if pos < len(buf) or self.eof:
                return buf[pos] if pos < len(buf) else ""

    def value(self) -> Any:
        """The JSON value at pos (read whole: the window grows until it holds it)."""
        self.peek()
        ahead = CHUNK
        while True:
            self.fill(ahead)
            try:
                value, end = _DECODER.raw_decode(self.buf, self.pos)
            except json.JSONDecodeError as e:
                if self.eof or not _cut_off(e, len(self.buf)):
                    raise self.error(e.msg, e.pos) from e
                ahead *= 2
                continue
            if end == len(self.buf) and not self.eof and isinstance(value, int | float):
                ahead *= 2  # a number at the window's end may go on
                continue
            self.pos = end
            return value

    def key(self) -> str:
        if self.peek() != '"':
            raise self.error("Expecting property name enclosed in double quotes")
        key = self.value()
        if self.peek() != ":":
            raise self.error("Expecting ':' delimiter")
        self.pos += 1
        return key

    def after_member(self) -> bool:
        """Past the ',' (True) or the '}' (False) that follows an object's member."""
        c = self.peek()
        if c not in (",", "}"):
            raise self.error("Expecting ',' delimiter")
        self.pos += 1
        return c == ","


def _cut_off(e: json.JSONDecodeError, end: int) -> bool:
    """Whether the error may only mean that the value goes on past the window's end: the
    decoder then stops within a few characters of it, or in a string left open."""
    return e.pos >= end - 8 or e.msg.startswith("Unterminated string")


def _top_level(text: _Text) -> tuple[Any, _Nodes | None]:
    """The top-level value, with "nodes" (when an object) read into a _Nodes instead."""
    if text.peek() != "{":
        doc = text.value()
    else:
        text.pos += 1
        doc, nodes = {}, None
        more = text.peek() != "}"
        if not more:
            text.pos += 1
        while more:
            key = text.key()
            if key == "nodes" and text.peek() == "{":
                text.pos += 1
                nodes = _read_nodes(text, _width_of(doc.get("variables")))
                doc.pop("nodes", None)
            else:
                doc[key] = text.value()
                if key == "nodes":
                    nodes = None
            more = text.after_member()
    if text.peek() != "":
        raise text.error("Extra data")
    return doc, (nodes if isinstance(doc, dict) else None)


def _width_of(variables: Any) -> int | None:
    ok = isinstance(variables, list) and all(isinstance(v, str) for v in variables)
    return len(variables) if ok else None


# ----------------------------------------------------------------------------------------
# The nodes object


def _read_nodes(text: _Text, width: int | None) -> _Nodes:
    """The members of "nodes" (pos just past its '{'), each by the fast or the slow route."""
    nodes = _Nodes()
    first = True
    backoff, fast_after = 1, 0  # after a miss, the fast route waits for a few nodes
    while True:
        text.fill()
        if (
            width is not None
            and nodes.count >= fast_after
            and text.buf.startswith('\n  "', text.pos)
        ):
            end = text.buf.rfind("\n", text.pos + 1, text.pos + _FAST_BLOCK)
            if end > 0:
                used = nodes.add_lines(text.buf[text.pos : end], width)
                text.pos += used
                if used:
                    first, backoff = False, 1
                    continue
            fast_after, backoff = nodes.count + backoff, min(2 * backoff, 1 << 12)
        if first and text.peek() == "}":
            text.pos += 1
            break
        key = text.key()
        nodes.add(key, text.value())
        first = False
        if not text.after_member():
            break
    return nodes


class _Nodes:
    """The nodes in file order: ids, ranks, states (flat, with their lengths), successors.

    A node that breaks the schema in a way the count and width cannot tell (not an object,
    a state that is not a list of 0/1, ...) is kept as a row too, and `first_fault` says
    what is wrong with the first such node, so that the first bad node can be named at the end.
    """

    def __init__(self) -> None:
        self.parts = {k: _Column(dtype) for k, dtype in _DTYPES.items()}
        self.pending: dict[str, list[Any]] = {k: [] for k in self.parts}
        self.count = 0
        self.keys: dict[int, str] = {}  # row -> key, where the key is not the id's digits
        self.first_fault: tuple[int, frozenset[str]] | None = None

    def add(self, key: str, node: Any) -> None:
        """One node as json decoded it."""
        row = self.count
        node_id = int(key) if key.isascii() and key.isdigit() else -1
        if str(node_id) != key:
            self.keys[row] = key
        faults = set()
        state: list[int] = []
        trans: list[int] = []
        rank = 0
        if not isinstance(node, dict) or not {"rank", "state", "trans"} <= node.keys():
            faults.add("keys")
        else:
            state, trans, rank = node["state"], node["trans"], node["rank"]
            if not isinstance(state, list) or any(
                type(v) is not int or v not in (0, 1) for v in state
            ):
                faults.add("state")
                state = []
            if not isinstance(trans, list) or any(type(t) is not int or t < 0 for t in trans):
                faults.add("trans")
                trans = []
            if type(rank) is not int:
                faults.add("rank")
                rank = 0
            elif not -(2**63) <= rank < 2**63:
                faults.add("rank size")
                rank = 0
        if faults and self.first_fault is None:
            self.first_fault = (row, frozenset(faults))
        p = self.pending
        p["ids"].append(min(node_id, _ID_CEILING))
        p["ranks"].append(rank)
        p["states"].extend(state)
        p["lengths"].append(len(state))
        p["degrees"].append(len(trans))
        p["targets"].extend(min(t, _ID_CEILING) for t in trans)
        self.count += 1
        if len(p["ids"]) >= _PENDING:
            self.flush()

    def flush(self) -> None:
        for k, dtype in _DTYPES.items():
            if self.pending[k]:
                self.parts[k].append(np.array(self.pending[k], dtype=dtype))
                self.pending[k] = []

    def add_lines(self, block: str, width: int) -> int:
        """Read the longest run of node lines in teamsynth's layout at the start of
        `block` (whole lines, each starting with its newline); the characters used."""
        got = _layout_lines(block, width)
        if got is None:
            return 0
        used, ids, ranks, states, degrees, targets = got
        self.flush()
        for k, v in (("ids", ids), ("ranks", ranks), ("states", states.reshape(-1)),
                     ("degrees", degrees), ("targets", targets)):  # fmt: skip
            self.parts[k].append(v)
        self.parts["lengths"].append(np.full(len(ids), width, dtype=np.int64))
        self.count += len(ids)
        return used

    def arrays(self) -> dict[str, np.ndarray]:
        """Each column in one array."""
        self.flush()
        return {k: self.parts.pop(k).join() for k in list(self.parts)}


class _Column:
    """An array that grows at its end, kept in pieces of _PIECE bytes: pieces that large
    are mapped from the system on their own, so that the memory of each one goes back as
    soon as it is let go (small blocks would stay in the allocator's heap), and `join`
    never holds the column twice."""

    def __init__(self, dtype: type):
        self.dtype = np.dtype(dtype)
        self.pieces: list[np.ndarray] = []
        self.used = 0  # of the last piece

    def append(self, values: np.ndarray) -> None:
        while len(values):
            if not self.pieces or self.used == len(self.pieces[-1]):
                # pieces double up to _PIECE bytes: a small automaton takes small ones
                size = 2 * len(self.pieces[-1]) if self.pieces else 1 << 12
                self.pieces.append(np.empty(min(size, _PIECE // self.dtype.itemsize), self.dtype))
                self.used = 0
            take = min(len(self.pieces[-1]) - self.used, len(values))
            self.pieces[-1][self.used : self.used + take] = values[:take]
            self.used += take
            values = values[take:]

    def join(self) -> np.ndarray:
        """The whole column; the pieces are copied last first and let go one by one."""
        if self.pieces:
            self.pieces[-1] = self.pieces[-1][: self.used]
        out = np.empty(sum(len(p) for p in self.pieces), dtype=self.dtype)
        end = len(out)
        while self.pieces:
            piece = self.pieces.pop()
            out[end - len(piece) : end] = piece
            end -= len(piece)
            del piece
        return out


_DTYPES = {
    "ids": np.int64,
    "ranks": np.int64,
    "states": np.uint8,
    "lengths": np.int64,
    "degrees": np.int64,
    "targets": np.int32,
}


def _template(width: int) -> tuple[bytes, bytes]:
    """A node line as teamsynth writes it, every number written as one 'D': the part up to
    the successors, and the part after them."""
    state = b", ".join([b"D"] * width)
    return b'\n  "D": {"rank": D, "state": [' + state + b'], "trans": [', b"]},"


def _layout_lines(block: str, width: int):
    """(characters used, ids, ranks, states, degrees, targets) of the lines at the start of
    `block` that are in teamsynth's layout (numbers without sign, leading zero or more
    than 18 digits; state values 0/1); None when the first one is not."""
    raw = np.frombuffer(block.encode("ascii", "replace"), dtype=np.uint8)  # one byte a char
    digit = (raw - np.uint8(48)) < 10
    starts = digit.copy()
    starts[1:] &= ~digit[:-1]
    ends = digit.copy()
    ends[:-1] &= ~digit[1:]
    # the line with every number squeezed to one 'D': a fixed head, successors, a fixed tail
    keep = ~digit | starts
    squeezed = raw[keep]
    squeezed[starts[keep]] = ord("D")
    head, tail = _template(width)
    line_at = np.flatnonzero(squeezed == 10)
    length = np.diff(np.append(line_at, len(squeezed)))
    middle = length - len(head) - len(tail)
    ok = (middle >= 0) & ((middle == 0) | (middle % 3 == 1))
    lines = len(line_at)
    rows = np.flatnonzero(ok)
    heads = squeezed[line_at[rows, None] + np.arange(len(head))] == np.frombuffer(head, np.uint8)
    tails = squeezed[(line_at + length)[rows, None] - len(tail) + np.arange(len(tail))]
    ok[rows] = heads.all(axis=1) & (tails == np.frombuffer(tail, np.uint8)).all(axis=1)
    rows = np.flatnonzero(ok)
    span = middle[rows]
    first = np.repeat(line_at[rows] + len(head), span)
    offset = np.arange(len(first)) - np.repeat(np.cumsum(span) - span, span)
    pattern = np.frombuffer(b"D, ", np.uint8)
    wrong = squeezed[first + offset] != pattern[offset % 3]
    ok[rows[np.unique(np.repeat(np.arange(len(rows)), span)[wrong])]] = False
    # numbers: no leading zero, at most 18 digits (int64 holds them)
    run_start, run_end = np.flatnonzero(starts), np.flatnonzero(ends)
    bad_run = ((run_end - run_start) >= 18) | ((raw[run_start] == 48) & (run_end > run_start))
    raw_lines = np.flatnonzero(raw == 10)
    ok[np.searchsorted(raw_lines, run_start[bad_run], side="right") - 1] = False
    good = int(np.argmin(ok)) if not ok.all() else lines
    if good == 0:
        return None
    used = int(raw_lines[good]) if good < lines else len(raw)
    numbers = np.fromstring(raw[:used].tobytes().translate(_DIGITS_TO_SPACES), np.int64, sep=" ")
    degrees = (middle[:good] + 2) // 3
    per_line = 2 + width + degrees
    begin = np.cumsum(per_line) - per_line
    states = numbers[begin[:, None] + 2 + np.arange(width)]
    bits_ok = (states <= 1).all(axis=1)
    if not bits_ok.all():
        good = int(np.argmin(bits_ok))
        if good == 0:
            return None
        used = int(raw_lines[good])
        states, degrees, begin = states[:good], degrees[:good], begin[:good]
    where = np.repeat(begin + 2 + width, degrees) + (
        np.arange(int(degrees.sum())) - np.repeat(np.cumsum(degrees) - degrees, degrees)
    )
    targets = np.minimum(numbers[where], _ID_CEILING).astype(np.int32)
    return used, numbers[begin], numbers[begin + 1], states.astype(np.uint8), degrees, targets


# ----------------------------------------------------------------------------------------
# The schema


def _checked(doc: Any, nodes: _Nodes | None, loc: Location) -> NodeArrays:
    """The schema's checks, in the order (and words) of the dict-based reader before it."""
    if not isinstance(doc, dict):
        raise AutomatonFormatError("expected a JSON object at the top", loc)
    for key in ("variables", "nodes"):
        if key not in doc and not (key == "nodes" and nodes is not None):
            raise AutomatonFormatError(f"missing key '{key}' (SLUGS's schema)", loc)
    width = _width_of(doc["variables"])
    if width is None:
        raise AutomatonFormatError("'variables' must be a list of names", loc)
    if nodes is None:
        raise AutomatonFormatError("'nodes' must be an object keyed by node id", loc)
    a = nodes.arrays()
    count = len(a["ids"])
    _check_nodes(nodes, a, width, loc)
    meta = doc.get("teamsynth", {})
    if not isinstance(meta, dict):
        raise AutomatonFormatError("'teamsynth' must be an object", loc)
    ids = a["ids"]
    offsets = np.concatenate(([0], np.cumsum(a["degrees"])))
    states = a["states"].reshape(count, width)
    ranks, targets = a["ranks"], a["targets"]
    if not np.array_equal(ids, np.arange(count)):  # listed out of order: sort by id
        order = np.argsort(ids, kind="stable")
        states, ranks = states[order], ranks[order]
        targets = gather(offsets, targets, order)
        offsets = np.concatenate(([0], np.cumsum(a["degrees"][order])))
    return NodeArrays(
        header=doc,
        bits=np.ascontiguousarray(states.T),
        ranks=ranks,
        offsets=offsets,
        targets=targets,
    )


def _check_nodes(nodes: _Nodes, a: dict[str, np.ndarray], width: int, loc: Location) -> None:
    """Raise for the first node (in file order) that breaks the schema, naming what."""
    ids, count = a["ids"], len(a["ids"])
    bad_key = (ids < 0) | (ids >= count)
    bad_state = a["lengths"] != width
    bad_trans = np.zeros(count, dtype=bool)
    has = np.flatnonzero(a["degrees"])
    if len(has):
        offsets = np.concatenate(([0], np.cumsum(a["degrees"])))
        bad_trans[has] = np.maximum.reduceat(a["targets"], offsets[has]) >= count
    duplicate = np.zeros(count, dtype=bool)
    valid = np.flatnonzero(~bad_key)
    if len(valid) and not np.array_equal(ids, np.arange(count)):  # in order: all distinct
        order = valid[np.argsort(ids[valid], kind="stable")]
        again = ids[order][1:] == ids[order][:-1]
        duplicate[order[1:][again]] = True
    suspects = np.flatnonzero(bad_key | bad_state | bad_trans | duplicate)
    row = int(suspects[0]) if len(suspects) else count
    faults: frozenset[str] = frozenset()
    if nodes.first_fault is not None and nodes.first_fault[0] <= row:
        row, faults = nodes.first_fault
    if row == count:
        return
    key = nodes.keys.get(row, str(int(ids[row])))
    where = f"node {key}"
    if bad_key[row]:
        message = f"node id '{key}' is not in 0..{count - 1}"
    elif "keys" in faults:
        message = f"{where}: needs 'rank', 'state' and 'trans'"
    elif "state" in faults or bad_state[row]:
        message = f"{where}: 'state' must hold {width} values 0/1"
    elif "trans" in faults or bad_trans[row]:
        message = f"{where}: 'trans' must list node ids 0..{count - 1}"
    elif "rank" in faults:
        message = f"{where}: 'rank' must be an integer"
    elif "rank size" in faults:
        message = f"{where}: 'rank' must lie in -2**63..2**63-1"
    else:
        message = f"node id '{key}' appears twice"
    raise AutomatonFormatError(message, loc)
