"""Deterministic choices among BDD valuations, in SLUGS's order: declaration order, FALSE first.

Strategies and counterstrategies both use these, so the same input gives the same automaton
on every run and machine whatever CUDD's variable order or memory layout.
"""

from __future__ import annotations

from collections.abc import Iterable

from teamsynth.synth import cudd

#: a valuation as bits, one per variable in declaration order (not a motion state)
BitValues = tuple[int, ...]


def least_valuation(
    mgr: cudd.BDD, u: cudd.Function, names: Iterable[str]
) -> tuple[dict[str, bool], cudd.Function]:
    """The least valuation of `names` (in order, FALSE first) satisfying u, and u under it."""
    values: dict[str, bool] = {}
    for name in names:
        low = mgr.let({name: False}, u)
        if low != mgr.false:
            values[name], u = False, low
        else:
            values[name], u = True, mgr.let({name: True}, u)
    return values, u


def sorted_valuations(mgr: cudd.BDD, u: cudd.Function, names: tuple[str, ...]) -> list[BitValues]:
    """Every valuation of `names` satisfying u (u mentions only those), in lexicographic order."""
    return [decode(c, len(names)) for c in sorted_codes(mgr, u, names)]


def decode(code: int, width: int) -> BitValues:
    """The valuation a code stands for: bit width-1-i holds variable i."""
    return tuple((code >> (width - 1 - i)) & 1 for i in range(width))


def sorted_codes(mgr: cudd.BDD, u: cudd.Function, names: tuple[str, ...]) -> list[int]:
    """`sorted_valuations` as integers, the first name most significant (same order).

    Collects the BDD's paths to TRUE as cubes, once per shared node (dd's `pick_iter`
    builds a dict per minterm, which made it most of the extraction time), then expands the
    variables a cube leaves free.
    """
    if u == mgr.false:
        return []
    width = len(names)
    bit = {name: 1 << (width - 1 - i) for i, name in enumerate(names)}
    memo: dict[cudd.Function, list[tuple[int, int]]] = {mgr.true: [(0, 0)], mgr.false: []}
    full = (1 << width) - 1
    codes = [c for mask, value in _cubes(u, bit, memo) for c in _expand(value, ~mask & full)]
    codes.sort()
    return codes


def _cubes(
    f: cudd.Function, bit: dict[str, int], memo: dict[cudd.Function, list[tuple[int, int]]]
) -> list[tuple[int, int]]:
    """(mask of fixed bits, their values) for every path of f to TRUE, memoised per node.

    A module function, not a closure: a recursive closure is a reference cycle, and the
    BDDs in its memo would then be freed by the cyclic collector, possibly after their
    manager (which dd.cudd reports as an error).
    """
    if f in memo:
        return memo[f]
    low, high = (~f.low, ~f.high) if f.negated else (f.low, f.high)
    b = bit[f.var]
    out = [(mask | b, value) for mask, value in _cubes(low, bit, memo)]
    out += [(mask | b, value | b) for mask, value in _cubes(high, bit, memo)]
    memo[f] = out
    return out


def _expand(value: int, free: int) -> list[int]:
    """`value` with every combination of the `free` bits."""
    out = [value]
    while free:
        low = free & -free
        out += [v | low for v in out]
        free ^= low
    return out
