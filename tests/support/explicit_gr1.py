"""An explicit-state GR(1) solver: the test oracle for the BDD engine.

Nothing here uses BDDs or any code of `teamsynth.synth`. Sets of states and sets of
transitions are Python ints used as bitsets, every formula is evaluated on all transitions at
once as a truth table, and the game is solved twice, by two unrelated algorithms:

* `win_fixpoint`: the GR(1) triple fixpoint over explicit sets,
  `W = νZ. ⋀_j μY. ⋁_i νX. CPre((J_j ∧ Z') ∨ Y' ∨ (¬A_i ∧ X'))`;
* `win_zielonka`: a reduction to a parity game with three priorities (a product of the
  game with two round-robin counters, one over the env assumptions and one over the sys
  guarantees), solved by Zielonka's recursive algorithm on an explicit graph.

The game is SLUGS's. A state is a valuation of inputs and outputs. From state s the
environment picks next inputs i'; if (s, i') violates ENV_TRANS the system has won. Then the
system picks next outputs o' with (s, i', o') satisfying SYS_TRANS, and the play moves to
s' = (i', o'). Liveness formulas A_i (ENV_LIVENESS) and J_j (SYS_LIVENESS) are predicates on
transitions (s, s'); an empty section is a single TRUE. The system wins a play iff
"every A_i infinitely often" implies "every J_j infinitely often". A state where the
environment has no legal move is won by the system; a state with a legal environment move
that the system cannot answer is lost.

Encoding: variables are numbered in declaration order (inputs, then outputs); a state s is
the integer with bit k set iff variable k is true; a transition (s, s') is the integer
t = s + (s' << n) with n the number of variables, i.e. the bits of t are
(pre variables, primed inputs, primed outputs) from least to most significant.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

from teamsynth.slugs.formula import Formula, fold
from teamsynth.slugs.slugsin import Clause, Spec

STANDARD = "standard"
ROBOTICS = "robotics"


def _semantics_name(semantics: object) -> str:
    """Accept 'standard'/'robotics' or teamsynth's Semantics enum."""
    name = getattr(semantics, "value", semantics)
    if name not in (STANDARD, ROBOTICS):
        raise ValueError(f"unknown semantics {semantics!r}")
    return name  # type: ignore[return-value]


def _ones(k: int) -> int:
    return (1 << k) - 1


@cache
def _bit_tables(width: int) -> tuple[int, ...]:
    """For each bit b < width: the set of indices t < 2**width with bit b of t set."""
    size = 1 << width
    tables = []
    for b in range(width):
        half = 1 << b
        period = half << 1
        unit = _ones(half) << half  # one period: `half` zeros then `half` ones
        tables.append(unit * (_ones(size) // _ones(period)))  # repeated size/period times
    return tuple(tables)


@dataclass(frozen=True)
class ExplicitGame:
    """Every section of a spec as a bitset. Init sets are over states, the rest over
    transitions (see the module docstring for the encoding)."""

    variables: tuple[str, ...]
    n_inputs: int
    env_init: int
    sys_init: int
    env_trans: int
    sys_trans: int
    env_liveness: tuple[int, ...]
    sys_liveness: tuple[int, ...]

    @property
    def n(self) -> int:
        return len(self.variables)

    @property
    def n_outputs(self) -> int:
        return self.n - self.n_inputs

    @property
    def n_states(self) -> int:
        return 1 << self.n

    @property
    def all_states(self) -> int:
        return _ones(self.n_states)

    @property
    def all_transitions(self) -> int:
        return _ones(self.n_states * self.n_states)

    def state_of(self, valuation: dict[str, bool] | tuple[int, ...]) -> int:
        """State index of a valuation (a dict by name, or values in `variables` order)."""
        if isinstance(valuation, dict):
            values = [valuation[v] for v in self.variables]
        else:
            values = list(valuation)
        return sum(1 << k for k, v in enumerate(values) if v)

    def valuation(self, s: int) -> dict[str, bool]:
        return {v: bool(s >> k & 1) for k, v in enumerate(self.variables)}

    def inputs_of(self, s: int) -> int:
        return s & _ones(self.n_inputs)

    def transition(self, s: int, s_next: int) -> int:
        return s | (s_next << self.n)

    def lift(self, states: int) -> int:
        """{(s, s') : s' in states}: "the successor is in the set" as transitions."""
        block = _ones(self.n_states)
        out = 0
        for s_next in members(states):
            out |= block << (s_next * self.n_states)
        return out

    def cpre(self, target: int) -> int:
        """States from which the system can force the next transition into `target`.

        Quantifier order: ∀ i'. ENV_TRANS(s, i') → ∃ o'. SYS_TRANS(s, i', o') ∧ target.
        """
        chunk_o = 1 << (self.n + self.n_inputs)  # transitions sharing (s, i')
        mask_o = _ones(chunk_o)
        good = self.sys_trans & target
        answered = 0  # (s, i') pairs the system can answer: ∃ o'
        for o in range(1 << self.n_outputs):
            answered |= (good >> (o * chunk_o)) & mask_o
        ok = (~self.env_trans | answered) & mask_o  # env_trans does not depend on o'
        chunk_i = self.n_states
        mask_i = _ones(chunk_i)
        result = mask_i
        for i in range(1 << self.n_inputs):  # ∀ i'
            result &= ok >> (i * chunk_i)
        return result & mask_i


def members(bits: int) -> list[int]:
    """The elements of a bitset, ascending."""
    out = []
    k = 0
    while bits:
        if bits & 1:
            out.append(k)
        bits >>= 1
        k += 1
    return out


def truth_table(f: Formula, variables: tuple[str, ...]) -> int:
    """The set of transitions (s, s') on which `f` holds, `x'` read in s'."""
    n = len(variables)
    tables = _bit_tables(2 * n)
    index = {v: k for k, v in enumerate(variables)}
    index.update({v + "'": n + k for k, v in enumerate(variables)})
    full = _ones(1 << (2 * n))

    def leaf(g: Formula) -> int:
        if g.op == "var":
            return tables[index[g.name]]  # type: ignore[index]
        return full if g.op == "1" else 0

    def node(op: str, args: list[int]) -> int:
        if op == "!":
            return full ^ args[0]
        if op == "&":
            return args[0] & args[1]
        if op == "|":
            return args[0] | args[1]
        return args[0] ^ args[1]

    return fold(f, leaf, node)


def build_game(spec: Spec) -> ExplicitGame:
    variables = spec.inputs + spec.outputs
    n = len(variables)
    full = _ones(1 << (2 * n))
    state_mask = _ones(1 << n)

    def conj(clauses: tuple[Clause, ...]) -> int:
        out = full
        for c in clauses:
            out &= truth_table(c.formula, variables)
        return out

    def lives(clauses: tuple[Clause, ...]) -> tuple[int, ...]:
        return tuple(truth_table(c.formula, variables) for c in clauses) or (full,)

    return ExplicitGame(
        variables=variables,
        n_inputs=len(spec.inputs),
        # init formulas mention no primed variable: their value at s' = 0 is their value
        env_init=conj(spec.env_init) & state_mask,
        sys_init=conj(spec.sys_init) & state_mask,
        env_trans=conj(spec.env_trans),
        sys_trans=conj(spec.sys_trans),
        env_liveness=lives(spec.env_liveness),
        sys_liveness=lives(spec.sys_liveness),
    )


# --- algorithm 1: the triple fixpoint ---------------------------------------------------


def win_fixpoint(game: ExplicitGame) -> int:
    """W = νZ. ⋀_j μY. ⋁_i νX. CPre((J_j ∧ Z') ∨ Y' ∨ (¬A_i ∧ X')), as a bitset of states.

    Z' is `game.lift(Z)`; J_j and A_i are sets of transitions. Z is updated Jacobi-style
    (all j against the same Z), as SLUGS does.
    """
    z = game.all_states
    while True:
        old_z = z
        lifted_z = game.lift(z)
        z_next = game.all_states
        for j_live in game.sys_liveness:
            z_next &= _mu_y(game, j_live & lifted_z)
        z = z_next
        if z == old_z:
            return z


def _mu_y(game: ExplicitGame, reach_goal: int) -> int:
    y = 0
    while True:
        old_y = y
        base = reach_goal | game.lift(y)
        y_next = 0
        for a_live in game.env_liveness:
            y_next |= _nu_x(game, base, game.all_transitions ^ a_live)
        y = y_next
        if y == old_y:
            return y


def _nu_x(game: ExplicitGame, base: int, not_assumption: int) -> int:
    x = game.all_states
    while True:
        old_x = x
        x = game.cpre(base | (not_assumption & game.lift(x)))
        if x == old_x:
            return x


# --- algorithm 2: counter product + Zielonka ----------------------------------------------

SYS, ENV = 0, 1  # parity players: the system wins on even (max) priority


@dataclass
class _ParityGame:
    owner: list[int]
    prio: list[int]
    succ: list[list[int]]
    pred: list[list[int]]

    def add(self, owner: int, prio: int) -> int:
        self.owner.append(owner)
        self.prio.append(prio)
        self.succ.append([])
        self.pred.append([])
        return len(self.owner) - 1

    def edge(self, u: int, v: int) -> None:
        self.succ[u].append(v)
        self.pred[v].append(u)


def win_zielonka(game: ExplicitGame) -> int:
    """The winning states by a reduction to a max-parity game, solved by Zielonka.

    Product nodes: env nodes (s, a, g, p) and sys nodes (s, i', a, g), where a counts
    through the env assumptions and g through the sys guarantees: a transition satisfying
    A_a (J_g) advances a (g); wrapping around is an env (sys) acceptance event. The
    priority p of an env node records the transition that entered it: 2 if g wrapped, else
    1 if a wrapped, else 0. So the system wins iff GF(sys acceptance) ∨ FG(¬env acceptance),
    i.e. iff (∀i. GF A_i) → (∀j. GF J_j). Dead ends go to sinks: an env node without legal
    moves to a system-winning sink, a sys node without legal answers to an env-winning one.
    The counters are deterministic, so s is winning iff (s, 0, 0, 0) is.
    """
    m, k = len(game.env_liveness), len(game.sys_liveness)
    n_in, n_out = game.n_inputs, game.n_outputs
    pg = _ParityGame([], [], [], [])
    sys_sink = pg.add(SYS, 2)
    env_sink = pg.add(ENV, 1)
    pg.edge(sys_sink, sys_sink)
    pg.edge(env_sink, env_sink)
    env_node: dict[tuple[int, int, int, int], int] = {}
    for s in range(game.n_states):
        for a in range(m):
            for g in range(k):
                for p in range(3):
                    env_node[s, a, g, p] = pg.add(ENV, p)

    def bit(bits: int, t: int) -> bool:
        return bool(bits >> t & 1)

    for s in range(game.n_states):
        for a in range(m):
            for g in range(k):
                sys_nodes = []
                for i in range(1 << n_in):
                    if not bit(game.env_trans, game.transition(s, i)):
                        continue
                    u = pg.add(SYS, 0)
                    sys_nodes.append(u)
                    for o in range(1 << n_out):
                        s_next = i | (o << n_in)
                        t = game.transition(s, s_next)
                        if not bit(game.sys_trans, t):
                            continue
                        a2 = a + 1 if bit(game.env_liveness[a], t) else a
                        g2 = g + 1 if bit(game.sys_liveness[g], t) else g
                        p = 2 if g2 == k else 1 if a2 == m else 0
                        pg.edge(u, env_node[s_next, a2 % m, g2 % k, p])
                    if not pg.succ[u]:
                        pg.edge(u, env_sink)
                for p in range(3):
                    v = env_node[s, a, g, p]
                    for u in sys_nodes:
                        pg.edge(v, u)
                    if not sys_nodes:
                        pg.edge(v, sys_sink)
    won, _ = _zielonka(pg, set(range(len(pg.owner))))
    return sum(1 << s for s in range(game.n_states) if env_node[s, 0, 0, 0] in won)


def _attractor(pg: _ParityGame, target: set[int], player: int, nodes: set[int]) -> set[int]:
    """Nodes of the subgame `nodes` from which `player` can force a visit to `target`."""
    attr = set(target)
    left: dict[int, int] = {}  # opponent nodes: successors not yet known to be in attr
    todo = list(target)
    while todo:
        v = todo.pop()
        for u in pg.pred[v]:
            if u not in nodes or u in attr:
                continue
            if pg.owner[u] != player:
                if u not in left:
                    left[u] = sum(1 for w in pg.succ[u] if w in nodes)
                left[u] -= 1
                if left[u] > 0:
                    continue
            attr.add(u)
            todo.append(u)
    return attr


def _zielonka(pg: _ParityGame, nodes: set[int]) -> tuple[set[int], set[int]]:
    """(system's winning region, environment's) of the subgame on `nodes` (max parity)."""
    if not nodes:
        return set(), set()
    d = max(pg.prio[v] for v in nodes)
    player = d % 2
    top = {v for v in nodes if pg.prio[v] == d}
    a = _attractor(pg, top, player, nodes)
    sub = _zielonka(pg, nodes - a)
    if not sub[1 - player]:
        won = [set(), set()]
        won[player] = set(nodes)
        return won[0], won[1]
    b = _attractor(pg, sub[1 - player], 1 - player, nodes)
    sub2 = _zielonka(pg, nodes - b)
    won = [set(sub2[0]), set(sub2[1])]
    won[1 - player] |= b
    return won[0], won[1]


# --- verdicts and strategy checks ----------------------------------------------------------


def realizable(game: ExplicitGame, win: int, semantics: object) -> bool:
    """Standard: ∀ inputs. ENV_INIT → ∃ outputs. SYS_INIT ∧ W.
    Robotics: every state satisfying ENV_INIT ∧ SYS_INIT is in W."""
    if _semantics_name(semantics) == ROBOTICS:
        return (game.env_init & game.sys_init & ~win) == 0
    good_inputs = {game.inputs_of(s) for s in members(game.sys_init & win)}
    return all(game.inputs_of(s) in good_inputs for s in members(game.env_init))


def check_strategy(game: ExplicitGame, win: int, automaton, semantics: object) -> list[str]:
    """Problems of an explicit strategy (teamsynth.slugs.automaton.Automaton), independently
    of the project's verifier: every node in W; every edge a legal move of both players; the
    initial nodes covering the init condition; and, at the nodes reachable from the initial
    ones (all nodes when `automaton.initial` is unknown), every legal env move answered and
    no cycle on which all assumptions hold but some guarantee never does.
    """
    problems: list[str] = []
    if tuple(automaton.variables) != game.variables:
        return [f"automaton variables {automaton.variables} != spec's {game.variables}"]
    states = [game.state_of(node.state) for node in automaton.nodes]
    reachable = reachable_nodes(automaton)
    for v, s in enumerate(states):
        if not win >> s & 1:
            problems.append(f"node {v} {game.valuation(s)} is not in the winning set")
        for w in automaton.nodes[v].trans:
            t = game.transition(s, states[w])
            if not game.env_trans >> t & 1:
                problems.append(f"edge {v}->{w} violates ENV_TRANS")
            if not game.sys_trans >> t & 1:
                problems.append(f"edge {v}->{w} violates SYS_TRANS")
    for v in sorted(reachable):
        covered = {game.inputs_of(states[w]) for w in automaton.nodes[v].trans}
        for i in range(1 << game.n_inputs):
            if game.env_trans >> game.transition(states[v], i) & 1 and i not in covered:
                problems.append(f"node {v}: legal next inputs {i:b} have no successor")
    problems += _check_initial(game, automaton, states, semantics)
    problems += _check_cycles(game, automaton, states, reachable)
    return problems


def reachable_nodes(automaton) -> set[int]:
    """The nodes reachable from the initial ones (every node where none are recorded)."""
    count = len(automaton.nodes)
    if automaton.initial is None:
        return set(range(count))
    seen = set(range(automaton.initial))
    todo = list(seen)
    while todo:
        for w in automaton.nodes[todo.pop()].trans:
            if w not in seen:
                seen.add(w)
                todo.append(w)
    return seen


def _check_initial(game: ExplicitGame, automaton, states: list[int], semantics) -> list[str]:
    if automaton.initial is None:
        return []
    init = states[: automaton.initial]
    problems = [
        f"initial node {v} violates ENV_INIT/SYS_INIT"
        for v, s in enumerate(init)
        if not (game.env_init & game.sys_init) >> s & 1
    ]
    if _semantics_name(semantics) == ROBOTICS:
        missing = set(members(game.env_init & game.sys_init)) - set(init)
        problems += [f"init state {game.valuation(s)} has no initial node" for s in missing]
    else:
        have = {game.inputs_of(s) for s in init}
        need = {game.inputs_of(s) for s in members(game.env_init)}
        problems += [f"initial inputs {i:b} have no initial node" for i in need - have]
    return problems


def _check_cycles(
    game: ExplicitGame, automaton, states: list[int], reachable: set[int]
) -> list[str]:
    """For each guarantee J: drop the edges satisfying J; a strongly connected component of
    what is left, with an edge inside it for every assumption, is a losing cycle."""
    problems = []
    edges = [
        (v, w, game.transition(states[v], states[w]))
        for v, node in enumerate(automaton.nodes)
        for w in node.trans
        if v in reachable
    ]
    for j, j_live in enumerate(game.sys_liveness):
        kept = [(v, w, t) for v, w, t in edges if not j_live >> t & 1]
        comp = _scc(len(states), [(v, w) for v, w, _ in kept])
        for c in set(comp):
            inside = [t for v, w, t in kept if comp[v] == c == comp[w]]
            if inside and all(any(a >> t & 1 for t in inside) for a in game.env_liveness):
                members_ = sorted(v for v in range(len(states)) if comp[v] == c)
                problems.append(
                    f"cycle through nodes {members_} satisfies every assumption but never "
                    f"guarantee {j}"
                )
    return problems


def check_counterstrategy(game: ExplicitGame, win: int, automaton, semantics: object) -> list[str]:
    """Problems of an environment strategy (teamsynth's counterstrategy automaton), judged by
    the plays it allows, not by its memory: every node outside W; at a node with successors,
    one next input that ENV_TRANS allows and, as successors, every legal answer of the system
    (so the system cannot leave the graph); a node without successors names in "dead_ends" a
    legal input the system cannot answer; the initial nodes satisfy both init sections and
    (standard semantics) are every SYS_INIT state for one ENV_INIT input; and every infinite
    play meets every assumption (no cycle avoiding one) and misses some guarantee (no strongly
    connected component with an edge of every guarantee inside it).
    """
    if tuple(automaton.variables) != game.variables:
        return [f"automaton variables {automaton.variables} != spec's {game.variables}"]
    states = [game.state_of(node.state) for node in automaton.nodes]
    problems = [
        f"node {v} {game.valuation(s)} is in the system's winning set"
        for v, s in enumerate(states)
        if win >> s & 1
    ]
    for v in range(len(states)):
        problems += _env_move_problems(game, automaton, states, v)
    problems += _env_start_problems(game, automaton, states, semantics)
    problems += _env_cycle_problems(game, automaton, states)
    return problems


def _answers(game: ExplicitGame, s: int, inputs: int) -> list[int]:
    """The system's legal next outputs after next inputs `inputs` at state s, ascending."""
    return [
        o
        for o in range(1 << game.n_outputs)
        if game.sys_trans >> game.transition(s, inputs | o << game.n_inputs) & 1
    ]


def _env_move_problems(game: ExplicitGame, automaton, states: list[int], v: int) -> list[str]:
    s, succ = states[v], automaton.nodes[v].trans
    if not succ:
        picked = automaton.meta.get("dead_ends", {}).get(str(v))
        if picked is None:
            return [f"node {v} has no successors and names no dead-end input"]
        inputs = sum(1 << k for k, b in enumerate(picked) if b)
        if not game.env_trans >> game.transition(s, inputs) & 1:
            return [f"node {v}: dead-end input {picked} violates ENV_TRANS"]
        answers = _answers(game, s, inputs)
        return [f"node {v}: dead-end input {picked} has answers {answers}"] if answers else []
    chosen = {game.inputs_of(states[w]) for w in succ}
    if len(chosen) != 1:
        return [f"node {v}: successors disagree on the next input {sorted(chosen)}"]
    (inputs,) = chosen
    problems = []
    if not game.env_trans >> game.transition(s, inputs) & 1:
        problems.append(f"node {v}: next input {inputs:b} violates ENV_TRANS")
    got = sorted(states[w] >> game.n_inputs for w in succ)
    if got != _answers(game, s, inputs):
        problems.append(f"node {v}: successor outputs {got} != legal answers")
    return problems


def _env_start_problems(game: ExplicitGame, automaton, states: list[int], semantics) -> list[str]:
    init = states[: automaton.initial]
    if not init:  # only right if the system has no initial state for a losing input
        if automaton.meta.get("initial_dead_end") and _semantics_name(semantics) == STANDARD:
            starts = {game.inputs_of(s) for s in members(game.sys_init)}
            if any(game.inputs_of(s) not in starts for s in members(game.env_init)):
                return []
        return ["no initial node"]
    problems = [
        f"initial node {v} violates ENV_INIT/SYS_INIT"
        for v, s in enumerate(init)
        if not (game.env_init & game.sys_init) >> s & 1
    ]
    if _semantics_name(semantics) == STANDARD:
        chosen = {game.inputs_of(s) for s in init}
        if len(chosen) != 1:
            return [*problems, f"initial nodes use several inputs {sorted(chosen)}"]
        (inputs,) = chosen
        need = {s for s in members(game.sys_init) if game.inputs_of(s) == inputs}
        if set(init) != need:
            problems.append(f"initial nodes are not every SYS_INIT state for inputs {inputs:b}")
    return problems


def _env_cycle_problems(game: ExplicitGame, automaton, states: list[int]) -> list[str]:
    # a counterstrategy without initial nodes has no play to check
    seen = set() if automaton.initial is None else reachable_nodes(automaton)
    edges = [
        (v, w, game.transition(states[v], states[w]))
        for v in sorted(seen)
        for w in automaton.nodes[v].trans
    ]
    problems = []
    for i, a_live in enumerate(game.env_liveness):
        avoiding = [(v, w) for v, w, t in edges if not a_live >> t & 1]
        comp = _scc(len(states), avoiding)
        if any(comp[v] == comp[w] for v, w in avoiding):
            problems.append(f"a play can cycle avoiding assumption {i} for ever")
    comp = _scc(len(states), [(v, w) for v, w, _ in edges])
    for c in set(comp):
        inside = [t for v, w, t in edges if comp[v] == c == comp[w]]
        if inside and all(any(j >> t & 1 for t in inside) for j in game.sys_liveness):
            problems.append(f"a cycle through component {c} meets every guarantee")
    return problems


def _scc(count: int, edges: list[tuple[int, int]]) -> list[int]:
    """Component number of every node (iterative Tarjan)."""
    succ: list[list[int]] = [[] for _ in range(count)]
    for v, w in edges:
        succ[v].append(w)
    index = [-1] * count
    low = [0] * count
    comp = [-1] * count
    on_stack = [False] * count
    stack: list[int] = []
    counter = 0
    for root in range(count):
        if index[root] >= 0:
            continue
        work = [(root, 0)]
        while work:
            v, i = work.pop()
            if i == 0:
                index[v] = low[v] = counter
                counter += 1
                stack.append(v)
                on_stack[v] = True
            if i < len(succ[v]):
                work.append((v, i + 1))
                w = succ[v][i]
                if index[w] < 0:
                    work.append((w, 0))
                elif on_stack[w]:
                    low[v] = min(low[v], index[w])
                continue
            if low[v] == index[v]:
                while True:
                    w = stack.pop()
                    on_stack[w] = False
                    comp[w] = v
                    if w == v:
                        break
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[v])
    return comp


@dataclass(frozen=True)
class Solution:
    game: ExplicitGame
    win: int

    def realizable(self, semantics: object) -> bool:
        return realizable(self.game, self.win, semantics)

    def winning(self, valuation: dict[str, bool]) -> bool:
        return bool(self.win >> self.game.state_of(valuation) & 1)


def solve(spec: Spec, cross_check: bool = False) -> Solution:
    """Winning set by the triple fixpoint; with `cross_check`, also by Zielonka, and the two
    must agree (AssertionError with both sets otherwise)."""
    game = build_game(spec)
    win = win_fixpoint(game)
    if cross_check:
        other = win_zielonka(game)
        if other != win:
            raise AssertionError(
                f"oracle disagrees with itself: fixpoint {members(win)} vs "
                f"zielonka {members(other)}"
            )
    return Solution(game, win)
