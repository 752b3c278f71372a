"""JSON automata in SLUGS's schema: {"version", "slugs", "variables", "nodes"}.

Node ids are the keys of "nodes" ("0", "1", ...); SLUGS numbers the initial states first.
teamsynth adds one key of its own, "teamsynth", for what SLUGS does not record (how many
nodes are initial, the semantics, decoded integers, the spec's hash); readers of SLUGS's
own files simply find it absent.
"""

from __future__ import annotations

import io
import json
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np

from teamsynth.errors import AutomatonFormatError, Location
from teamsynth.io import write_atomically
from teamsynth.slugs.automaton_reader import NodeArrays, read_node_arrays


@dataclass(frozen=True)
class AutomatonNode:
    rank: int
    state: tuple[int, ...]
    trans: tuple[int, ...]


@dataclass(frozen=True)
class Automaton:
    """An explicit strategy. `nodes[i]` is node i; `initial` nodes 0..initial-1 (None: unknown).

    `nodes` is a tuple, or for a large extracted strategy a sequence that makes each node
    when it is read (see synth.exploration.StrategyNodes).
    """

    variables: tuple[str, ...]
    nodes: Sequence[AutomatonNode]
    initial: int | None = None
    version: int = 0
    slugs: str = "0.0.1"
    meta: Mapping[str, Any] = field(default_factory=dict)

    def valuation(self, node: int) -> dict[str, bool]:
        return dict(zip(self.variables, map(bool, self.nodes[node].state), strict=True))


def automaton_to_json(a: Automaton) -> str:
    """Deterministic JSON text: same automaton, same bytes."""
    return "".join(automaton_json_chunks(a))


def write_automaton(path: str | Path, a: Automaton) -> None:
    """`automaton_to_json` written to `path` block by block (atomically), never whole in
    memory: a large strategy's text runs to gigabytes."""
    write_atomically(Path(path), automaton_json_chunks(a))


def automaton_json_chunks(a: Automaton) -> Iterator[str]:
    """`automaton_to_json`'s text in pieces: the header, then blocks of node lines."""
    meta = dict(a.meta)
    if a.initial is not None:
        meta["initial_nodes"] = a.initial
    doc: dict[str, Any] = {"version": a.version, "slugs": a.slugs, "variables": list(a.variables)}
    if meta:
        doc["teamsynth"] = meta
    yield json.dumps(doc, sort_keys=False)[:-1] + ', "nodes": {\n'
    if isinstance(a.nodes, NodeBlocks):
        yield from _block_texts(a.nodes, len(a.variables))
        yield "}}\n"
        return
    last = len(a.nodes) - 1
    lines = (
        f'  "{i}": '
        + json.dumps({"rank": n.rank, "state": list(n.state), "trans": list(n.trans)})
        + ("," if i < last else "")
        for i, n in enumerate(a.nodes)
    )
    block: list[str] = []
    for line in lines:
        block.append(line)
        if len(block) == 4096:
            yield "\n".join(block) + "\n"
            block = []
    yield "".join(line + "\n" for line in block) + "}}\n"


@runtime_checkable
class NodeBlocks(Protocol):
    """Nodes (a sequence) that can also be read in blocks of columns, as a large strategy
    keeps them: (first id, state codes (int64 array, first variable most significant),
    ranks, transition offsets (one more than nodes, absolute), transitions: int arrays, or for
    ranks and offsets lists)."""

    def blocks(
        self,
    ) -> Iterator[tuple[int, np.ndarray, Sequence[int], Sequence[int], np.ndarray]]: ...


def _block_texts(nodes: NodeBlocks, width: int) -> Iterator[str]:
    """The node lines json.dumps would write, a block at a time, formatted straight from
    the columns (see `_block_lines`)."""
    count = len(nodes)  # type: ignore[arg-type]
    for first, states, ranks, offsets, trans in nodes.blocks():
        last = first + len(states) == count
        yield _block_lines(
            first, states, np.asarray(ranks), np.asarray(offsets, np.int64), trans, width, last
        )


#: the fixed text of a node line, around its id, rank, state and transitions
_LINE = ('  "', '": {"rank": ', ', "state": [', '], "trans": [', "]},\n")


def _block_lines(
    first: int,
    states: np.ndarray,
    ranks: np.ndarray,
    offsets: np.ndarray,
    trans: np.ndarray,
    width: int,
    last: bool,
) -> str:
    """The lines of nodes first, first + 1, ... of a block, with no Python step per node.

    Every piece of text goes in a cell of one byte matrix, numbers right-aligned after NUL
    bytes: a line is its head (id, rank and state, in cells of the block's one width), a
    cell per transition (the id and ", ") and a tail cell. The cells are laid in line
    order, then every NUL is dropped at once (the JSON text has none).
    """
    n = len(states)
    if n == 0:
        return ""
    degree = np.diff(offsets)
    local = offsets[:-1] - offsets[0]  # each line's first transition in `trans`
    cell = max(len(str(int(trans.max(initial=0)))) + 2, len(_LINE[4]))  # the tail fits too
    trans_cells = _number_cells(trans, cell - 2, ", ")
    trans_cells[local[degree > 0] + degree[degree > 0] - 1, -2:] = 0  # none after the last
    head = _head_cells(first, states, ranks, width, cell)
    tail = np.zeros((n, cell), dtype=np.uint8)
    tail[:, : len(_LINE[4])] = _bytes(_LINE[4])
    if last:
        tail[-1, 2] = 0  # no comma after the file's last node
    per_head = head.shape[1] // cell
    lines = np.zeros((n * (per_head + 1) + len(trans), cell), dtype=np.uint8)
    line_start = np.arange(n) * (per_head + 1) + local
    # cells moved as items of `cell` bytes each, not as rows of a matrix (faster)
    items = _cell_items(lines)
    items[(line_start[:, None] + np.arange(per_head)).ravel()] = _cell_items(head, cell)
    trans_at = np.arange(len(trans)) + np.repeat(line_start + per_head - local, degree)
    items[trans_at] = _cell_items(trans_cells)
    items[line_start + per_head + degree] = _cell_items(tail)
    flat = items.view(np.uint8)
    return flat[flat != 0].tobytes().decode("ascii")


def _head_cells(
    first: int, states: np.ndarray, ranks: np.ndarray, width: int, cell: int
) -> np.ndarray:
    """Each line's text up to its first transition, NUL-padded to a whole number of cells."""
    n = len(states)
    pieces = [
        _literal(_LINE[0], n),
        _number_cells(np.arange(first, first + n), len(str(first + n - 1))),
        _literal(_LINE[1], n),
        _number_cells(ranks, len(str(int(ranks.max())))),
        _literal(_LINE[2], n),
        _states_cells(states, width),
        _literal(_LINE[3], n),
    ]
    used = sum(p.shape[1] for p in pieces)
    pieces.append(np.zeros((n, -used % cell), dtype=np.uint8))
    return np.concatenate(pieces, axis=1)


def _cell_items(matrix: np.ndarray, cell: int | None = None) -> np.ndarray:
    """A byte matrix's cells (its rows, or `cell` bytes each) as one array of items."""
    # (np.concatenate may lay a small matrix out by columns)
    return np.ascontiguousarray(matrix).view(f"V{cell or matrix.shape[1]}").ravel()


def _bytes(text: str) -> np.ndarray:
    return np.frombuffer(text.encode("ascii"), dtype=np.uint8)


def _literal(text: str, n: int) -> np.ndarray:
    return np.broadcast_to(_bytes(text), (n, len(text)))


def _number_cells(values: np.ndarray, digits: int, suffix: str = "") -> np.ndarray:
    """A row per value (>= 0, at most `digits` digits): its decimal digits right-aligned
    after NUL bytes, then `suffix`."""
    cells = np.zeros((len(values), digits + len(suffix)), dtype=np.uint8)
    cells[:, digits:] = _bytes(suffix)
    rest = values.astype(np.uint64 if digits > 9 else np.uint32)  # narrow division is faster
    for place in reversed(range(digits)):
        higher = rest // 10
        digit = np.subtract(rest, higher * 10).astype(np.uint8) + ord("0")
        if place < digits - 1:
            digit *= rest != 0  # nothing left at this place: a leading zero, no digit
        cells[:, place] = digit
        rest = higher
    return cells


def _states_cells(codes: np.ndarray, width: int) -> np.ndarray:
    """Every code's "0, 1, ..." list body (first variable from the most significant bit):
    3 * width - 2 characters a row."""
    if width == 0:
        return np.zeros((len(codes), 0), dtype=np.uint8)
    chars = np.full((len(codes), 3 * width), ord(" "), dtype=np.uint8)
    chars[:, 1::3] = ord(",")
    for j in range(width):
        chars[:, 3 * j] = ord("0") + ((codes >> (width - 1 - j)) & 1)
    return chars[:, : 3 * width - 2]


class NodeSequence(Sequence[AutomatonNode]):
    """Nodes made into AutomatonNodes only when asked for: indexing (negative indices and
    slices as for a tuple) here, what one node is in `_at`."""

    def __getitem__(self, i):
        if isinstance(i, slice):
            return tuple(self[j] for j in range(*i.indices(len(self))))
        if i < 0:
            i += len(self)
        if not 0 <= i < len(self):
            raise IndexError(i)
        return self._at(i)

    def _at(self, i: int) -> AutomatonNode:
        """Node i, for 0 <= i < len(self)."""
        raise NotImplementedError

    # equal to any sequence of the same nodes, a tuple included, as a tuple would be
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Sequence) or len(other) != len(self):
            return False
        return all(a == b for a, b in zip(self, other, strict=True))

    __hash__ = None  # type: ignore[assignment]


class ColumnNodes(NodeSequence):
    """Nodes held as the reader fills them, in arrays (see automaton_reader.NodeArrays:
    `bits` one row per variable, successors as offsets and targets); an AutomatonNode is
    made when one is asked for, so a large strategy costs a few bytes a node, not a few
    hundred."""

    def __init__(self, bits: np.ndarray, ranks: np.ndarray, offsets: np.ndarray, targets):
        self.bits = bits
        self.ranks = ranks
        self.offsets = offsets
        self.targets = targets

    def __len__(self) -> int:
        return len(self.ranks)

    def _at(self, i: int) -> AutomatonNode:
        succ = self.targets[self.offsets[i] : self.offsets[i + 1]]
        return AutomatonNode(
            int(self.ranks[i]), tuple(self.bits[:, i].tolist()), tuple(succ.tolist())
        )

    def __iter__(self) -> Iterator[AutomatonNode]:
        for begin in range(0, len(self), 1 << 12):
            end = min(len(self), begin + (1 << 12))
            states = self.bits[:, begin:end].T.tolist()
            first = int(self.offsets[begin])
            succ = self.targets[first : self.offsets[end]].tolist()
            bounds = (self.offsets[begin : end + 1] - first).tolist()
            for k, rank in enumerate(self.ranks[begin:end].tolist()):
                yield AutomatonNode(rank, tuple(states[k]), tuple(succ[bounds[k] : bounds[k + 1]]))


def automaton_from_json(text: str, source: str = "<automaton>") -> Automaton:
    """Read SLUGS's or teamsynth's JSON automaton; errors name the offending node."""
    return _automaton(read_node_arrays(io.BytesIO(text.encode("utf-8")), source))


def read_automaton(path: str | Path) -> Automaton:
    """`automaton_from_json` of a file, read a window at a time (see automaton_reader)."""
    try:
        stream = open(path, "rb")
    except OSError as e:
        raise AutomatonFormatError(f"cannot read file: {e.strerror}", Location(str(path))) from e
    with stream:
        return _automaton(read_node_arrays(stream, str(path)))


def _automaton(read: NodeArrays) -> Automaton:
    doc = read.header
    meta = doc.get("teamsynth", {})
    initial = meta.get("initial_nodes")
    return Automaton(
        variables=tuple(doc["variables"]),
        nodes=ColumnNodes(read.bits, read.ranks, read.offsets, read.targets),
        initial=initial if isinstance(initial, int) else None,
        version=doc.get("version", 0),
        slugs=doc.get("slugs", ""),
        meta={k: v for k, v in meta.items() if k != "initial_nodes"},
    )
