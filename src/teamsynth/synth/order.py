"""A static variable order read off the formulas, so that CUDD starts near a good order.

Dynamic reordering finds good orders but pays for it on every growth of the BDDs (on the
moving-obstacle specs, 40% of the solve). The orders it settles on share a shape this module
builds directly: the bits of integers that are compared with each other interleaved, most
significant first, each variable next to its primed copy, and unrelated groups apart.

Units are integers (SLUGS's bits `x@0.MIN.MAX`, `x@1`, ... share the name before `@`) and
Boolean variables. Two units are *entangled* where a sub-formula mixes them in both of its
operands (a comparison's carry chain does; `a = a' & b = b'` does not). Strongly entangled
units form blocks; units in no block go on top, then the blocks, each with the bits of its
equally wide integers interleaved.

Where CUDD's sifting settles on another shape (a teammate seen through belief: the state
the liveness conditions read on top, the next state below it, the agent's memory of where
it stood at the bottom), `split_order` builds that one, and the smaller of the two is kept.
"""

from __future__ import annotations

import warnings
from collections import Counter
from collections.abc import Iterable, Iterator

from teamsynth.slugs.formula import Formula
from teamsynth.slugs.slugsin import FORMULA_SECTIONS, Spec, clause_names
from teamsynth.synth import cudd
from teamsynth.synth.symbolic import SymbolicSpec

#: sub-formulas over more units than this say nothing about which units belong together
MAX_UNITS = 4
#: units are interleaved when their entanglement is at least 1/STRONG of the strongest
#: either has (a stray comparison of x with y does not make x and y one block)
STRONG = 4


def unit_of(name: str) -> str:
    """The integer or Boolean a (possibly primed) variable is a bit of."""
    return name.rstrip("'").split("@", 1)[0]


def _bit_index(name: str) -> int:
    _, _, rest = name.partition("@")
    return int(rest.split(".", 1)[0]) if rest else 0


def entanglement(formulas: Iterable[Formula]) -> Counter[frozenset[str]]:
    """How often each pair of units is mixed in both operands of one sub-formula: at each
    binary node over at most MAX_UNITS units, every unit both operands read is paired with
    every other unit of the node (a sub-formula shared through a memory buffer counts once).

    Unit sets are bitmasks, and the walk only counts which pairs of operand sets meet; the
    pairs are read off those at the end. On a belief Digit's spec (57k nodes) that takes
    0.06 s, against 0.20 s by `formula.fold` with frozensets (measured 2026-12-24; every
    corpus spec gets the same weights). A negation mixes nothing: it only passes its
    operand's units up.
    """
    units: list[str] = []
    bit_of: dict[str, int] = {}  # unit -> its bit
    mask_of: dict[str, int] = {}  # variable (primed or not) -> its unit's bit
    meets: Counter[tuple[int, int]] = Counter()
    for f in formulas:
        memo: dict[int, int] = {}  # id(node) -> units read below it
        stack = [f]
        while stack:
            g = stack[-1]
            if id(g) in memo:
                stack.pop()
                continue
            args = g.args
            if not args:  # a constant or a variable
                stack.pop()
                memo[id(g)] = 0 if g.name is None else _mask(g.name, mask_of, bit_of, units)
                continue
            left = memo.get(id(args[0]))
            if g.op == "!":  # the units of its operand, mixed with nothing
                if left is None:
                    stack.append(args[0])
                    continue
                stack.pop()
                memo[id(g)] = left
                continue
            right = memo.get(id(args[1]))
            if left is None or right is None:  # its operands first
                if left is None:
                    stack.append(args[0])
                if right is None:
                    stack.append(args[1])
                continue
            stack.pop()
            memo[id(g)] = left | right
            if left & right:
                meets[(left, right)] += 1
    weight: Counter[frozenset[str]] = Counter()
    for (a, b), n in meets.items():
        both = a | b
        if both.bit_count() > MAX_UNITS:
            continue
        read = [i for i in range(both.bit_length()) if both >> i & 1]
        for p in (i for i in read if (a & b) >> i & 1):
            for q in read:
                if q != p:
                    weight[frozenset((units[p], units[q]))] += n
    return weight


def _mask(name: str, mask_of: dict[str, int], bit_of: dict[str, int], units: list[str]) -> int:
    m = mask_of.get(name)
    if m is None:
        unit = unit_of(name)
        if unit not in bit_of:
            bit_of[unit] = len(units)
            units.append(unit)
        m = mask_of[name] = 1 << bit_of[unit]
    return m


def static_order(spec: Spec) -> list[str]:
    """Every variable and its primed copy, top level first."""
    declared = list(spec.inputs + spec.outputs)
    units: list[str] = list(dict.fromkeys(unit_of(v) for v in declared))
    bits = {u: sorted((v for v in declared if unit_of(v) == u), key=_bit_index) for u in units}
    blocks = entangled_blocks(units, entanglement(spec_formulas(spec)))
    # units entangled with nothing (flags, counters) mostly gate conditions on the blocks:
    # tested first, they spare the blocks' BDDs from carrying those conditions along
    loose = [b for b in blocks if len(b) == 1]
    tied = [b for b in blocks if len(b) > 1]
    order: list[str] = []
    for block in loose + tied:
        # only integers of one width are compared bit for bit; a narrower one (a step added
        # to a position) goes below them, in a run of its own
        widths = dict.fromkeys(len(bits[u]) for u in block)
        for width in widths:
            order += _interleaved([bits[u] for u in block if len(bits[u]) == width])
    return order


def split_order(spec: Spec, static: list[str]) -> list[str]:
    """`static` (the spec's `static_order`) cut in four: the unprimed bits of the units the
    liveness conditions read, the equally wide ones interleaved; the same bits primed, in the
    same sequence; the other units' primed bits; their unprimed bits. It is the shape CUDD's
    reordering ends in on a belief Digit's spec, where the liveness conditions read positions
    (compared with each other where two agents can collide) and the transitions also the
    agent's heading and where it stood a step ago: the sets the fixpoints compute stay small
    with those last. Measured 2026-12-24 on the door's Digit with collisions on (fixpoints,
    attractor route, without reordering): 1.2 s, against 1.8 s with the primed bits in
    `static`'s sequence (there the teammate's position interleaved with where the agent
    stood) and 2.7 s with reordering from CUDD's build order."""
    read = {
        unit_of(name)
        for clause in spec.env_liveness + spec.sys_liveness
        for name in clause_names(clause.text)
    }
    pre = [v for v in static if not v.endswith("'")]
    top = _by_width([v for v in pre if unit_of(v) in read])
    bottom = [v for v in pre if unit_of(v) not in read]
    return top + [v + "'" for v in top] + [v + "'" for v in bottom] + bottom


def _by_width(bits: list[str]) -> list[str]:
    """`bits` with the bits of equally wide units interleaved, most significant first (as
    `static_order` lists them), the widths in the order they first occur."""
    units: dict[str, list[str]] = {}
    for v in bits:
        units.setdefault(unit_of(v), []).append(v)
    out: list[str] = []
    for width in dict.fromkeys(len(b) for b in units.values()):
        run = [b for b in units.values() if len(b) == width]
        out += [b[i] for i in range(width) for b in run]
    return out


def formula_orders(spec: Spec) -> list[list[str]]:
    """The orders read off the formulas, `static_order`'s first."""
    static = static_order(spec)
    return [static, split_order(spec, static)]


def spec_formulas(spec: Spec) -> Iterator[Formula]:
    return (c.formula for s in FORMULA_SECTIONS for c in spec.section(s))


def entangled_blocks(units: list[str], weight: Counter[frozenset[str]]) -> list[list[str]]:
    """Units joined by strong entanglement (transitively), each block in declaration order,
    blocks in the order of their first unit."""
    strongest: Counter[str] = Counter()
    for pair, w in weight.items():
        for u in pair:
            strongest[u] = max(strongest[u], w)
    block_of = {u: i for i, u in enumerate(units)}
    for pair, w in weight.items():
        p, q = sorted(pair, key=units.index)
        if STRONG * w >= max(strongest[p], strongest[q]):
            old, new = block_of[q], block_of[p]
            for u, b in block_of.items():
                if b == old:
                    block_of[u] = new
    blocks: dict[int, list[str]] = {}
    for u in units:
        blocks.setdefault(block_of[u], []).append(u)
    return sorted(blocks.values(), key=lambda b: units.index(b[0]))


def _interleaved(groups: list[list[str]]) -> list[str]:
    """The most significant bit of every unit in the run, then the next, ...; each bit above
    its primed copy (a comparison is decided by its highest differing bit: tested first, it
    leaves the BDD nothing to carry)."""
    out: list[str] = []
    for i in reversed(range(max((len(g) for g in groups), default=0))):
        for g in groups:
            if i < len(g):
                out += [g[i], g[i] + "'"]
    return out


#: the static order is kept (and dynamic reordering switched off) when the transition
#: relations under it take at most KEEP times the nodes they take in the order CUDD built
#: them in. Measured 2026-12-24 (solve CPU s, CUDD's order with reordering -> the static
#: order): the moving-obstacle specs, ratio 0.5-1.9, run 1.1-6x faster under it (24x24_8
#: 5.9 -> 1.1 s at 1.64, 32x32_11 6.2 -> 1.9 s at 1.65, 16x16_3 0.41 -> 0.07 s at 1.88);
#: a belief Digit's spec (ratio 2.3) runs about as fast either way (0.6-0.9 s); where the
#: static order does not fit, the ratio is 4.6 or more (EvasionOnGrid 4.6, Belief_Evasion 7:
#: 144 s under it against 25 s, Cinderella 26). The ratio moves with CUDD's build-time
#: reordering (32x32_11 was 0.98 before the build changed in e8d4826, now 1.65), which is
#: why KEEP is no longer 1.5
KEEP = 2.0


def adopt_if_smaller(sym: SymbolicSpec, *orders: list[str]) -> bool:
    """Switch `sym` to the one of `orders` under which its transition relations are
    smallest, without dynamic reordering, if they are at most KEEP times larger there than
    now; else leave the built order and reordering as they were. Of equal sizes the first
    order wins, and one no larger than now is taken without sizing those after it (the
    moving-obstacle specs' static order: sizing the split one as well cost 0.08 s of a 2 s
    solve). Returns whether an order was adopted. The relations are sized under each order
    on a scratch manager: shuffling `sym`'s own to find out, and back, cost Belief_Evasion
    0.8 s (a copy 0.2 s) and left CUDD's reordering on a different, slower course."""
    relations = [sym.env_trans, sym.sys_trans]
    now = cudd.shared_size(relations)
    best: tuple[int, list[str]] | None = None
    for order in orders:
        allowed = int(KEEP * now) if best is None else best[0] - 1
        size = _size_under(sym, relations, order, allowed)
        if size is not None and size <= allowed:
            best = (size, order)
            if size <= now:  # no larger than CUDD's own: taken without sizing the others
                break
    if best is None:
        return False
    cudd.set_reordering(sym.mgr, False)
    cudd.set_order(sym.mgr, best[1])
    return True


#: bytes the scratch manager may take per node `adopt_if_smaller` allows, over what it takes
#: empty: measured, a copy takes 250 bytes or less per node of its result (its intermediate
#: nodes peak at 5-20x; Belief_Evasion's static order: 107,036 nodes, 26.5 MiB), so an order
#: that fits is never refused, and one that does not is given up at a few tens of MiB
SCRATCH_BYTES_PER_NODE = 1024


def _size_under(
    sym: SymbolicSpec, relations: list[cudd.Function], order: list[str], allowed: int
) -> int | None:
    """The relations' nodes under `order`, or None where they would be far more than
    `allowed`: the copy is refused once the scratch manager's memory passes a cap made for
    that many (an order that does not fit can take 26,000x the nodes: on 32x32_11 the split
    order's copy, unbounded, held 7 GiB)."""
    scratch = cudd.new_manager(reorder=False)
    for v in sym.pre:
        scratch.declare(v, v + "'")
    cudd.set_order(scratch, order)
    with warnings.catch_warnings():  # dd warns that 'mem' is in bytes since 0.5.7: we know
        warnings.simplefilter("ignore", UserWarning)
        empty = scratch.statistics()["mem"]
    scratch.configure(max_memory=empty + allowed * SCRATCH_BYTES_PER_NODE)
    try:
        return cudd.shared_size([sym.mgr.copy(r, scratch) for r in relations])
    except (ValueError, RuntimeError):  # CUDD's NULL at the cap, as dd raises it
        return None


def current_order(mgr: cudd.BDD) -> tuple[str, ...]:
    """Every variable of `mgr`, top first: the order its reorderings have settled on."""
    return tuple(sorted(mgr.vars, key=mgr.level_of_var))


def following(hint: tuple[str, ...], spec: Spec) -> list[str]:
    """An order for `spec`'s variables (primed copies included) that keeps those `hint`
    names in its order on top, then the others in declaration order, each before its primed
    copy: a spec that names a variable differently (another range) still gets all of them."""
    names = [w for v in spec.inputs + spec.outputs for w in (v, v + "'")]
    known = set(names)
    kept = [v for v in hint if v in known]
    placed = set(kept)
    return kept + [v for v in names if v not in placed]


def merged(learned: tuple[str, ...], before: tuple[str, ...]) -> tuple[str, ...]:
    """`learned`, with each variable only `before` names put back right below the one it
    followed there: a solve whose spec lacked some variables (a reach objective has no scout
    bit) keeps their place for the next spec that has them."""
    order = list(learned)
    present = set(order)
    for i, v in enumerate(before):
        if v not in present:
            above = before[i - 1] if i else None
            order.insert(order.index(above) + 1 if above in present else 0, v)
            present.add(v)
    return tuple(order)
