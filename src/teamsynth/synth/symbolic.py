"""A slugsin Spec turned into BDDs on its own CUDD manager.

Variable order: SLUGS's, i.e. declaration order (inputs, then outputs), each unprimed
variable directly followed by its primed copy, so that renaming pre <-> post is cheap.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

from teamsynth import budget
from teamsynth.slugs.formula import Formula
from teamsynth.slugs.slugsin import FORMULA_SECTIONS, Clause, Spec, clause_names
from teamsynth.synth import cudd, influence
from teamsynth.synth.influence import Relations


def formula_to_bdd(mgr: cudd.BDD, f: Formula) -> cudd.Function:
    """The BDD of `f`, bottom up without recursion, each shared node once; the budget is
    checked every CHECK_EVERY operators (one line may hold a whole spec's worth of them).

    One loop with the operators inline, not `formula.fold` with callbacks: on a belief
    Digit's clauses (57k formula nodes) that is 0.07 s instead of 0.14 s, in every build."""
    checks = budget.current()
    memo: dict[int, cudd.Function] = {}  # id(node) -> its BDD
    stack = [f]
    done = 0
    while stack:
        g = stack[-1]
        if id(g) in memo:
            stack.pop()
            continue
        op, args = g.op, g.args
        if not args:  # a variable or a constant
            stack.pop()
            memo[id(g)] = mgr.var(g.name) if op == "var" else _constant(mgr, op)
            continue
        a = memo.get(id(args[0]))
        if op == "!":
            if a is None:  # its operand first
                stack.append(args[0])
                continue
            u = ~a
        else:
            b = memo.get(id(args[1]))
            if a is None or b is None:  # its operands first (the right one is done first)
                if a is None:
                    stack.append(args[0])
                if b is None:
                    stack.append(args[1])
                continue
            # (dd.cudd.Function has no `^`)
            u = a & b if op == "&" else a | b if op == "|" else mgr.apply("xor", a, b)
        stack.pop()
        memo[id(g)] = u
        done += 1
        if done % CHECK_EVERY == 0:
            checks.check()
    return memo[id(f)]


#: operators between two looks at the budget (a look costs about as much as an operator)
CHECK_EVERY = 64


def _constant(mgr: cudd.BDD, op: str) -> cudd.Function:
    return mgr.true if op == "1" else mgr.false


@dataclass(eq=False)
class SymbolicSpec:
    """BDDs of every section; liveness lists are never empty (SLUGS adds TRUE)."""

    spec: Spec
    mgr: cudd.BDD
    env_init: cudd.Function
    sys_init: cudd.Function
    env_trans: cudd.Function
    sys_trans: cudd.Function
    env_liveness: tuple[cudd.Function, ...]
    sys_liveness: tuple[cudd.Function, ...]
    #: the transition relations split by what can influence the game (synth/influence.py),
    #: where some clauses cannot; None where every clause can
    parts: Relations | None = None

    @property
    def inputs(self) -> tuple[str, ...]:
        return self.spec.inputs

    @property
    def outputs(self) -> tuple[str, ...]:
        return self.spec.outputs

    @property
    def pre(self) -> tuple[str, ...]:
        return self.spec.inputs + self.spec.outputs

    @property
    def post(self) -> tuple[str, ...]:
        return tuple(v + "'" for v in self.pre)

    @property
    def post_inputs(self) -> set[str]:
        return {v + "'" for v in self.spec.inputs}

    @property
    def post_outputs(self) -> set[str]:
        return {v + "'" for v in self.spec.outputs}

    def prime(self, u: cudd.Function) -> cudd.Function:
        """Rename pre variables to post (u must mention pre variables only)."""
        return self._rename(dict(zip(self.pre, self.post, strict=True)), u)

    def unprime(self, u: cudd.Function) -> cudd.Function:
        return self._rename(dict(zip(self.post, self.pre, strict=True)), u)

    def _rename(self, names: dict[str, str], u: cudd.Function) -> cudd.Function:
        # a spec without variables renames nothing, and dd logs a warning for every `let`
        # with nothing to do ("Call to BDD.let with no effect") instead of returning u quietly
        return self.mgr.let(names, u) if names else u


def _conjoin(mgr: cudd.BDD, clauses: tuple[Clause, ...]) -> cudd.Function:
    u = mgr.true
    for c in clauses:
        u &= _clause(mgr, c)
    return u


_SPLIT_SECTIONS = ("SYS_LIVENESS", "ENV_TRANS", "SYS_TRANS", "ENV_LIVENESS")


def _parts(
    mgr: cudd.BDD,
    split: influence.Split,
    spec: Spec,
    env: list[cudd.Function],
    system: list[cudd.Function],
) -> Relations:
    """The two sides of each transition relation, and the successors superset, from the
    transition clauses' BDDs (`env`, `system`: one per clause, in the spec's order)."""

    def side(us: list[cudd.Function], other: frozenset[int], want: bool) -> cudd.Function:
        return _and(mgr, [u for i, u in enumerate(us) if (i in other) is want])

    return Relations(
        split.relevant,
        env_relevant=side(env, split.env_other, False),
        env_other=side(env, split.env_other, True),
        sys_relevant=side(system, split.sys_other, False),
        sys_other=side(system, split.sys_other, True),
        dropped_assumptions=split.dropped_assumptions,
        primed_assumptions=tuple(
            any(v.endswith("'") for v in clause_names(spec.env_liveness[i].text))
            for i in split.dropped_assumptions
        ),
        successors=influence.successors(mgr, env + system, set(spec.variables)),
    )


def _and(mgr: cudd.BDD, us: list[cudd.Function]) -> cudd.Function:
    out = mgr.true
    for u in us:
        out &= u
    return out


def _clause(mgr: cudd.BDD, c: Clause) -> cudd.Function:
    budget.current().advance()
    return formula_to_bdd(mgr, c.formula)


def build(spec: Spec, reorder: bool = True, order: list[str] | None = None) -> SymbolicSpec:
    """The spec's BDDs on a new manager, whose memory is capped by what the process's memory
    limit leaves (so CUDD refuses an allocation before the kernel has to kill us). `order`
    (every variable and its primed copy, top first) replaces declaration order as the first."""
    with budget.current().running("building the BDDs"):
        # Reordering from the first BDD on: building the transition relations in declaration
        # order alone can be 50x slower than the solve (cinderella_stepmother: 3.5 s vs 0.1 s)
        mgr = cudd.new_manager(reorder=reorder)
        ceiling = budget.headroom_bytes()
        if ceiling is not None:
            mgr.configure(max_memory=ceiling)
        with memory_guard(mgr):
            return _build(spec, mgr, order)


def _build(spec: Spec, mgr: cudd.BDD, order: list[str] | None = None) -> SymbolicSpec:
    budget.current().counting(sum(len(spec.section(s)) for s in FORMULA_SECTIONS), "formula")
    for v in spec.inputs + spec.outputs:
        mgr.declare(v, v + "'")
    if order is not None:
        cudd.set_order(mgr, order)
    # only inputs are irrelevant in the specs teamsynth writes (a teammate's position). The
    # split reads each clause's names off its text: asking CUDD for supports while building
    # changes when it reorders, and with it the solve (Belief_Evasion 33 s to over 400 s)
    split = None  # where it is not trivial: the two sides are built apart
    if spec.inputs:
        split = influence.split(
            *([clause_names(c.text) for c in spec.section(s)] for s in _SPLIT_SECTIONS)
        )
        split = None if split.trivial else split
    env_init, sys_init = _conjoin(mgr, spec.env_init), _conjoin(mgr, spec.sys_init)
    if split is None:
        env_trans, sys_trans = _conjoin(mgr, spec.env_trans), _conjoin(mgr, spec.sys_trans)
    else:  # one BDD per clause, for the relations and the sides (small specs, so far)
        env = [_clause(mgr, c) for c in spec.env_trans]
        system = [_clause(mgr, c) for c in spec.sys_trans]
        env_trans, sys_trans = _and(mgr, env), _and(mgr, system)
    env_liveness = tuple(_clause(mgr, c) for c in spec.env_liveness)
    sys_liveness = tuple(_clause(mgr, c) for c in spec.sys_liveness)
    parts = None if split is None else _parts(mgr, split, spec, env, system)
    return SymbolicSpec(
        spec=spec,
        mgr=mgr,
        env_init=env_init,
        sys_init=sys_init,
        env_trans=env_trans,
        sys_trans=sys_trans,
        env_liveness=env_liveness or (mgr.true,),
        sys_liveness=sys_liveness or (mgr.true,),
        parts=parts,
    )


@contextmanager
def memory_guard(mgr: cudd.BDD) -> Iterator[None]:
    """CUDD answers an allocation over the manager's ceiling with a NULL node, which dd
    raises as ValueError or RuntimeError (the message varies by operation); at the ceiling
    that is the memory limit, and is reported as such. Other errors pass unchanged."""
    try:
        yield
    except (ValueError, RuntimeError):
        if not _at_ceiling(mgr):
            raise
        raise budget.memory_exceeded() from None


def _at_ceiling(mgr: cudd.BDD) -> bool:
    if budget.memory_limit_mib() is None:
        return False
    with warnings.catch_warnings():  # dd warns that 'mem' is in bytes since 0.5.7: we know
        warnings.simplefilter("ignore", UserWarning)
        in_use = mgr.statistics()["mem"]
    # CUDD refuses the allocation that would cross the ceiling: in use is then close to it
    return in_use > 0.9 * mgr.configure()["max_memory"]
