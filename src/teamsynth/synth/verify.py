"""The independent strategy verifier: does an explicit automaton win the GR(1) game of a spec?

It checks the automaton's graph directly and shares nothing with the engine but the spec
reader: no fixpoint, no winning set, no strategy BDD, and not the engine's formula-to-BDD
translation either (formulas are evaluated here, see `_compile` and `_section_bdd`), so a bug
there cannot hide itself. A strategy wins iff

1. its variables are the spec's (inputs, then outputs, in declaration order);
2. every initial node satisfies ENV_INIT ∧ SYS_INIT, and the initial nodes cover what the
   semantics demands (standard: every input allowed by ENV_INIT has an initial node with those
   inputs; robotics: every state allowed by ENV_INIT ∧ SYS_INIT is an initial node's state);
3. every transition u → v satisfies SYS_TRANS and ENV_TRANS on (pre = u, post = v) (a
   strategy should only take inputs the environment may give);
4. every reachable node has a successor for every next input ENV_TRANS allows there;
5. no reachable cycle satisfies every ENV_LIVENESS assumption infinitely often while never
   satisfying some SYS_LIVENESS guarantee.

Given 3 and 4, the plays consistent with the strategy are exactly the infinite paths from the
initial nodes (finite ones end where the environment has no legal move, a system win), so 5
is the whole liveness question.

Which nodes are initial: nodes 0..k-1, with k = `automaton.initial` when the file records it
(teamsynth's files do). SLUGS's own files do not; SLUGS numbers first, with rank 0, every
winning state allowed by ENV_INIT ∧ SYS_INIT, and it identifies nodes by (state, rank), so no
later node can have rank 0 and such a state. For those files k is therefore the length of the
longest prefix of nodes with rank 0 whose states satisfy ENV_INIT ∧ SYS_INIT.

Transitions (check 3) are checked at every node, reachable or not: the check is local, and a
transition in the file that breaks the spec is a defect whatever leads to it (a tool may start
anywhere, e.g. hand over to a node found by its state). Input coverage and liveness (4, 5) are
properties of the plays, so they look only at the nodes reachable from the initial ones.

Liveness (5), why one SCC decomposition per guarantee suffices: a play violates guarantee j
while meeting every assumption iff from some point on it uses only edges that fail J_j and
uses an edge of each A_i infinitely often. The edges it uses infinitely often lie inside one
strongly connected component of the graph without J_j-edges. Conversely, if such an SCC has,
for every i, an internal edge satisfying A_i, one cycle inside it runs through all of those
edges (the component is strongly connected), and a path to the component followed by that
cycle forever is a losing play. The assumptions form a conjunction of Büchi conditions, which
a single SCC satisfies or not as a whole, so (unlike Streett or Rabin emptiness) no component
ever needs to be split further and refined.

Problems name their part as "variables", "structure", "ENV_INIT", "SYS_INIT", "initial
coverage", "SYS_TRANS", "ENV_TRANS", "ENV_TRANS coverage" or "SYS_LIVENESS j" (j counts from 0,
as SLUGS's ranks do); at most MAX_PER_PART are listed per part, the rest only counted.

Speed and memory (a strategy may have millions of nodes and a hundred million transitions):
the nodes are arrays (one row of bits per variable, successors as CSR offsets and targets,
taken as they are from the file's reader), and formulas are evaluated bit-parallel (one bit
per edge, numpy arrays) on a batch of transitions at a time, clause by clause, so the first
violated clause of every edge comes for free. BDDs are used only where a check quantifies
over valuations (the coverage checks 2 and 4), on a manager of the verifier's own holding
just ENV_INIT, SYS_INIT and ENV_TRANS (never SYS_TRANS, often the largest). Coverage is
decided by counting: distinct inputs of the successors against the valuations of ENV_TRANS
with the node's values fixed, counted for thousands of nodes at once in one pass over the
BDD's nodes (`_restricted_counts`); a BDD difference is formed only to show a missing
valuation. SCCs come from an iterative Tarjan (no recursion limit).
"""

from __future__ import annotations

import time
from array import array
from collections import deque
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from itertools import chain
from typing import TypeVar

import numpy as np

from teamsynth.errors import InvariantViolation, check
from teamsynth.graphs import gather
from teamsynth.slugs.automaton import Automaton, AutomatonNode, ColumnNodes, NodeBlocks
from teamsynth.slugs.formula import Formula
from teamsynth.slugs.slugsin import Clause, Spec
from teamsynth.synth import cudd
from teamsynth.synth.result import Semantics

#: how many problems of one part (e.g. "SYS_TRANS") are listed; the rest are only counted
MAX_PER_PART = 20
#: clause text longer than this is shortened in messages
_TEXT_WIDTH = 72
#: cells of _restricted_counts' table (BDD nodes × rows, floats) at a time: 32 MB
_COUNT_CELLS = 1 << 22
#: transitions evaluated at a time (what is made per transition stays a few times this)
_BATCH = 1 << 20


@dataclass(frozen=True)
class Problem:
    """One reason the automaton is not a winning strategy, located at a node when there is one."""

    node: int | None
    part: str
    message: str

    def __str__(self) -> str:
        return f"node {self.node}: {self.message}" if self.node is not None else self.message


@dataclass(frozen=True)
class VerificationReport:
    """What the verifier found. `ok` iff no problem; the counts say how much was checked."""

    problems: tuple[Problem, ...]
    semantics: Semantics
    nodes: int = 0
    #: transitions checked against SYS_TRANS and ENV_TRANS (all of the automaton's)
    transitions: int = 0
    #: nodes reachable from the initial nodes (checked for input coverage and liveness)
    reachable: int = 0
    initial: int = 0
    #: True when the file did not record its initial nodes (SLUGS's files) and k was inferred
    initial_inferred: bool = False
    #: problems found beyond MAX_PER_PART per part: counted, not listed
    omitted: int = 0
    seconds: float = field(default=0.0, compare=False)

    @property
    def ok(self) -> bool:
        return not self.problems

    def summary(self) -> str:
        head = (
            f"{self.nodes} nodes ({self.initial} initial"
            f"{', inferred' if self.initial_inferred else ''}, {self.reachable} reachable), "
            f"{self.transitions} transitions, {self.semantics.value} semantics"
        )
        if self.ok:
            return f"winning strategy: {head}"
        more = f" (and {self.omitted} more)" if self.omitted else ""
        return f"NOT a winning strategy: {len(self.problems)} problems{more}; {head}"


def verify(spec: Spec, automaton: Automaton, semantics: Semantics) -> VerificationReport:
    """Check that `automaton` is a winning strategy for `spec` under `semantics`."""
    start = time.perf_counter()
    v = _Verifier(spec, automaton, semantics)
    v.run()
    return VerificationReport(
        problems=tuple(v.problems),
        semantics=semantics,
        nodes=len(automaton.nodes),
        transitions=v.transitions,
        reachable=v.reachable_count,
        initial=v.initial,
        initial_inferred=v.initial_inferred,
        omitted=v.omitted,
        seconds=time.perf_counter() - start,
    )


# ----------------------------------------------------------------------------------------
# Bit-parallel formula evaluation: one bit per edge (or node), packed eight to a byte.


@dataclass(frozen=True)
class _Program:
    """A formula DAG as straight-line code; `free[k]`: slots no longer needed after step k."""

    steps: tuple[tuple[str, int, int, str | None], ...]
    free: tuple[tuple[int, ...], ...]


def _compile(f: Formula) -> _Program:
    """Post-order steps over the DAG (shared nodes once), without recursion."""
    slot: dict[int, int] = {}
    steps: list[tuple[str, int, int, str | None]] = []
    stack: list[tuple[Formula, bool]] = [(f, False)]
    while stack:
        g, expanded = stack.pop()
        if id(g) in slot:
            continue
        if g.args and not expanded:
            stack.append((g, True))
            stack.extend((a, False) for a in reversed(g.args) if id(a) not in slot)
            continue
        a = slot[id(g.args[0])] if g.args else -1
        b = slot[id(g.args[1])] if len(g.args) > 1 else -1
        slot[id(g)] = len(steps)
        steps.append((g.op, a, b, g.name))
    last_use: dict[int, int] = {}
    for k, (_, a, b, _) in enumerate(steps):
        for s in (a, b):
            if s >= 0:
                last_use[s] = k
    free: list[list[int]] = [[] for _ in steps]
    for s, k in last_use.items():
        free[k].append(s)
    return _Program(tuple(steps), tuple(tuple(x) for x in free))


_T = TypeVar("_T")


def _operand(vals: list[_T | None], k: int) -> _T:
    """Step k's value, which a straight-line program computes before any step reads it and
    frees only after its last reader (`_Program.free`)."""
    v = vals[k]
    if v is None:
        raise InvariantViolation(
            f"internal invariant failed: step {k} read before or after it lived"
        )
    return v


class _Columns:
    """Packed truth values of every variable on a batch of edges (src → dst), made lazily."""

    def __init__(
        self, index: dict[str, int], states_t: np.ndarray, src: np.ndarray, dst: np.ndarray
    ):
        self.index = index
        self.states_t = states_t  # variables × nodes, uint8
        self.src = src
        self.dst = dst
        self.count = len(src)
        nbytes = (self.count + 7) // 8
        self.ones = np.full(nbytes, 0xFF, dtype=np.uint8)
        self.zeros = np.zeros(nbytes, dtype=np.uint8)
        self.cache: dict[str, np.ndarray] = {}

    def column(self, name: str) -> np.ndarray:
        col = self.cache.get(name)
        if col is None:
            primed = name.endswith("'")
            row = self.states_t[self.index[name[:-1] if primed else name]]
            col = np.packbits(row[self.dst if primed else self.src])
            self.cache[name] = col
        return col

    def run(self, program: _Program) -> np.ndarray:
        """The formula's truth value on every edge, as a bool array."""
        vals: list[np.ndarray | None] = [None] * len(program.steps)
        for k, (op, a, b, name) in enumerate(program.steps):
            if op == "var":
                r = self.column(name)  # type: ignore[arg-type]
            elif op == "1":
                r = self.ones
            elif op == "0":
                r = self.zeros
            elif op == "!":
                r = np.invert(_operand(vals, a))
            elif op == "&":
                r = np.bitwise_and(_operand(vals, a), _operand(vals, b))
            elif op == "|":
                r = np.bitwise_or(_operand(vals, a), _operand(vals, b))
            else:
                r = np.bitwise_xor(_operand(vals, a), _operand(vals, b))
            vals[k] = r
            for s in program.free[k]:
                vals[s] = None
        out = _operand(vals, len(vals) - 1)
        return np.unpackbits(out, count=self.count).astype(bool)


def _section_bdd(mgr: cudd.BDD, program: _Program) -> cudd.Function:
    """A formula's BDD, built by running its straight-line program (the same one the edges
    are evaluated with) on BDDs instead of packed bits."""
    vals: list[cudd.Function | None] = [None] * len(program.steps)
    for k, (op, a, b, name) in enumerate(program.steps):
        if op == "var":
            r = mgr.var(name)
        elif op == "1":
            r = mgr.true
        elif op == "0":
            r = mgr.false
        elif op == "!":
            r = ~_operand(vals, a)
        elif op == "&":
            r = _operand(vals, a) & _operand(vals, b)
        elif op == "|":
            r = _operand(vals, a) | _operand(vals, b)
        else:
            r = mgr.apply(
                "xor", _operand(vals, a), _operand(vals, b)
            )  # dd.cudd.Function has no `^`
        vals[k] = r
        for s in program.free[k]:
            vals[s] = None
    return _operand(vals, len(vals) - 1)


# ----------------------------------------------------------------------------------------


def _shorten(text: str) -> str:
    return text if len(text) <= _TEXT_WIDTH else text[: _TEXT_WIDTH - 1] + "…"


def _cite(clause: Clause) -> str:
    return f"line {clause.line}: `{_shorten(clause.text)}`"


def _valuation(names: Sequence[str], values: Iterable[int | bool]) -> str:
    text = ", ".join(f"{n}={int(b)}" for n, b in zip(names, values, strict=True))
    return text or "(no variables)"


class _Verifier:
    def __init__(self, spec: Spec, automaton: Automaton, semantics: Semantics):
        self.spec = spec
        self.aut = automaton
        self.semantics = semantics
        self.problems: list[Problem] = []
        self.per_part: dict[str, int] = {}
        self.omitted = 0
        self.transitions = 0
        self.reachable_count = 0
        self.initial = 0
        self.initial_inferred = automaton.initial is None
        self.names = spec.inputs + spec.outputs
        self.index = {n: i for i, n in enumerate(self.names)}
        self._mgr: cudd.BDD | None = None
        self._bdds: dict[str, cudd.Function] = {}

    # -- bookkeeping ---------------------------------------------------------------------

    def full(self, part: str) -> bool:
        """True once `part` has listed MAX_PER_PART problems; then the caller's one is counted
        in `omitted` instead (and the caller skips working out its message)."""
        if self.per_part.get(part, 0) < MAX_PER_PART:
            return False
        self.omitted += 1
        return True

    def report(self, node: int | None, part: str, message: str) -> None:
        if not self.full(part):
            self.per_part[part] = self.per_part.get(part, 0) + 1
            self.problems.append(Problem(node, part, message))

    def bdd(self, section: str) -> cudd.Function:
        """Conjunction of a section's clauses, on the verifier's own manager (built lazily)."""
        if self._mgr is None:
            self._mgr = cudd.new_manager(reorder=False)
            for v in self.names:
                self._mgr.declare(v, v + "'")
        if section not in self._bdds:
            u = self._mgr.true
            for c in self.spec.section(section):
                u &= _section_bdd(self._mgr, _compile(c.formula))
            self._bdds[section] = u
        return self._bdds[section]

    def cube(self, names: Sequence[str], values: Sequence[int]) -> cudd.Function:
        mgr = self._mgr
        assert mgr is not None
        u = mgr.true
        for n, b in zip(names, values, strict=True):
            u &= mgr.var(n) if b else ~mgr.var(n)
        return u

    # -- the checks ----------------------------------------------------------------------

    def run(self) -> None:
        if not self.check_variables() or not self.load():
            return
        self.check_initial()
        self.check_transitions()
        reachable = self.reachable_nodes()
        self.reachable_count = int(reachable.sum())
        self.check_input_coverage(reachable)
        self.check_liveness(reachable)

    def check_variables(self) -> bool:
        got, want = tuple(self.aut.variables), self.names
        if got == want:
            return True
        missing = [v for v in want if v not in got]
        extra = [v for v in got if v not in want]
        detail = []
        if missing:
            detail.append("missing " + ", ".join(missing))
        if extra:
            detail.append("not in the spec " + ", ".join(extra))
        if not detail:
            detail.append(f"same names in another order: {', '.join(got)}")
        self.report(
            None,
            "variables",
            "the automaton's variables are not the spec's inputs then outputs "
            f"({', '.join(want) or 'none'}): {'; '.join(detail)}",
        )
        return False

    def load(self) -> bool:
        """The automaton as arrays (see _graph); False on a malformed one."""
        aut, n = self.aut, len(self.aut.nodes)
        ok = True
        if aut.initial is not None and not 0 <= aut.initial <= n:
            self.report(None, "structure", f"{aut.initial} initial nodes, but only {n} nodes")
            ok = False
        graph = _graph(aut.nodes, len(self.names))
        for i in graph.bad_states:
            self.report(i, "structure", f"state must hold {len(self.names)} values 0/1")
        self.n = n
        self.bits, self.ranks = graph.bits, graph.ranks
        self.offsets, self.targets = graph.offsets, graph.targets
        self.transitions = len(self.targets)
        bad_edges = np.flatnonzero((self.targets < 0) | (self.targets >= n))
        seen: set[int] = set()
        for e in bad_edges.tolist():
            u = self.source_of(e)
            if u not in seen:
                seen.add(u)
                self.report(
                    u, "structure", f"successor {self.targets[e]} is not a node (0..{n - 1})"
                )
        return ok and not graph.bad_states and not len(bad_edges)

    def source_of(self, edge: int) -> int:
        return int(np.searchsorted(self.offsets, edge, side="right")) - 1

    def successors(self, u: int) -> np.ndarray:
        return self.targets[self.offsets[u] : self.offsets[u + 1]]

    def edge_batches(self) -> Iterator[tuple[int, np.ndarray, np.ndarray]]:
        """(first edge, sources, targets) for runs of whole nodes of about _BATCH edges,
        so that what is made per edge (columns, truth values) stays small."""
        n, offsets = self.n, self.offsets
        u = 0
        while u < n:
            w = int(np.searchsorted(offsets, offsets[u] + _BATCH, side="right")) - 1
            w = min(max(w, u + 1), n)
            first, last = int(offsets[u]), int(offsets[w])
            src = np.repeat(np.arange(u, w, dtype=np.int64), np.diff(offsets[u : w + 1]))
            yield first, src, self.targets[first:last]
            u = w

    def edge_truth(self, clauses: Sequence[Clause]) -> list[np.ndarray]:
        """Each clause's truth value on every transition (one bool per transition)."""
        programs = [_compile(c.formula) for c in clauses]
        out = [np.empty(self.transitions, dtype=bool) for _ in programs]
        for first, src, dst in self.edge_batches():
            cols = _Columns(self.index, self.bits, src, dst)
            for truth, program in zip(out, programs, strict=True):
                truth[first : first + len(src)] = cols.run(program)
        return out

    def rows(
        self, variables: Sequence[int], nodes: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """The distinct rows of the node × variable matrix of `variables` (over all nodes,
        or `nodes`), and each node's index among them; see _rows."""
        return _rows(self.bits, list(variables), nodes)

    def init_truth(self) -> tuple[np.ndarray, np.ndarray, list[np.ndarray], list[np.ndarray]]:
        """Per node: ENV_INIT, SYS_INIT, and each clause of both, evaluated on its state."""
        n = self.n
        ids = np.arange(n, dtype=np.int64)
        cols = _Columns(self.index, self.bits, ids, ids)
        env = [cols.run(_compile(c.formula)) for c in self.spec.env_init]
        sys = [cols.run(_compile(c.formula)) for c in self.spec.sys_init]
        all_env = np.logical_and.reduce(env) if env else np.ones(n, dtype=bool)
        all_sys = np.logical_and.reduce(sys) if sys else np.ones(n, dtype=bool)
        return all_env, all_sys, env, sys

    def check_initial(self) -> None:
        aut = self.aut
        env_ok, sys_ok, env, sys = self.init_truth()
        legal = env_ok & sys_ok
        if aut.initial is not None:
            k = aut.initial
        else:
            prefix = np.flatnonzero(~(legal & (self.ranks == 0)))
            k = int(prefix[0]) if len(prefix) else len(legal)
        self.initial = k
        for i in np.flatnonzero(~legal[:k]):
            for section, truth in (("ENV_INIT", env), ("SYS_INIT", sys)):
                clauses = self.spec.section(section)
                bad = next((c for c, t in zip(clauses, truth, strict=True) if not t[i]), None)
                if bad is not None:
                    self.report(int(i), section, f"initial node violates {section} ({_cite(bad)})")
                    break
        good = np.flatnonzero(legal[:k])
        self.check_initial_coverage(good)

    def check_initial_coverage(self, good: np.ndarray) -> None:
        env_init = self.bdd("ENV_INIT")
        mgr = self._mgr
        assert mgr is not None
        if self.semantics is Semantics.STANDARD:
            names, width = self.spec.inputs, len(self.spec.inputs)
            target = env_init
            demand = "an input allowed by ENV_INIT"
            rule = "standard semantics: every such input needs an initial node"
        else:
            names, width = self.names, len(self.names)
            target = env_init & self.bdd("SYS_INIT")
            demand = "a state allowed by ENV_INIT ∧ SYS_INIT"
            rule = "robotics semantics: every such state must be an initial node"
        rows, _ = self.rows(range(width), good)
        if len(rows) == _count(mgr, target, width):
            return  # the initial nodes' distinct rows, all inside `target`, fill it
        covered = mgr.false
        for row in rows.tolist():
            covered |= self.cube(names, row)
        missing = target & ~covered
        check(missing != mgr.false, "a short count means a missing initial valuation")
        example = mgr.pick(missing, care_vars=set(names))
        how = " (inferred: the file does not record them)" if self.initial_inferred else ""
        self.report(
            None,
            "initial coverage",
            f"no initial node for {demand}: {_valuation(names, (example[v] for v in names))}"
            f" ({rule}; the automaton has {self.initial} initial nodes{how})",
        )

    def check_transitions(self) -> None:
        """SYS_TRANS and ENV_TRANS on every transition, a batch of transitions at a time;
        each failing transition is named with its first failing clause."""
        sections = [(s, self.spec.section(s)) for s in ("SYS_TRANS", "ENV_TRANS")]
        programs = [[_compile(c.formula) for c in clauses] for _, clauses in sections]
        failing: list[list[tuple[int, int, int]]] = [[], []]  # (source, target, clause)
        self.env_legal = np.empty(self.transitions, dtype=bool)
        for first, src, dst in self.edge_batches():
            cols = _Columns(self.index, self.bits, src, dst)
            for s, progs in enumerate(programs):
                first_bad = np.full(len(src), -1, dtype=np.int64)
                for k, program in enumerate(progs):
                    first_bad[~cols.run(program) & (first_bad < 0)] = k
                if s == 1:
                    self.env_legal[first : first + len(src)] = first_bad < 0
                bad = np.flatnonzero(first_bad >= 0)
                room = MAX_PER_PART - len(failing[s])
                self.omitted += max(len(bad) - room, 0)
                failing[s] += zip(
                    src[bad[:room]].tolist(),
                    dst[bad[:room]].tolist(),
                    first_bad[bad[:room]].tolist(),
                    strict=True,
                )
        for (section, clauses), listed in zip(sections, failing, strict=True):
            for u, v, k in listed:
                why = " (a strategy should only take inputs the environment may give)"
                self.report(
                    u,
                    section,
                    f"transition to node {v} violates {section} "
                    f"({_cite(clauses[k])})" + (why if section == "ENV_TRANS" else ""),
                )

    def reachable_nodes(self) -> np.ndarray:
        """Breadth-first from the initial nodes, a layer at a time, each layer's successors
        gathered in runs of about _BATCH edges (a layer may hold most of the edges)."""
        seen = np.zeros(self.n, dtype=bool)
        frontier = np.arange(self.initial, dtype=np.int64)
        seen[frontier] = True
        while len(frontier):
            degrees = self.offsets[frontier + 1] - self.offsets[frontier]
            cuts = np.searchsorted(np.cumsum(degrees), np.arange(_BATCH, degrees.sum(), _BATCH))
            layer = []
            for run in np.split(frontier, cuts):
                succ = gather(self.offsets, self.targets, run)
                new = np.unique(succ[~seen[succ]])
                seen[new] = True
                layer.append(new)
            frontier = np.concatenate(layer).astype(np.int64)
        return seen

    def check_input_coverage(self, reachable: np.ndarray) -> None:
        """ENV_TRANS at u, minus the successors' next inputs, must be empty (u reachable).

        Fast path by counting: the env-legal successors' distinct next inputs all lie in
        ENV_TRANS|u, so they cover it iff there are as many as ENV_TRANS|u has valuations.
        The BDD difference is formed only where the counts differ, for an example.
        """
        env_trans = self.bdd("ENV_TRANS")
        mgr = self._mgr
        assert mgr is not None
        inputs = self.spec.inputs
        post_inputs = tuple(v + "'" for v in inputs)
        nodes_r = np.flatnonzero(reachable)
        if not len(nodes_r):
            return
        # ENV_TRANS restricted to u depends only on u's values of its pre variables
        support = env_trans.support
        pre_support = [v for v in self.names if v in support]
        proj, proj_id = self.rows([self.index[v] for v in pre_support], nodes_r)
        expected = _restricted_counts(mgr, env_trans, pre_support, proj, set(post_inputs))
        in_rows, in_id = self.rows(range(len(inputs)))
        have = np.zeros(self.n, dtype=np.int64)
        for first, src, dst in self.edge_batches():  # a batch holds whole nodes
            legal = self.env_legal[first : first + len(src)] & reachable[src]
            pairs = np.sort(src[legal] * len(in_rows) + in_id[dst[legal]])
            distinct = pairs[np.concatenate(([True], pairs[1:] != pairs[:-1]))[: len(pairs)]]
            have += np.bincount(distinct // len(in_rows), minlength=self.n)
        short = np.flatnonzero(have[nodes_r] != expected[proj_id])
        for k in short.tolist():
            if self.full("ENV_TRANS coverage"):
                continue
            u = int(nodes_r[k])
            covered = mgr.false
            for i in np.unique(in_id[self.successors(u)]).tolist():
                covered |= self.cube(post_inputs, in_rows[i].tolist())
            here = dict(zip(pre_support, map(bool, proj[proj_id[k]].tolist()), strict=True))
            missing = mgr.let(here, env_trans) & ~covered
            check(missing != mgr.false, "a short count means a missing input")
            example = mgr.pick(missing, care_vars=set(post_inputs))
            self.report(
                u,
                "ENV_TRANS coverage",
                "no successor for the next input "
                f"{_valuation(inputs, (example[v] for v in post_inputs))}, "
                "which ENV_TRANS allows here",
            )

    def check_liveness(self, reachable: np.ndarray) -> None:
        if not self.spec.sys_liveness:
            return  # an empty SYS_LIVENESS is one TRUE guarantee: every edge meets it
        n = self.n
        src = np.repeat(np.arange(n, dtype=np.int64), np.diff(self.offsets))
        internal_src = reachable[src]
        assumptions = self.edge_truth(self.spec.env_liveness)
        if not assumptions:
            assumptions = [np.ones(self.transitions, dtype=bool)]
        guarantees = self.edge_truth(self.spec.sys_liveness)
        roots = np.flatnonzero(reachable).tolist()
        for j, (c, meets) in enumerate(zip(self.spec.sys_liveness, guarantees, strict=True)):
            keep = internal_src & ~meets
            kept = np.flatnonzero(keep)
            targets = self.targets[kept]
            offsets = np.concatenate(([0], np.cumsum(np.bincount(src[kept], minlength=n))))
            comp = np.frombuffer(_tarjan(n, _ints(offsets), _ints(targets), roots), np.int64)
            inside = np.zeros(self.transitions, dtype=bool)
            inside[kept] = comp[src[kept]] == comp[targets]
            bad = np.ones(int(comp.max()) + 1 if n else 0, dtype=bool)
            for a in assumptions:
                has = np.zeros_like(bad)
                has[comp[src[inside & a]]] = True
                bad &= has
            part = f"SYS_LIVENESS {j}"
            for b in np.flatnonzero(bad).tolist():
                if self.full(part):
                    continue
                cycle = self.witness_cycle(src, comp == b, inside, assumptions)
                shown = " → ".join(map(str, cycle[:12])) + (" → …" if len(cycle) > 12 else "")
                self.report(
                    cycle[0],
                    part,
                    f"reachable cycle {shown} → {cycle[0]} meets every ENV_LIVENESS assumption"
                    f" but never SYS_LIVENESS {j} ({_cite(c)})",
                )

    def witness_cycle(
        self,
        src: np.ndarray,
        members: np.ndarray,
        inside: np.ndarray,
        assumptions: list[np.ndarray],
    ) -> list[int]:
        """A cycle among `members` (one component) through one edge of every assumption,
        using `inside` edges only (nodes, in order)."""
        edges = np.flatnonzero(inside & members[src])
        adj: dict[int, list[int]] = {}
        for e in edges.tolist():
            adj.setdefault(int(src[e]), []).append(int(self.targets[e]))
        picks = [int(edges[np.flatnonzero(a[edges])[0]]) for a in assumptions]
        start = int(src[picks[0]])
        path = [start]
        at = start
        for e in picks:
            path += _bfs_path(adj, at, int(src[e]))[1:]
            at = int(self.targets[e])
            path.append(at)
        path += _bfs_path(adj, at, start)[1:]
        return path[:-1]


@dataclass(frozen=True)
class _Graph:
    """An automaton's nodes as arrays: `bits[v, i]` variable v's value at node i; node i's
    successors targets[offsets[i]:offsets[i + 1]]; nodes whose state is malformed."""

    bits: np.ndarray
    ranks: np.ndarray
    offsets: np.ndarray
    targets: np.ndarray
    bad_states: tuple[int, ...] = ()


def _graph(nodes: Sequence[AutomatonNode], width: int) -> _Graph:
    """The arrays of `nodes`, taken as they are from a file's reader, from the blocks of
    a strategy just extracted, or else made node by node."""
    if isinstance(nodes, ColumnNodes):
        return _Graph(nodes.bits, nodes.ranks, nodes.offsets, nodes.targets)
    if isinstance(nodes, NodeBlocks) and width <= 62:
        return _graph_of_blocks(nodes, width)
    n = len(nodes)
    lengths = np.fromiter((len(nd.state) for nd in nodes), dtype=np.int64, count=n)
    bad = set(np.flatnonzero(lengths != width).tolist())
    states = np.zeros((n, width), dtype=np.int64)
    if not bad:
        flat = chain.from_iterable(nd.state for nd in nodes)
        states = np.fromiter(flat, dtype=np.int64, count=n * width).reshape(n, width)
        bad = set(np.flatnonzero(((states != 0) & (states != 1)).any(1)).tolist())
    degree = np.fromiter((len(nd.trans) for nd in nodes), dtype=np.int64, count=n)
    targets = np.fromiter(
        chain.from_iterable(nd.trans for nd in nodes), dtype=np.int64, count=int(degree.sum())
    )
    return _Graph(
        bits=np.ascontiguousarray(states.T.astype(np.uint8)),
        ranks=np.fromiter((nd.rank for nd in nodes), dtype=np.int64, count=n),
        offsets=np.concatenate(([0], np.cumsum(degree))),
        targets=targets,
        bad_states=tuple(sorted(bad)),
    )


def _graph_of_blocks(nodes: NodeBlocks, width: int) -> _Graph:
    """From the blocks of a strategy held as state codes (first variable most significant)."""
    n = len(nodes)  # type: ignore[arg-type]
    bits = np.empty((width, n), dtype=np.uint8)
    ranks = np.empty(n, dtype=np.int64)
    offsets = np.empty(n + 1, dtype=np.int64)
    offsets[0] = 0
    parts = []
    shifts = np.arange(width - 1, -1, -1, dtype=np.int64)[:, None]
    for first, codes, block_ranks, block_offsets, trans in nodes.blocks():
        end = first + len(block_ranks)
        bits[:, first:end] = (np.asarray(codes, dtype=np.int64)[None, :] >> shifts) & 1
        ranks[first:end] = block_ranks
        offsets[first + 1 : end + 1] = block_offsets[1:]
        parts.append(np.asarray(trans, dtype=np.int64 if n >= 2**31 else np.int32))
    targets = np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)
    return _Graph(bits, ranks, offsets - offsets[0], targets)


def _ints(values: np.ndarray) -> array:
    """A compact int64 sequence that plain Python code indexes fast (a list of Python ints
    would take 36 bytes an entry)."""
    return array("q", np.ascontiguousarray(values, dtype=np.int64).tobytes())


def _rows(
    bits: np.ndarray, variables: list[int], nodes: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray]:
    """The distinct rows of the 0/1 matrix bits[variables][:, nodes].T and each row's index
    among them, without making the matrix (it may be nodes × variables of millions)."""
    n = bits.shape[1] if nodes is None else len(nodes)

    def values(v: int) -> np.ndarray:
        return bits[v] if nodes is None else bits[v][nodes]

    if not variables:
        return np.zeros((1 if n else 0, 0), dtype=np.uint8), np.zeros(n, dtype=np.int64)
    # sorting rows as one integer each (built a column at a time) is far faster than rows
    # of bits; wider rows are sorted as bytes
    if len(variables) < 63:
        keys = np.zeros(n, dtype=np.int64)
        for j, v in enumerate(variables):
            keys |= values(v).astype(np.int64) << j
        _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    else:
        packed = np.packbits(np.stack([values(v) for v in variables], axis=1), axis=1)
        _, first, inverse = np.unique(packed, axis=0, return_index=True, return_inverse=True)
    chosen = first if nodes is None else nodes[first]
    return bits[np.ix_(np.asarray(variables), chosen)].T.copy(), inverse.reshape(-1)


def _count(mgr: cudd.BDD, u: cudd.Function, nvars: int) -> float:
    """Satisfying valuations of u over `nvars` variables (u's support among them).

    A float, exact below 2**53; above that it still exceeds any count of nodes or edges,
    so comparing it with one never hides a gap.
    """
    if u == mgr.false:
        return 0.0
    if u == mgr.true:
        return 2.0**nvars
    return float(mgr.count(u, nvars=nvars))


def _restricted_counts(
    mgr: cudd.BDD, f: cudd.Function, pre: Sequence[str], rows: np.ndarray, post: set[str]
) -> np.ndarray:
    """For each row (values of the `pre` variables), how many valuations of the `post`
    variables satisfy f with the pre variables fixed so (f's support lies in both).

    One pass over f's nodes, top level first, for a batch of rows at once: `mass[g, r]` is
    how many valuations of the post variables above g lead row r's path to g; a pre node
    sends its mass to the child that the row's value picks, a post node to both, and a post
    variable skipped on the way doubles it. Row r's count is then the mass at TRUE. (A
    restriction and a count per row, through the BDD library, cost 100-200 µs a row.)
    """
    levels, low, high = _nodes_of(mgr, f)
    column = {mgr.level_of_var(v): k for k, v in enumerate(pre)}
    below = np.zeros(len(mgr.vars) + 1, dtype=np.int64)  # post levels at or below each level
    for v in post:
        below[: mgr.level_of_var(v) + 1] += 1

    def doubling(at: int, to: int) -> float:  # post levels strictly between two levels
        return 2.0 ** (below[at + 1] - below[to])

    terminal = len(below) - 1
    level_of = [terminal, terminal] + levels[2:]
    # per node: the pre variable's column (-1: a post node) and each child's doubling
    steps = [
        (g, column.get(levels[g], -1), low[g], high[g], doubling(levels[g], level_of[low[g]]),
         doubling(levels[g], level_of[high[g]]))
        for g in range(2, len(levels))
    ]  # fmt: skip
    out = np.empty(len(rows), dtype=float)
    size = max(1, _COUNT_CELLS // len(levels))
    for first in range(0, len(rows), size):
        chosen = rows[first : first + size].T.astype(float)  # pre variable × row, 0.0/1.0
        mass = np.zeros((len(levels), chosen.shape[1]))
        if len(levels) > 2:
            mass[2] = 2.0 ** (below[0] - below[level_of[2]])
        elif f == mgr.true:
            mass[1] = 2.0 ** below[0]
        part = np.empty(chosen.shape[1])
        for g, col, lo, hi, to_lo, to_hi in steps:
            m = mass[g]
            if col >= 0:  # the row's value picks the child
                np.multiply(m, chosen[col], out=part)
                m -= part
            else:  # both children, each valuation of the post variable
                part[:] = m
            if to_hi != 1.0:
                part *= to_hi
            if to_lo != 1.0:
                m *= to_lo
            mass[hi] += part
            mass[lo] += m
        out[first : first + chosen.shape[1]] = mass[1]
    return out


def _nodes_of(mgr: cudd.BDD, f: cudd.Function) -> tuple[list[int], list[int], list[int]]:
    """f's BDD as lists (level, low child, high child), 0 FALSE and 1 TRUE, then f's nodes
    ordered by level (so every child comes after its parent), f itself at 2 unless constant.
    Children are the cofactors (`let`), so complemented edges need no care."""
    if f in (mgr.false, mgr.true):
        return [0, 0], [0, 1], [0, 1]
    children: dict[cudd.Function, tuple[cudd.Function, cudd.Function]] = {}
    todo = [f]
    while todo:
        g = todo.pop()
        if g in children or g in (mgr.false, mgr.true):
            continue
        children[g] = (mgr.let({g.var: False}, g), mgr.let({g.var: True}, g))
        todo += children[g]
    found = sorted(children, key=lambda g: g.level)  # f, at the top, comes first
    index = {mgr.false: 0, mgr.true: 1} | {g: k + 2 for k, g in enumerate(found)}
    levels, low, high = [0, 0], [0, 1], [0, 1]
    for g in found:
        levels.append(g.level)
        low.append(index[children[g][0]])
        high.append(index[children[g][1]])
    return levels, low, high


def _bfs_path(adj: dict[int, list[int]], a: int, b: int) -> list[int]:
    """Shortest path a → b along `adj` (b is reachable from a: same SCC)."""
    if a == b:
        return [a]
    parent = {a: a}
    todo = deque([a])
    while todo:
        u = todo.popleft()
        for v in adj.get(u, ()):
            if v not in parent:
                parent[v] = u
                if v == b:
                    path = [b]
                    while path[-1] != a:
                        path.append(parent[path[-1]])
                    return path[::-1]
                todo.append(v)
    raise AssertionError("unreachable: both ends lie in one strongly connected component")


def _tarjan(n: int, offsets: Sequence[int], targets: Sequence[int], roots: Iterable[int]) -> array:
    """Component id of every node reached from `roots` (-1 elsewhere); iterative Tarjan.

    A visited node is on Tarjan's stack exactly while it has no component yet, so
    `comp[w] < 0` stands in for the usual on-stack flag. The per-node tables are int64
    arrays (8 bytes a node, where lists of ints would take up to 36).
    """
    index = array("q", [-1]) * n
    low = array("q", [0]) * n
    comp = array("q", [-1]) * n
    stack: list[int] = []
    counter = 0
    components = 0
    for root in roots:
        if index[root] >= 0:
            continue
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        work_v = [root]
        work_i = [offsets[root]]
        while work_v:
            v = work_v[-1]
            i = work_i[-1]
            end = offsets[v + 1]
            lv = low[v]
            while i < end:
                w = targets[i]
                i += 1
                iw = index[w]
                if iw < 0:  # descend into w; v resumes at edge i
                    low[v] = lv
                    work_i[-1] = i
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    work_v.append(w)
                    work_i.append(offsets[w])
                    break
                if iw < lv and comp[w] < 0:
                    lv = iw
            else:  # v is done
                low[v] = lv
                work_v.pop()
                work_i.pop()
                if lv == index[v]:
                    while True:
                        w = stack.pop()
                        comp[w] = components
                        if w == v:
                            break
                    components += 1
                if work_v:
                    u = work_v[-1]
                    if lv < low[u]:
                        low[u] = lv
    return comp


__all__ = ["MAX_PER_PART", "Problem", "VerificationReport", "verify"]
