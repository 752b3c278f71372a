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
    ranks, transition offsets (one more than nodes, absolute), transitions (int array))."""

    def blocks(self) -> Iterator[tuple[int, np.ndarray, list[int], list[int], np.ndarray]]: ...


def _block_texts(nodes: NodeBlocks, width: int) -> Iterator[str]:
    """The node lines json.dumps would write, a block at a time, formatted straight from
    the columns: a block's states and transitions become two long strings, and each line
    takes slices of them."""
    step = max(3 * width - 2, 0)
    count = len(nodes)  # type: ignore[arg-type]
    for first, states, ranks, offsets, trans in nodes.blocks():
        state_text = _states_text(states, width)
        trans_text, ends = _ids_text(trans.astype(np.int64))
        at = np.asarray(offsets) - offsets[0]
        starts = np.asarray(ends)[at]
        begins, stops = starts[:-1].tolist(), np.maximum(starts[1:] - 2, starts[:-1]).tolist()
        lines = [
            f'  "{i}": {{"rank": {rank}, "state": [{state_text[s : s + step]}], '
            f'"trans": [{trans_text[b:e]}]}},'
            for i, rank, s, b, e in zip(
                range(first, first + len(ranks)),
                ranks,
                range(0, step * len(ranks), step) if step else [0] * len(ranks),
                begins,
                stops,
                strict=True,
            )
        ]
        if first + len(lines) == count:
            lines[-1] = lines[-1][:-1]  # no comma after the last node
        yield "\n".join(lines) + "\n" if lines else ""


def _ids_text(ids: np.ndarray) -> tuple[str, list[int]]:
    """`", ".join(map(str, ids))` (ids >= 0) and where each id starts in it (one more
    entry: the length plus 2), written on arrays: every id right-aligned in a fixed-width
    column followed by ", ", then the leading zeros dropped. Columns run along the ids
    (one contiguous row of bytes per digit place), which is what makes it fast."""
    digits = np.searchsorted(_POWERS_OF_TEN, ids, side="right") + 1
    starts = np.concatenate(([0], np.cumsum(digits + 2)))
    width = int(digits.max(initial=1))
    chars = np.empty((width + 2, len(ids)), dtype=np.uint8)
    chars[width] = ord(",")
    chars[width + 1] = ord(" ")
    rest = ids.astype(np.uint64 if width > 9 else np.uint32)  # narrow division is faster
    ten = rest.dtype.type(10)
    for place in reversed(range(width)):
        rest, digit = np.divmod(rest, ten)
        np.add(digit, ord("0"), out=chars[place], casting="unsafe")
    keep = np.ones((width + 2, len(ids)), dtype=bool)
    leading = width - digits
    for place in range(width):
        np.greater_equal(place, leading, out=keep[place])
    return chars.T[keep.T][:-2].tobytes().decode("ascii"), starts.tolist()


_POWERS_OF_TEN = np.array([10**k for k in range(1, 19)], dtype=np.int64)


def _states_text(codes: np.ndarray, width: int) -> str:
    """Every code's "0, 1, ..." list body (first variable from the most significant bit),
    concatenated: 3 * width - 2 characters each."""
    if width == 0:
        return ""
    chars = np.full((len(codes), 3 * width), ord(" "), dtype=np.uint8)
    chars[:, 1::3] = ord(",")
    for j in range(width):
        chars[:, 3 * j] = ord("0") + ((codes >> (width - 1 - j)) & 1)
    return chars[:, : 3 * width - 2].tobytes().decode("ascii")


class ColumnNodes(Sequence[AutomatonNode]):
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

    def __getitem__(self, i):  # type: ignore[override]
        if isinstance(i, slice):
            return tuple(self[j] for j in range(*i.indices(len(self))))
        if i < 0:
            i += len(self)
        if not 0 <= i < len(self):
            raise IndexError(i)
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

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Sequence) or len(other) != len(self):
            return False
        return all(a == b for a, b in zip(self, other, strict=True))

    __hash__ = None  # type: ignore[assignment]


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
