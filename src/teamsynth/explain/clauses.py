"""A spec as separate clauses, each turned into a BDD once, and the GR(1) game of any subset.

Delta debugging asks about hundreds of subsets of one spec's clauses; parsing or building
BDDs per subset would cost more than the solves. Here every formula line is a BDD on one
manager, built once; a subset's game is a SymbolicSpec of conjunctions of those BDDs, solved
by the builtin engine's own fixpoints (synth.fixpoint), with its early exit once the initial
states are lost. Answers are remembered, and monotonicity answers many questions unasked:
a superset of an unrealizable set of guarantees is unrealizable (under the same
assumptions), a subset of a realizable one realizable.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from teamsynth import budget
from teamsynth.compiler.gr1 import Origin
from teamsynth.slugs.slugsin import FORMULA_SECTIONS, Spec
from teamsynth.synth import cudd
from teamsynth.synth.fixpoint import Layers, realizable, winning_set
from teamsynth.synth.order import adopt_if_smaller, formula_orders
from teamsynth.synth.symbolic import SymbolicSpec, formula_to_bdd, memory_guard

GUARANTEES = ("SYS_INIT", "SYS_TRANS", "SYS_LIVENESS")
ASSUMPTIONS = ("ENV_INIT", "ENV_TRANS", "ENV_LIVENESS")


@dataclass(frozen=True)
class ClauseInfo:
    """One formula line: where it is in the slugsin, where the user wrote it, and (for a
    scenario) what it came from. A `limit` is a range constraint the structured-slugs
    compiler added for an integer: part of the variable's type, kept in every subset."""

    section: str
    index: int
    #: the line in the user's file (structured slugs or slugsin); None for a limit
    line: int | None
    text: str
    origin: Origin | None = None
    limit: bool = False

    @property
    def guarantee(self) -> bool:
        return self.section in GUARANTEES


class ClauseGame:
    """Every clause of `spec` as a BDD; `realizable(guarantees, assumptions)` decides the
    game made of the limits plus those clauses (indices into `clauses`)."""

    def __init__(self, spec: Spec, clauses: Iterable[ClauseInfo], robotics: bool = False):
        self.spec = spec
        self.robotics = robotics
        self.clauses = tuple(clauses)
        self.mgr = cudd.new_manager(reorder=True)
        ceiling = budget.headroom_bytes()  # as symbolic.build: CUDD refuses before the kernel
        if ceiling is not None:
            self.mgr.configure(max_memory=ceiling)
        for v in spec.inputs + spec.outputs:
            self.mgr.declare(v, v + "'")
        with budget.current().running("building the clauses' BDDs"):
            self.bdds = tuple(
                formula_to_bdd(self.mgr, spec.section(c.section)[c.index].formula)
                for c in self.clauses
            )
        self.guarantees = tuple(
            i for i, c in enumerate(self.clauses) if c.guarantee and not c.limit
        )
        self.assumptions = tuple(
            i for i, c in enumerate(self.clauses) if not c.guarantee and not c.limit
        )
        self._limits = tuple(i for i, c in enumerate(self.clauses) if c.limit)
        # the engine's own choice of order (builtin.py): built under dynamic reordering,
        # then an order read off the formulas, reordering off, where the whole spec's
        # relations are not much larger under it (the moving-obstacle specs: the first
        # solve 2.1 s -> 1.2 s)
        adopt_if_smaller(self.symbolic(self.guarantees, self.assumptions), *formula_orders(spec))
        self._known: list[tuple[frozenset[int], frozenset[int], bool]] = []
        self._bounds: list[tuple[frozenset[int], frozenset[int], cudd.Function]] = []
        self.solves = 0

    def symbolic(self, guarantees: Iterable[int], assumptions: Iterable[int]) -> SymbolicSpec:
        """The game of the limits and the chosen clauses, on this manager."""
        chosen = set(guarantees) | set(assumptions) | set(self._limits)
        mgr = self.mgr
        parts: dict[str, list[cudd.Function]] = {s: [] for s in FORMULA_SECTIONS}
        for i in sorted(chosen):
            parts[self.clauses[i].section].append(self.bdds[i])

        def conj(section: str) -> cudd.Function:
            u = mgr.true
            for f in parts[section]:
                u &= f
            return u

        return SymbolicSpec(
            spec=self.spec,
            mgr=mgr,
            env_init=conj("ENV_INIT"),
            sys_init=conj("SYS_INIT"),
            env_trans=conj("ENV_TRANS"),
            sys_trans=conj("SYS_TRANS"),
            env_liveness=tuple(parts["ENV_LIVENESS"]) or (mgr.true,),
            sys_liveness=tuple(parts["SYS_LIVENESS"]) or (mgr.true,),
        )

    def realizable(self, guarantees: Iterable[int], assumptions: Iterable[int]) -> bool:
        """Whether the game of these guarantees and assumptions (and the limits) is
        realizable; solved only when no earlier answer implies it."""
        g, a = frozenset(guarantees), frozenset(assumptions)
        implied = self._implied(g, a)
        if implied is not None:
            return implied
        budget.current().check()
        self.solves += 1
        with memory_guard(self.mgr):
            sym = self.symbolic(g, a)
            robotics = self.robotics
            it = winning_set(
                sym,
                deadline=budget.current(),
                lost=lambda z: not realizable(sym, z & sym.env_init, robotics),
                start=self._bound(g, a),
                layers=Layers.NONE,  # only the verdict and W are wanted: the faster route
            )
            ok = realizable(sym, it.winning, robotics)
        self._known.append((g, a, ok))
        self._bounds.append((g, a, it.winning))
        # the order CUDD settled on for the first game serves its subsets: reordering
        # again in every solve costs more than it saves (moving_obstacle_24x24: the core's
        # solves 8.9 s -> 5.7 s), as SLUGS also turns it off once the fixpoints are done
        cudd.set_reordering(self.mgr, False)
        return ok

    def forget_bounds(self) -> None:
        """Free the winning sets kept as starts (see `_bound`) once no more subsets come."""
        self._bounds.clear()

    def _bound(self, g: frozenset[int], a: frozenset[int]) -> cudd.Function | None:
        """A set containing the winning set of (g, a): the winning sets (or, where the solve
        stopped early, the last iterates, which contain them) of looser games, fewer
        guarantees and more assumptions, each of which wins wherever (g, a) does."""
        bound = None
        for other_g, other_a, winning in self._bounds:
            if other_g <= g and other_a >= a:
                bound = winning if bound is None else bound & winning
        return bound

    def _implied(self, g: frozenset[int], a: frozenset[int]) -> bool | None:
        """The answer an earlier one implies: fewer guarantees and more assumptions keep a
        realizable game realizable; more guarantees and fewer assumptions keep an
        unrealizable one unrealizable."""
        for other_g, other_a, ok in self._known:
            if ok and g <= other_g and a >= other_a:
                return True
            if not ok and g >= other_g and a <= other_a:
                return False
        return None
