"""The one adapter around dd.cudd: everything outside dd's common BDD interface lives here.

One manager per symbolic spec (per agent, kept for resynthesis): handles of two managers
must never meet, so every BDD here is created through the SymbolicSpec that owns it.
"""

from __future__ import annotations

import sys
from types import ModuleType
from typing import TYPE_CHECKING


def _import_without_networkx() -> ModuleType:
    """dd.cudd, without the networkx import dd tries first: dd draws BDDs as graphs with it,
    which teamsynth never asks for, and importing it costs 0.1 s of CPU, a fifth of what a
    small synthesis takes from the command line. dd falls back cleanly on an ImportError,
    which a None entry in sys.modules produces; the entry is removed again at once, so any
    later `import networkx` works as usual."""
    blocked = "networkx" not in sys.modules
    if blocked:
        sys.modules["networkx"] = None  # type: ignore[assignment]
    try:
        from dd import cudd
    finally:
        if blocked:
            del sys.modules["networkx"]
    return cudd


cudd = _import_without_networkx()

if TYPE_CHECKING:  # the names as types; dd.cudd has no stubs, so to mypy they are Any
    from dd.cudd import BDD, Function
else:
    BDD = cudd.BDD
    Function = cudd.Function


#: CUDD's default computed-table size costs ~25 ms to allocate per manager, which dominates
#: small specs; CUDD grows the table on its own when the hit rate calls for it.
INITIAL_CACHE_SLOTS = 2**12


def new_manager(reorder: bool) -> BDD:
    mgr = cudd.BDD(initial_cache_size=INITIAL_CACHE_SLOTS)
    mgr.configure(reordering=reorder)
    return mgr


def and_exists(u: Function, v: Function, qvars: set[str]) -> Function:
    """∃ qvars. u ∧ v in one CUDD pass (no intermediate conjunction)."""
    return cudd.and_exists(u, v, qvars)


def set_order(mgr: BDD, order: list[str]) -> None:
    """Put the variables at the levels of `order` (top first), e.g. right after declaring."""
    mgr.reorder({v: level for level, v in enumerate(order)})


def set_reordering(mgr: BDD, on: bool) -> None:
    mgr.configure(reordering=on)


def reordering(mgr: BDD) -> bool:
    return bool(mgr.configure()["reordering"])


def shared_size(fs: list[Function]) -> int:
    """Nodes of several BDDs together, shared nodes counted once."""
    return cudd.count_nodes(fs)


def node_count(u: Function) -> int:
    return u.dag_size
