"""Variables that cannot influence who wins, and the smaller game without them.

A spec may carry variables that no guarantee depends on: an agent that models a teammate it
cannot collide with (a flier above a walker) still takes the teammate's position as an
input, moved by the environment's assumptions, and keeps its own previous cell for them
(compiler/belief.py), but nothing the agent must do looks at either. The fixpoints pay for
them all the same: Digit's belief spec for the door has 22 variables against 10 and needs
726 X-steps against 96, to the same verdict.

The split, on bit level. *Relevant* (R) are the bits of the system's livenesses and, closing
over the transition relations, every bit of a clause that constrains the next value of a
relevant bit (one that mentions a primed R bit). The other bits (I) only constrain each
other's next values. The fixpoints may then drop every transition clause and every
environment liveness that mentions an I bit, where in every state a play can reach
(`reachable`: initial, or a successor of some transition; a superset of them is checked):

    (a) the environment can always keep its I clauses: ∀ R'_in. ENV_R → ∃ I'_in. ENV_I
    (b) the system can always keep its I clauses:
        ∀ in'. ∀ R'_out. ENV ∧ SYS_R → ∃ I'_out. SYS_I
    (c) the environment can meet each dropped liveness A, choosing I'_in alone, whatever
        the rest does: every state lies in its attractor μY. A ∨ Force(Y'), where
        Force(T) = ∃ I'_in. ENV_I ∧ ∀ R'_in, out'. (ENV_R ∧ SYS → T), and a transition
        predicate A stands for Force(A) instead.

Why the games then agree on those states. Where the smaller game's system wins, its
strategy wins the full game: its moves extend to I by (b), and it meets its guarantees
without help from any assumption it dropped. Where the smaller game's environment wins, it
wins the full game too: it plays the smaller game's counterstrategy on R and, on I, keeps
its clauses (a) and meets the dropped livenesses in turn (c); the system's extra clauses
only restrict it. So the winning set is the same on every state a play reaches. Stepping and
extraction keep using the full relations; with livenesses dropped, the strategy layers are
the smaller game's, so the strategy may choose other moves than the full game's would (it
no longer waits on what it does not need). Where nothing is irrelevant, or (b) fails, the
game is solved as it is.

Where only (b) holds, the smaller game still says something: its winning set lies inside the
full game's, since its system wins without the assumptions it dropped and its moves extend
to I. So where it wins from the initial states, its strategy is the answer (`within`); where
it does not, the full game decides.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from teamsynth import budget
from teamsynth.synth import cudd

if TYPE_CHECKING:  # symbolic builds the parts from `split`; only the type comes back here
    from teamsynth.synth.symbolic import SymbolicSpec


@dataclass(frozen=True)
class Split:
    """The relevant bits (unprimed names) and, by index into their sections, the transition
    clauses and environment livenesses that mention an irrelevant bit."""

    relevant: frozenset[str]
    env_other: frozenset[int]
    sys_other: frozenset[int]
    dropped_assumptions: tuple[int, ...]

    @property
    def trivial(self) -> bool:
        return not (self.env_other or self.sys_other or self.dropped_assumptions)


Support = frozenset[str]  # the bits a clause depends on, primed ones with their prime


def split(
    sys_liveness: Sequence[Support],
    env_trans: Sequence[Support],
    sys_trans: Sequence[Support],
    env_liveness: Sequence[Support],
) -> Split:
    """Close the system livenesses' bits over the transition clauses (module docstring)."""
    relevant = {b.rstrip("'") for support in sys_liveness for b in support}
    pending = [_bits(s) for s in (*env_trans, *sys_trans)]
    grew = True
    while grew:
        grew = False
        rest = []
        for now, nxt in pending:
            if nxt & relevant:
                relevant |= now | nxt
                grew = True
            else:
                rest.append((now, nxt))
        pending = rest

    def other(supports: Sequence[Support]) -> list[int]:
        return [i for i, s in enumerate(supports) if not {b.rstrip("'") for b in s} <= relevant]

    return Split(
        frozenset(relevant),
        frozenset(other(env_trans)),
        frozenset(other(sys_trans)),
        tuple(other(env_liveness)),
    )


def _bits(support: Support) -> tuple[set[str], set[str]]:
    """A clause's unprimed and primed bits, both by unprimed name."""
    now: set[str] = set()
    nxt: set[str] = set()
    for name in support:
        (nxt if name.endswith("'") else now).add(name.rstrip("'"))
    return now, nxt


@dataclass(frozen=True)
class Relations:
    """The BDDs of a split: the transition relations' two sides, and which assumptions go."""

    relevant: frozenset[str]
    env_relevant: cudd.Function
    env_other: cudd.Function
    sys_relevant: cudd.Function
    sys_other: cudd.Function
    dropped_assumptions: tuple[int, ...]
    #: per dropped assumption: whether it mentions primed bits (a transition predicate)
    primed_assumptions: tuple[bool, ...]
    #: every successor state a transition can have, and more (over primed bits: `reachable`)
    successors: cudd.Function


def successors(mgr: cudd.BDD, clauses: Iterable[cudd.Function], pre: set[str]) -> cudd.Function:
    """A superset of the successors of all transitions, from the transition clauses one at a
    time: each clause's own successors, conjoined. What it keeps out are the states the
    clauses rule out whatever the state before, e.g. the out-of-range codes of an integer;
    the exact set (one image of the whole relation) can cost more than a small solve."""
    out = mgr.true
    for u in clauses:
        out &= mgr.exist(pre, u)
    return out


def reachable(sym: SymbolicSpec) -> cudd.Function:
    """The states a play can be in, and more: initial, or a successor (`successors`)."""
    assert sym.parts is not None
    return (sym.env_init & sym.sys_init) | sym.unprime(sym.parts.successors)


@dataclass(frozen=True)
class SmallerGame:
    """The game to run the fixpoints on, and states (every state a play reaches, and more)
    where its winning set is the full game's (`exact`) or inside it."""

    spec: SymbolicSpec
    domain: cudd.Function
    exact: bool


def smaller_game(sym: SymbolicSpec) -> SmallerGame | None:
    """`sym` without what cannot influence the game, for the fixpoints, where (b) of the
    module docstring holds; else None (solve the full game). Exact where (a) and (c) hold
    too; else its winning set may be smaller than the full game's (the environment may fail
    a dropped assumption there, which the full game's system could wait for), but wherever
    it wins, its strategy wins the full game: it meets the guarantees outright, and its moves
    extend to the dropped bits by (b)."""
    parts = sym.parts
    if parts is None or not _worth_it(sym, parts):
        return None
    mgr = sym.mgr
    other_in = {b + "'" for b in sym.inputs if b not in parts.relevant}
    other_out = {b + "'" for b in sym.outputs if b not in parts.relevant}
    states = reachable(sym)
    everything = set(sym.pre) | set(sym.post)

    def meet(u: cudd.Function, v: cudd.Function) -> bool:
        """Whether u ∧ v is satisfiable, without building the conjunction."""
        return cudd.and_exists(u, v, everything) != mgr.false

    # (b)
    stuck = states & ~mgr.exist(other_out, parts.sys_other)
    if meet(cudd.and_exists(stuck, parts.sys_relevant, sym.post_outputs), sym.env_trans):
        return None
    kept = tuple(a for i, a in enumerate(sym.env_liveness) if i not in parts.dropped_assumptions)
    smaller = dataclasses.replace(
        sym,
        env_trans=parts.env_relevant,
        sys_trans=parts.sys_relevant,
        env_liveness=kept or (mgr.true,),
        parts=None,
    )
    # (a)
    exact = not meet(states & ~mgr.exist(other_in, parts.env_other), parts.env_relevant)
    # (c)
    rest = (sym.post_inputs - other_in) | sym.post_outputs

    def forcing(legal: cudd.Function) -> Callable[[cudd.Function], cudd.Function]:
        def forces(target: cudd.Function) -> cudd.Function:
            """The states where the environment, choosing I'_in, makes the transition meet
            `target` (over both states) whatever the rest does among `legal` moves."""
            return mgr.exist(other_in, parts.env_other & mgr.forall(rest, ~legal | target))

        return forces

    def meets(i: int, primed: bool, forces: Callable[[cudd.Function], cudd.Function]) -> bool:
        met = forces(sym.env_liveness[i]) if primed else sym.env_liveness[i]
        return states & ~_attractor(met, lambda y: forces(sym.prime(y))) == mgr.false

    # against any move of the rest first: a smaller attractor, but much cheaper to compute
    # than against the legal moves alone, and mostly enough
    anything, legal = forcing(mgr.true), forcing(parts.env_relevant & sym.sys_trans)
    for i, primed in zip(parts.dropped_assumptions, parts.primed_assumptions, strict=True):
        if not exact:
            break
        exact = meets(i, primed, anything) or meets(i, primed, legal)
    return SmallerGame(smaller, states, exact)


#: the smaller game is solved only where its relations are at most this share of the full
#: ones, or assumptions go: EvasionOnGrid drops three bits whose clauses are 2 of its 1,350
#: nodes, and its solve took 63 s instead of 37 s, CUDD's reordering taking other turns
SMALLER = 0.75


def _worth_it(sym: SymbolicSpec, parts: Relations) -> bool:
    if parts.dropped_assumptions:
        return True
    smaller = cudd.shared_size([parts.env_relevant, parts.sys_relevant])
    return smaller <= SMALLER * cudd.shared_size([sym.env_trans, sym.sys_trans])


def _attractor(
    target: cudd.Function, step: Callable[[cudd.Function], cudd.Function]
) -> cudd.Function:
    """μY. target ∨ step(Y)."""
    y_old, y = None, target
    while y != y_old:
        budget.current().check()
        y_old, y = y, target | step(y)
    return y
