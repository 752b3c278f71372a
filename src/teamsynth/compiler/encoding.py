"""Integers over SLUGS's bits, both ways: `x@0.MIN.MAX`, `x@1`, … hold x − MIN, least
significant bit first; a name without `@` is a boolean. Used to read automata and to build
valuations for evaluating compiled formulas."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from teamsynth.errors import check
from teamsynth.slugs.automaton import Automaton


def _split(bit: str) -> tuple[str, int, int | None]:
    """(integer name, bit index, MIN or None); bit index −1 for a boolean."""
    if "@" not in bit:
        return bit, -1, None
    name, rest = bit.split("@", 1)
    parts = rest.split(".")
    return name, int(parts[0]), int(parts[1]) if len(parts) > 1 else None


def decode(variables: Sequence[str], state: Sequence[int | bool]) -> dict[str, int | bool]:
    """The integer and boolean values of one automaton state (`variables` are bit names)."""
    values: dict[str, int | bool] = {}
    low: dict[str, int] = {}
    for bit, value in zip(variables, state, strict=True):
        name, index, minimum = _split(bit)
        if index < 0:
            values[name] = bool(value)
            continue
        if minimum is not None:
            low[name] = minimum
        values[name] = int(values.get(name, 0)) | (int(bool(value)) << index)
    for name, minimum in low.items():
        values[name] = int(values[name]) + minimum
    return values


def encode(
    variables: Sequence[str], values: Mapping[str, int | bool], primed: bool = False
) -> dict[str, bool]:
    """A valuation of the bits in `variables` (primed names when `primed`) from `values`."""
    low = {n: m for n, _, m in map(_split, variables) if m is not None}
    out: dict[str, bool] = {}
    tick = "'" if primed else ""
    for bit in variables:
        name, index, _ = _split(bit)
        value = values[name]
        if index < 0:
            out[bit + tick] = bool(value)
        else:
            code = int(value) - low[name]
            check(code >= 0, f"{name} = {value} is below its range")
            out[bit + tick] = bool(code >> index & 1)
    return out


def automaton_values(automaton: Automaton) -> tuple[dict[str, int | bool], ...]:
    """Decoded values of every node of an automaton, by node id."""
    return tuple(decode(automaton.variables, n.state) for n in automaton.nodes)
