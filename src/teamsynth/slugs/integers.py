"""Integers of structured slugs as bit vectors, and their arithmetic as slugsin formulas.

The encoding is SLUGS's: `x:MIN...MAX` becomes ⌈log2(MAX−MIN+1)⌉ bits holding x−MIN, least
significant first, named `x@0.MIN.MAX`, `x@1`, …; a range of size 1 has no bits at all (x is
the constant MIN). When the range is not a power of two, the unused codes are excluded by a
"Variable limits" constraint (see `limit_formula`).

Arithmetic is built in one slugsin memory buffer per comparison (`$ N e0 … e(N-1)`, whose
value is its last entry; `? i` recalls entry i), as SLUGS's compiler does: a sum is a
ripple-carry adder whose sum and carry bits are buffer entries. Bits are slugsin formula
texts; `"0"` and `"1"` are constants and fold away.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

Bits = list[str]


@dataclass(frozen=True)
class Variable:
    """A declared variable. Booleans have `bits == (name,)` and no range."""

    name: str
    kind: str  # "input" or "output": who sets it (the extra *_INPUT sections count as input)
    bits: tuple[str, ...]
    low: int | None = None
    high: int | None = None

    @property
    def is_integer(self) -> bool:
        return self.low is not None

    def describe(self) -> str:
        return f"{self.low}...{self.high}" if self.is_integer else "boolean"


def bit_count(low: int, high: int) -> int:
    """Bits SLUGS uses for low...high: the least n with 2**n > high - low."""
    return (high - low).bit_length()


def integer_variable(name: str, kind: str, low: int, high: int) -> Variable:
    bits = tuple(
        f"{name}@{i}.{low}.{high}" if i == 0 else f"{name}@{i}" for i in range(bit_count(low, high))
    )
    return Variable(name, kind, bits, low, high)


def limit_formula(var: Variable, primed: bool) -> str | None:
    """SLUGS's range constraint `code < MAX-MIN+1` (None when every code is a value).

    Read from the most significant bit down: where the bound has a 1 the code may have a 0
    there and be smaller (`| ! b rest`), where it has a 0 the code must have a 0 (`& ! b rest`).
    """
    size = var.high - var.low + 1  # type: ignore[operator]
    if size == 1 << len(var.bits):
        return None
    tick = "'" if primed else ""
    parts = [f"{'|' if size >> i & 1 else '&'} ! {bit}{tick}" for i, bit in enumerate(var.bits)]
    return " ".join(reversed(parts)) + " 0"


def limit_comment(var: Variable, primed: bool) -> str:
    tick = "'" if primed else ""
    return f"## Variable limits: {var.low}<={var.name}{tick}<={var.high}"


def constant_bits(value: int) -> Bits:
    """Bits of a non-negative constant, least significant first (0 has none)."""
    return [str(value >> i & 1) for i in range(value.bit_length())]


def _atomic(f: str) -> bool:
    """A single token, a recall `? i`, or the negation of one of those."""
    core = f[2:] if f.startswith("! ") else f
    return " " not in core or (core.startswith("? ") and core.count(" ") == 1)


class Buffer:
    """The entries of one memory buffer; `keep` stores a formula and returns its recall."""

    def __init__(self) -> None:
        self.entries: list[str] = []

    def keep(self, f: str) -> str:
        if _atomic(f):
            return f
        self.entries.append(f)
        return f"? {len(self.entries) - 1}"

    def close(self, result: str) -> str:
        """The whole buffer as one slugsin formula whose value is `result`."""
        if not self.entries:
            return result
        return f"$ {len(self.entries) + 1} {' '.join(self.entries)} {result}"


def neg(a: str) -> str:
    if a in ("0", "1"):
        return "1" if a == "0" else "0"
    return a[2:] if a.startswith("! ") else f"! {a}"


def conj(a: str, b: str) -> str:
    if "0" in (a, b):
        return "0"
    if a == "1":
        return b
    return a if b == "1" else f"& {a} {b}"


def disj(a: str, b: str) -> str:
    if "1" in (a, b):
        return "1"
    if a == "0":
        return b
    return a if b == "0" else f"| {a} {b}"


def xor(a: str, b: str) -> str:
    if a in ("0", "1"):
        return b if a == "0" else neg(b)
    if b in ("0", "1"):
        return a if b == "0" else neg(a)
    return f"^ {a} {b}"


def add(buf: Buffer, a: Bits, b: Bits) -> Bits:
    """a + b exactly (one bit longer than the longer operand unless the carry is 0)."""
    out: Bits = []
    carry = "0"
    for i in range(max(len(a), len(b))):
        x = a[i] if i < len(a) else "0"
        y = b[i] if i < len(b) else "0"
        half = buf.keep(xor(x, y))
        out.append(buf.keep(xor(half, carry)))
        carry = buf.keep(disj(conj(x, y), conj(carry, half)))
    if carry != "0":
        out.append(carry)
    return out


def total(buf: Buffer, terms: list[Bits]) -> Bits:
    result: Bits = []
    for t in terms:
        result = add(buf, result, t) if result else list(t)
    return result


def _pad(a: Bits, b: Bits) -> tuple[Bits, Bits]:
    n = max(len(a), len(b))
    return a + ["0"] * (n - len(a)), b + ["0"] * (n - len(b))


def equal(a: Bits, b: Bits) -> str:
    a, b = _pad(a, b)
    result = "1"
    for x, y in zip(a, b, strict=True):
        result = conj(neg(xor(x, y)), result)
    return result


def less(a: Bits, b: Bits, or_equal: bool) -> str:
    """a < b (or a <= b), decided from the most significant differing bit down."""
    a, b = _pad(a, b)
    result = "1" if or_equal else "0"
    for x, y in zip(a, b, strict=True):
        result = disj(conj(neg(x), y), conj(disj(neg(x), y), result))
    return result


def compare(op: str, left: list[Bits], right: list[Bits], offset: int) -> str:
    """`sum(left) + offset  op  sum(right)` over the true (non-negative) integers.

    `op` is one of = != < <= > >=; `offset` may be negative (it moves to the right side).
    """
    # kept, as infix keeps its parse trees: a compiled spec repeats its comparisons (a belief
    # Digit's 5,791 are 382 distinct: `cell_quad' = 77` ends hundreds of lines)
    return _compare(op, _frozen(left), _frozen(right), offset)


def _frozen(terms: list[Bits]) -> tuple[tuple[str, ...], ...]:
    return tuple(map(tuple, terms))


@lru_cache(maxsize=1 << 14)
def _compare(
    op: str,
    left_terms: tuple[tuple[str, ...], ...],
    right_terms: tuple[tuple[str, ...], ...],
    offset: int,
) -> str:
    left, right = [list(t) for t in left_terms], [list(t) for t in right_terms]
    buf = Buffer()
    if offset > 0:
        left = [*left, constant_bits(offset)]
    elif offset < 0:
        right = [*right, constant_bits(-offset)]
    a, b = total(buf, left), total(buf, right)
    if op in (">", ">="):
        a, b, op = b, a, "<" if op == ">" else "<="
    if op in ("=", "!="):
        result = equal(a, b)
        result = neg(result) if op == "!=" else result
    else:
        result = less(a, b, or_equal=op == "<=")
    return buf.close(result)


#: a set of codes of an integer's bits: sorted, disjoint, non-adjacent half-open intervals
Codes = tuple[tuple[int, int], ...]


def codes_where(op: str, bound: int, size: int) -> Codes:
    """The codes c in [0, size) with `c op bound` (one of = != < <= > >=)."""
    if op == "!=":
        return complement(codes_where("=", bound, size), size)
    lo, hi = {"=": (bound, bound + 1), "<": (0, bound), "<=": (0, bound + 1),
              ">": (bound + 1, size), ">=": (bound, size)}[op]  # fmt: skip
    lo, hi = max(lo, 0), min(hi, size)
    return ((lo, hi),) if lo < hi else ()


def complement(a: Codes, size: int) -> Codes:
    out, at = [], 0
    for lo, hi in a:
        if at < lo:
            out.append((at, lo))
        at = hi
    if at < size:
        out.append((at, size))
    return tuple(out)


def union(*sets: Codes) -> Codes:
    """All of `sets` together, sorted once (a disjunction of thousands of values stays linear)."""
    out: list[tuple[int, int]] = []
    for lo, hi in sorted(interval for codes in sets for interval in codes):
        if out and lo <= out[-1][1]:
            out[-1] = (out[-1][0], max(hi, out[-1][1]))
        else:
            out.append((lo, hi))
    return tuple(out)


def intersection(a: Codes, b: Codes, size: int) -> Codes:
    return complement(union(complement(a, size), complement(b, size)), size)


def member(bits: Bits, codes: Codes) -> str:
    """The formula of `codes` over `bits` (least significant first): a decision on the most
    significant bit, then on the next, where the set splits, as a BDD would be read. A chain
    of comparisons of one integer (`x' = 14 | x' = 15 | 22 <= x' & x' <= 24 | …`) is
    several times smaller this way than comparison by comparison, and so is everything
    that reads it later (parsing, the variable order, building the BDDs)."""

    def within(part: Codes, lo: int, width: int) -> str:
        """`part` (the codes met in [lo, lo + 2**width), clipped) over the low `width` bits."""
        if not part:
            return "0"
        if part == ((lo, lo + (1 << width)),):
            return "1"
        mid = lo + (1 << (width - 1))
        one = within(tuple((max(a, mid), b) for a, b in part if b > mid), mid, width - 1)
        zero = within(tuple((a, min(b, mid)) for a, b in part if a < mid), lo, width - 1)
        if one == zero:
            return one
        bit = bits[width - 1]
        return disj(conj(bit, one), conj(neg(bit), zero))

    size = 1 << len(bits)
    return within(tuple((a, min(b, size)) for a, b in codes if a < size), 0, len(bits))
