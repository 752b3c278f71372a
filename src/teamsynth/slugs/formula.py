"""Boolean formulas of slugsin, as a DAG (memory buffers `$`/`?` share sub-formulas).

Nodes compare by identity on purpose: a recalled buffer entry is the *same* node, so
walkers that memoise by `id()` visit shared structure once instead of exponentially often.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TypeVar

T = TypeVar("T")

#: operator tokens of slugsin and their arity
BINARY = ("&", "|", "^")
UNARY = ("!",)


@dataclass(frozen=True, eq=False, slots=True)
class Formula:
    """`op` is one of '1', '0', 'var', '!', '&', '|', '^'. A 'var' has `name` (primed: `x'`)."""

    op: str
    args: tuple[Formula, ...] = ()
    name: str | None = None

    @property
    def primed(self) -> bool:
        return self.op == "var" and self.name is not None and self.name.endswith("'")

    @property
    def base_name(self) -> str:
        assert self.name is not None
        return self.name[:-1] if self.primed else self.name


TRUE = Formula("1")
FALSE = Formula("0")


def var(name: str) -> Formula:
    return Formula("var", name=name)


def fold(f: Formula, leaf: Callable[[Formula], T], node: Callable[[str, list[T]], T]) -> T:
    """Bottom-up evaluation, each shared node computed once, without recursion limits."""
    memo: dict[int, T] = {}
    stack: list[tuple[Formula, bool]] = [(f, False)]
    while stack:
        g, expanded = stack.pop()
        if id(g) in memo:
            continue
        if g.op in ("1", "0", "var"):
            memo[id(g)] = leaf(g)
        elif expanded:
            memo[id(g)] = node(g.op, [memo[id(a)] for a in g.args])
        else:
            stack.append((g, True))
            stack.extend((a, False) for a in g.args if id(a) not in memo)
    return memo[id(f)]


def variables(f: Formula) -> Iterator[str]:
    """Names (with prime) of the variables occurring in `f`, each once."""
    seen: set[str] = set()
    out: list[str] = []

    def leaf(g: Formula) -> None:
        if g.op == "var" and g.name not in seen:
            seen.add(g.name)  # type: ignore[arg-type]
            out.append(g.name)  # type: ignore[arg-type]

    fold(f, leaf, lambda op, args: None)
    return iter(out)


def evaluate(f: Formula, valuation: dict[str, bool]) -> bool:
    """Truth value of `f` under `valuation` (names with prime for next-state values)."""

    def leaf(g: Formula) -> bool:
        if g.op == "var":
            return valuation[g.name]  # type: ignore[index]
        return g.op == "1"

    def node(op: str, args: list[bool]) -> bool:
        if op == "!":
            return not args[0]
        if op == "&":
            return args[0] and args[1]
        if op == "|":
            return args[0] or args[1]
        return args[0] != args[1]

    return fold(f, leaf, node)
