"""Deterministic choices among BDD valuations, in SLUGS's order: declaration order, FALSE first.

Strategies and counterstrategies both use these, so the same input gives the same automaton
on every run and machine whatever CUDD's variable order or memory layout.
"""

from __future__ import annotations

from collections.abc import Iterable

from teamsynth.synth import cudd

State = tuple[int, ...]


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


def sorted_valuations(mgr: cudd.BDD, u: cudd.Function, names: tuple[str, ...]) -> list[State]:
    """Every valuation of `names` satisfying u (u mentions only those), in lexicographic order."""
    if u == mgr.false:
        return []
    picks = mgr.pick_iter(u, care_vars=set(names))
    return sorted(tuple(int(p[n]) for n in names) for p in picks)
