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
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Iterator

from teamsynth.slugs.formula import Formula, fold
from teamsynth.slugs.slugsin import FORMULA_SECTIONS, Spec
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
    """How often each pair of units is mixed in both operands of one sub-formula."""
    weight: Counter[frozenset[str]] = Counter()

    def leaf(g: Formula) -> frozenset[str]:
        return frozenset((unit_of(g.name),)) if g.op == "var" and g.name else frozenset()

    def node(op: str, args: list[frozenset[str]]) -> frozenset[str]:
        both = frozenset.union(*args)
        if len(args) == 2 and len(both) <= MAX_UNITS:
            shared = args[0] & args[1]
            for p in shared:
                for q in both - {p}:
                    weight[frozenset((p, q))] += 1
        return both

    for f in formulas:
        fold(f, leaf, node)
    return weight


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


def adopt_if_smaller(sym: SymbolicSpec, order: list[str]) -> bool:
    """Switch `sym` to `order` without dynamic reordering if its transition relations are
    at most KEEP times larger under it; else leave the built order and reordering as they were.
    Returns whether `order` was adopted. The relations are sized under `order` on a scratch
    manager: shuffling `sym`'s own to find out, and back, cost Belief_Evasion 0.8 s (a copy
    0.2 s) and left CUDD's reordering on a different, slower course."""
    relations = [sym.env_trans, sym.sys_trans]
    scratch = cudd.new_manager(reorder=False)
    for v in sym.pre:
        scratch.declare(v, v + "'")
    cudd.set_order(scratch, order)
    size = cudd.shared_size([sym.mgr.copy(r, scratch) for r in relations])
    if size > KEEP * cudd.shared_size(relations):
        return False
    cudd.set_reordering(sym.mgr, False)
    cudd.set_order(sym.mgr, order)
    return True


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
