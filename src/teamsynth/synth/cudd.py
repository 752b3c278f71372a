"""The one adapter around dd.cudd: everything outside dd's common BDD interface lives here.

One manager per symbolic spec (per agent, kept for resynthesis): handles of two managers
must never meet, so every BDD here is created through the SymbolicSpec that owns it.
"""

from __future__ import annotations

from dd import cudd

BDD = cudd.BDD
Function = cudd.Function


#: CUDD's default computed-table size costs ~25 ms to allocate per manager, which dominates
#: small specs; CUDD grows the table on its own when the hit rate calls for it.
INITIAL_CACHE_SLOTS = 2**12


def new_manager(reorder: bool) -> cudd.BDD:
    mgr = cudd.BDD(initial_cache_size=INITIAL_CACHE_SLOTS)
    mgr.configure(reordering=reorder)
    return mgr


def and_exists(u: cudd.Function, v: cudd.Function, qvars: set[str]) -> cudd.Function:
    """∃ qvars. u ∧ v in one CUDD pass (no intermediate conjunction)."""
    return cudd.and_exists(u, v, qvars)


def set_order(mgr: cudd.BDD, order: list[str]) -> None:
    """Put the variables at the levels of `order` (top first), e.g. right after declaring."""
    mgr.reorder({v: level for level, v in enumerate(order)})


def set_reordering(mgr: cudd.BDD, on: bool) -> None:
    mgr.configure(reordering=on)


def reordering(mgr: cudd.BDD) -> bool:
    return bool(mgr.configure()["reordering"])


def shared_size(fs: list[cudd.Function]) -> int:
    """Nodes of several BDDs together, shared nodes counted once."""
    return cudd.count_nodes(fs)


def node_count(u: cudd.Function) -> int:
    return u.dag_size
