"""A slugsin Spec turned into BDDs on its own CUDD manager.

Variable order: SLUGS's, i.e. declaration order (inputs, then outputs), each unprimed
variable directly followed by its primed copy, so that renaming pre <-> post is cheap.
"""

from __future__ import annotations

from dataclasses import dataclass

from teamsynth.slugs.formula import Formula, fold
from teamsynth.slugs.slugsin import Clause, Spec
from teamsynth.synth import cudd


def formula_to_bdd(mgr: cudd.BDD, f: Formula) -> cudd.Function:
    def leaf(g: Formula) -> cudd.Function:
        if g.op == "var":
            return mgr.var(g.name)
        return mgr.true if g.op == "1" else mgr.false

    def node(op: str, args: list[cudd.Function]) -> cudd.Function:
        if op == "!":
            return ~args[0]
        if op == "&":
            return args[0] & args[1]
        if op == "|":
            return args[0] | args[1]
        return mgr.apply("xor", args[0], args[1])  # dd.cudd.Function has no `^`

    return fold(f, leaf, node)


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
        return self.mgr.let(dict(zip(self.pre, self.post, strict=True)), u)

    def unprime(self, u: cudd.Function) -> cudd.Function:
        return self.mgr.let(dict(zip(self.post, self.pre, strict=True)), u)


def _conjoin(mgr: cudd.BDD, clauses: tuple[Clause, ...]) -> cudd.Function:
    u = mgr.true
    for c in clauses:
        u &= formula_to_bdd(mgr, c.formula)
    return u


def build(spec: Spec, reorder: bool = True) -> SymbolicSpec:
    # Reordering from the first BDD on: building the transition relations in declaration
    # order alone can be 50x slower than the whole solve (cinderella_stepmother: 3.5 s vs 0.1 s)
    mgr = cudd.new_manager(reorder=reorder)
    for v in spec.inputs + spec.outputs:
        mgr.declare(v, v + "'")
    sym = SymbolicSpec(
        spec=spec,
        mgr=mgr,
        env_init=_conjoin(mgr, spec.env_init),
        sys_init=_conjoin(mgr, spec.sys_init),
        env_trans=_conjoin(mgr, spec.env_trans),
        sys_trans=_conjoin(mgr, spec.sys_trans),
        env_liveness=tuple(formula_to_bdd(mgr, c.formula) for c in spec.env_liveness)
        or (mgr.true,),
        sys_liveness=tuple(formula_to_bdd(mgr, c.formula) for c in spec.sys_liveness)
        or (mgr.true,),
    )
    return sym
