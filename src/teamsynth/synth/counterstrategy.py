"""The environment's winning region and an explicit counterstrategy, for unrealizable specs.

The game is SLUGS's (see `fixpoint`). Negating the system's winning set
W = νZ. ⋀_j μY. ⋁_i νX. CPre((J_j ∧ Z') ∨ Y' ∨ (¬A_i ∧ X')) swaps ν and μ, ⋀ and ⋁, and
CPre for its dual, since ¬CPre(T) = EPre(¬T):

    ¬W = μZ̄. ⋁_j νȲ. ⋀_i μX̄. EPre( (¬J_j ∨ Z̄') ∧ Ȳ' ∧ (A_i ∨ X̄') )

    EPre(T) = ∃ in'. ENV_TRANS ∧ ∀ out'. (SYS_TRANS → T)

EPre is the environment's controllable predecessor, input quantified first: some legal input
such that every legal answer of the system lands in T; an input the system cannot answer at
all wins for the environment. Reading of the formula: at Z̄-round k (Z̄_0 = ∅) the
environment blocks guarantee j from Ȳ_{k,j}: every transition either misses J_j or drops into
Z̄_k (a lower round), stays in Ȳ_{k,j}, and for each assumption i reaches an A_i-transition
within finitely many steps (the X̄-layers X̄_1 ⊆ X̄_2 ⊆ ..., X̄_0 = ∅).

Counterstrategy. A node is (state, j, i): j is the guarantee the environment blocks, i the
assumption it heads for next. The round k of a state (least k with the state in Z̄_{k+1}) and
its X̄-layer are functions of the state, so they need no memory. At a node the environment
plays an input the system cannot answer, if there is one (the node then has no successors);
otherwise the least input of the first X̄-layer (of round k, guarantee j, assumption i) that
holds the state. The node's successors are all the system's legal answers, in increasing
order. Memory update on a transition t to s': if J_j fails on t and s' can still block j
(`blocking[j]`), keep j and advance i past every assumption t satisfies (stuttering
avoidance, as in `strategy`); otherwise (J_j held, so s' is in a lower round) reset to the
first j that s' can block, and i = 0. On a cycle the round cannot drop, so j is constant and
J_j never holds, and i cannot stay put forever (its layer would decrease forever), so every
A_i holds on it: every play that never dead-ends satisfies the assumptions and misses J_j.

Output (SLUGS's JSON schema, `Automaton`): node "rank" is j; the "teamsynth" object holds
"memory": [[j, i], ...] per node, "dead_ends": {node id: next-input values} for nodes without
successors (the input the system cannot answer), and under standard semantics
"initial_input": the ENV_INIT input the environment starts with (the least one that loses for
the system, preferring one for which SYS_INIT allows some state). Its initial nodes are all
SYS_INIT states with that input; under robotics semantics, every ENV_INIT ∧ SYS_INIT state
the environment wins. If SYS_INIT allows no state at all for a losing input and every losing
input is such, there are no nodes and "initial_dead_end" is true. A realizable spec gives an
automaton without nodes.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

from teamsynth.errors import check
from teamsynth.slugs.automaton import Automaton, AutomatonNode
from teamsynth.synth import cudd
from teamsynth.synth.choice import BitValues, least_valuation, sorted_valuations
from teamsynth.synth.symbolic import SymbolicSpec

TimeoutCheck = Callable[[], None] | None


@dataclass(frozen=True)
class EnvLayer:
    """States first won in one X̄-iteration and the target T their input must force."""

    states: cudd.Function
    target: cudd.Function


@dataclass(frozen=True)
class CounterIterates:
    """The environment's winning region and what counterstrategy extraction needs.

    `blocking[j]` holds the states of round k in Ȳ_{k,j}, over all rounds k;
    `layers[j][i]` the X̄-layers of every round for (j, i), in order of discovery (by round,
    then layer), with `states` restricted to `blocking[j]`'s states of that round.
    """

    losing: cudd.Function
    blocking: tuple[cudd.Function, ...]
    layers: tuple[tuple[tuple[EnvLayer, ...], ...], ...]
    outer_iterations: int


def _tick(timeout_check: TimeoutCheck) -> None:
    if timeout_check is not None:
        timeout_check()


def epre(sym: SymbolicSpec, target: cudd.Function) -> cudd.Function:
    """∃ in'. ENV_TRANS ∧ ∀ out'. (SYS_TRANS → T), the input quantified before the output."""
    return cudd.and_exists(sym.env_trans, forced(sym, target), sym.post_inputs)


def forced(sym: SymbolicSpec, target: cudd.Function) -> cudd.Function:
    """(state, next input) pairs after which every legal system answer lands in T."""
    return ~cudd.and_exists(sym.sys_trans, ~target, sym.post_outputs)


def _innermost(
    sym: SymbolicSpec,
    stay: cudd.Function,
    assumption: cudd.Function,
    timeout_check: TimeoutCheck,
) -> tuple[cudd.Function, list[EnvLayer]]:
    """μX̄. EPre(stay ∧ (A_i ∨ X̄')), stay = (¬J_j ∨ Z̄') ∧ Ȳ'; also its layers, in order."""
    x_old = None
    x = sym.mgr.false
    layers: list[EnvLayer] = []
    while x != x_old:
        _tick(timeout_check)
        x_old = x
        target = stay & (assumption | sym.prime(x_old))
        x = epre(sym, target)
        layers.append(EnvLayer(x & ~x_old, target))
    return x, layers


def _middle(
    sym: SymbolicSpec,
    goal: cudd.Function,
    z: cudd.Function,
    timeout_check: TimeoutCheck,
) -> tuple[cudd.Function, list[list[EnvLayer]]]:
    """νȲ. ⋀_i μX̄. EPre((¬J_j ∨ Z̄') ∧ Ȳ' ∧ (A_i ∨ X̄')); the last iteration's X̄-layers."""
    escape = ~goal | sym.prime(z)
    y_old = None
    y = sym.mgr.true
    layers: list[list[EnvLayer]] = []
    while y != y_old:
        _tick(timeout_check)
        y_old = y
        stay = escape & sym.prime(y_old)
        y = sym.mgr.true
        layers = []
        for assumption in sym.env_liveness:
            x, x_layers = _innermost(sym, stay, assumption, timeout_check)
            layers.append(x_layers)
            y = y & x
    return y, layers


def environment_winning_set(
    sym: SymbolicSpec, timeout_check: TimeoutCheck = None
) -> CounterIterates:
    """μZ̄. ⋁_j νȲ. ⋀_i μX̄. EPre((¬J_j ∨ Z̄') ∧ Ȳ' ∧ (A_i ∨ X̄')), with its layers."""
    mgr = sym.mgr
    goals, assumptions = sym.sys_liveness, sym.env_liveness
    blocking = [mgr.false for _ in goals]
    layers: list[list[list[EnvLayer]]] = [[[] for _ in assumptions] for _ in goals]
    z_old = None
    z = mgr.false
    rounds = 0
    while z != z_old:
        _tick(timeout_check)
        z_old = z
        for j, goal in enumerate(goals):
            y, y_layers = _middle(sym, goal, z_old, timeout_check)
            fresh = y & ~z_old  # the states of this round that block j
            blocking[j] |= fresh
            for i, x_layers in enumerate(y_layers):
                layers[j][i] += [EnvLayer(u.states & fresh, u.target) for u in x_layers]
            z = z | y
        rounds += 1
    check(z == z_old, "Z̄ reached its fixpoint")
    return CounterIterates(
        z,
        tuple(blocking),
        tuple(tuple(tuple(u for u in x if u.states != mgr.false) for x in g) for g in layers),
        rounds,
    )


def positional_counterstrategies(
    sym: SymbolicSpec, it: CounterIterates
) -> tuple[tuple[cudd.Function, ...], ...]:
    """Per (j, i): (state, next input) pairs of the first layer that holds each state."""
    mgr = sym.mgr
    out = []
    for j, goal_layers in enumerate(it.layers):
        per_assumption = []
        for x_layers in goal_layers:
            covered = mgr.false
            strategy = mgr.false
            for layer in x_layers:
                new = layer.states & ~covered
                strategy |= new & sym.env_trans & forced(sym, layer.target)
                covered |= new
            check((it.blocking[j] & ~covered) == mgr.false, "every blocking state has a move")
            per_assumption.append(strategy)
        out.append(tuple(per_assumption))
    return tuple(out)


def _initial_states(
    sym: SymbolicSpec, losing: cudd.Function, robotics: bool, meta: dict
) -> list[BitValues]:
    """The initial states the environment wins from (see the module docstring)."""
    mgr = sym.mgr
    if robotics:
        return sorted_valuations(mgr, losing & sym.env_init & sym.sys_init, sym.pre)
    bad_inputs = sym.env_init & ~mgr.exist(set(sym.outputs), sym.sys_init & ~losing)
    if bad_inputs == mgr.false:
        return []
    with_state = bad_inputs & mgr.exist(set(sym.outputs), sym.sys_init)
    values, _ = least_valuation(
        mgr, with_state if with_state != mgr.false else bad_inputs, sym.inputs
    )
    meta["initial_input"] = [int(values[v]) for v in sym.inputs]
    if with_state == mgr.false:
        meta["initial_dead_end"] = True
        return []
    outputs = sorted_valuations(mgr, mgr.let(values, sym.sys_init), sym.outputs)
    return [tuple(int(values[v]) for v in sym.inputs) + o for o in outputs]


def counterstrategy(
    sym: SymbolicSpec, robotics: bool, timeout_check: TimeoutCheck = None
) -> Automaton:
    """The environment's explicit winning strategy in SLUGS's JSON schema; deterministic."""
    it = environment_winning_set(sym, timeout_check)
    return extract_counterstrategy(sym, it, robotics, timeout_check)


def extract_counterstrategy(
    sym: SymbolicSpec, it: CounterIterates, robotics: bool, timeout_check: TimeoutCheck = None
) -> Automaton:
    """Explicit counterstrategy from the dual fixpoint's iterates (module docstring)."""
    mover = _Mover(sym, it)
    meta: dict = {"kind": "counterstrategy"}
    index: dict[tuple[BitValues, int, int], int] = {}
    nodes: list[tuple[BitValues, int, int]] = []
    todo: deque[int] = deque()

    def node_for(state: BitValues, memory: tuple[int, int] | None) -> int:
        key = (state, *(memory or mover.fresh_memory(state)))
        if key not in index:
            index[key] = len(nodes)
            nodes.append(key)
            todo.append(index[key])
        return index[key]

    for state in _initial_states(sym, it.losing, robotics, meta):
        node_for(state, None)
    initial = len(nodes)
    trans: list[tuple[int, ...]] = []
    dead_ends: dict[str, list[int]] = {}
    while todo:
        n = todo.popleft()
        if timeout_check is not None and n % 256 == 0:
            timeout_check()
        inputs, successors = mover.move(*nodes[n])
        if successors is None:
            dead_ends[str(n)] = list(inputs)
        trans.append(tuple(node_for(s, m) for s, m in successors or ()))
    check(len(trans) == len(nodes), "every node was expanded")
    meta["memory"] = [[j, i] for _, j, i in nodes]
    meta["dead_ends"] = dead_ends
    return Automaton(
        variables=sym.pre,
        nodes=tuple(
            AutomatonNode(j, state, t) for (state, j, _), t in zip(nodes, trans, strict=True)
        ),
        initial=initial,
        meta=meta,
    )


Successor = tuple[BitValues, tuple[int, int] | None]


class _Mover:
    """The environment's move at a node and the memory after it (module docstring)."""

    def __init__(self, sym: SymbolicSpec, it: CounterIterates):
        self.sym, self.it, self.mgr = sym, it, sym.mgr
        self.post_in = tuple(v + "'" for v in sym.inputs)
        self.post_out = tuple(v + "'" for v in sym.outputs)
        self.strategies = positional_counterstrategies(sym, it)
        self.dead_end = sym.env_trans & ~self.mgr.exist(sym.post_outputs, sym.sys_trans)

    def _valuation(self, state: BitValues) -> dict[str, bool]:
        return dict(zip(self.sym.pre, map(bool, state), strict=True))

    def fresh_memory(self, state: BitValues) -> tuple[int, int]:
        """The first guarantee `state` blocks (at its round), heading for assumption 0."""
        here = self._valuation(state)
        blocks = [
            j for j, b in enumerate(self.it.blocking) if self.mgr.let(here, b) == self.mgr.true
        ]
        check(bool(blocks), "every counterstrategy state is won by the environment")
        return blocks[0], 0

    def move(self, state: BitValues, j: int, i: int) -> tuple[BitValues, list[Successor] | None]:
        """The chosen next input and every system answer with its memory (None: dead end)."""
        mgr = self.mgr
        here = self._valuation(state)
        stuck = mgr.let(here, self.dead_end)
        if stuck != mgr.false:
            values, _ = least_valuation(mgr, stuck, self.post_in)
            return tuple(int(values[v]) for v in self.post_in), None
        moves = mgr.let(here, self.strategies[j][i])
        check(moves != mgr.false, "the counterstrategy has a move at every node")
        chosen, _ = least_valuation(mgr, moves, self.post_in)
        inputs = tuple(int(chosen[v]) for v in self.post_in)
        successors: list[Successor] = []
        for outputs in sorted_valuations(
            mgr, mgr.let(here | chosen, self.sym.sys_trans), self.post_out
        ):
            step = here | chosen | dict(zip(self.post_out, map(bool, outputs), strict=True))
            successors.append((inputs + outputs, self._next_memory(step, inputs + outputs, j, i)))
        return inputs, successors

    def _next_memory(self, step: dict[str, bool], target: BitValues, j: int, i: int):
        """(j, i) after transition `step` into `target`, or None: reset (module docstring)."""
        mgr, sym = self.mgr, self.sym
        keep = (
            mgr.let(step, sym.sys_liveness[j]) == mgr.false
            and mgr.let(self._valuation(target), self.it.blocking[j]) == mgr.true
        )
        if not keep:
            return None
        assumptions = sym.env_liveness
        next_i = i
        first = True
        while (next_i != i or first) and mgr.let(step, assumptions[next_i]) == mgr.true:
            next_i = (next_i + 1) % len(assumptions)
            first = False
        return j, next_i


#: public names for following one play (explain.play) without extracting the whole graph
Mover = _Mover
initial_states = _initial_states

__all__ = [
    "CounterIterates",
    "Mover",
    "initial_states",
    "EnvLayer",
    "counterstrategy",
    "environment_winning_set",
    "epre",
    "extract_counterstrategy",
]
