"""A disjunction of comparisons of one integer with numbers (or of ranges of them) is
translated as one set of values (`integers.member`), everything else comparison by
comparison: both checked here code by code against the comparisons' meaning, computed in the
test from the values themselves, over ranges that fill their bits and ranges that do not
(whose unused codes compare by their raw value, as SLUGS's do)."""

from __future__ import annotations

import textwrap

import pytest
from dd import cudd
from hypothesis import given, settings
from hypothesis import strategies as st

from teamsynth.errors import SpecSyntaxError
from teamsynth.slugs import integers
from teamsynth.slugs.slugsin import parse_slugsin
from teamsynth.slugs.structured import compile_structured
from teamsynth.synth.symbolic import formula_to_bdd

#: (low, high) of x; the bits of each: 3 (5...12 leaves codes 8..7 unused), 3, 4, 1
RANGES = [(5, 12), (0, 7), (14, 26), (3, 4)]
OPS = {
    "=": lambda a, b: a == b,
    "!=": lambda a, b: a != b,
    "<": lambda a, b: a < b,
    "<=": lambda a, b: a <= b,
    ">": lambda a, b: a > b,
    ">=": lambda a, b: a >= b,
}


def _line_bdd(low: int, high: int, line: str) -> tuple[cudd.BDD, cudd.Function, list[str]]:
    text = compile_structured(f"[INPUT]\nx:{low}...{high}\n[ENV_TRANS]\n{line}\n")
    spec = parse_slugsin(text)
    mgr = cudd.BDD()
    for v in spec.inputs:
        mgr.declare(v, v + "'")
    return mgr, formula_to_bdd(mgr, spec.env_trans[0].formula), list(spec.inputs)


def _codes_where(low: int, high: int, line: str, primed: bool) -> set[int]:
    """The codes of x (x' where `primed`) at which the compiled line holds."""
    mgr, u, bits = _line_bdd(low, high, line)
    tick = "'" if primed else ""
    held = set()
    for c in range(1 << len(bits)):
        cube = mgr.cube({b + tick: bool(c >> i & 1) for i, b in enumerate(bits)})
        if (u & cube) != mgr.false:
            held.add(c)
    return held


# a formula as (text, meaning): its meaning takes x's value (code + low) to a truth value
_comparison = st.builds(
    lambda op, n, flipped: (
        f"{n} {_flip(op)} x" if flipped else f"x {op} {n}",
        lambda v, op=op, n=n: OPS[op](v, n),
    ),
    st.sampled_from(sorted(OPS)),
    st.integers(0, 32),
    st.booleans(),
)


def _flip(op: str) -> str:
    return {"<": ">", "<=": ">=", ">": "<", ">=": "<="}.get(op, op)


def _combined(children):
    def both(op, a, b):
        text = f"({a[0]} {op} {b[0]})"
        if op == "|":
            return text, lambda v: a[1](v) or b[1](v)
        return text, lambda v: a[1](v) and b[1](v)

    return st.one_of(
        st.builds(both, st.sampled_from("|&"), children, children),
        st.builds(lambda a: (f"!{a[0]}", lambda v: not a[1](v)), children),
    )


_formulas = st.recursive(_comparison, _combined, max_leaves=8)


@settings(max_examples=150, deadline=None)
@given(formula=_formulas, bounds=st.sampled_from(RANGES), primed=st.booleans())
def test_a_set_of_values_holds_at_exactly_the_codes_its_comparisons_hold_at(
    formula, bounds, primed
):
    text, meaning = formula
    low, high = bounds
    line = f"next({text})" if primed else text
    width = integers.bit_count(low, high)
    expected = {c for c in range(1 << width) if meaning(c + low)}
    assert _codes_where(low, high, line, primed) == expected


def test_member_reads_the_bits_most_significant_first_and_merges_equal_halves():
    bits = ["b0", "b1", "b2"]
    # codes 4..7: the top bit alone; 0..7: TRUE; none: FALSE
    assert integers.member(bits, ((4, 8),)) == "b2"
    assert integers.member(bits, ((0, 8),)) == "1"
    assert integers.member(bits, ()) == "0"
    # codes 1 and 5: the top bit free, then b1 = 0 and b0 = 1
    assert integers.member(bits, ((1, 2), (5, 6))) == "& ! b1 b0"
    # codes past the bits are dropped
    assert integers.member(bits, ((6, 20),)) == "& b2 b1"


def test_set_operations_keep_intervals_sorted_disjoint_and_merged():
    assert integers.union(((0, 2),), ((2, 4), (6, 7))) == ((0, 4), (6, 7))
    assert integers.complement(((0, 2), (5, 6)), 8) == ((2, 5), (6, 8))
    assert integers.intersection(((0, 5),), ((3, 8),), 8) == ((3, 5),)
    assert integers.codes_where("!=", 3, 8) == ((0, 3), (4, 8))
    assert integers.codes_where(">", 9, 8) == ()


def test_a_neighbour_list_compiles_smaller_than_comparison_by_comparison():
    # the motion model's lines: `x = 14 -> (x' = 14 | x' = 15 | x' = 27 | x' = 77)`
    # (`& TRUE` is not a comparison: it keeps each one apart)
    line = "x' = 14 | x' = 15 | x' = 27 | x' = 77"
    parts = " | ".join(f"(x' = {n} & TRUE)" for n in (14, 15, 27, 77))
    assert len(_prefix(line).split()) < 0.7 * len(_prefix(parts).split())
    # the same function, whichever way it was written
    assert _codes_where(14, 77, line, True) == _codes_where(14, 77, parts, True) == {0, 1, 13, 63}


def test_ranges_in_a_disjunction_compile_smaller_than_comparison_by_comparison():
    line = "22 <= x' & x' <= 24 | x' = 30 | 40 <= x' & x' <= 47"
    parts = " | ".join(f"({p} & TRUE)" for p in line.split(" | "))
    assert len(_prefix(line).split()) < 0.8 * len(_prefix(parts).split())
    expected = {v - 14 for v in [22, 23, 24, 30, *range(40, 48)]}
    assert _codes_where(14, 77, line, True) == _codes_where(14, 77, parts, True) == expected


@pytest.mark.parametrize(
    ("line", "message", "col"),
    [
        ("x = 14 | z = 3", "unknown variable 'z'", 10),
        ("x = 14 | x' = 3", "variable 'x'' is not allowed in ENV_INIT", 10),
    ],
)
def test_an_error_inside_a_disjunction_is_reported_where_it_is(line, message, col):
    with pytest.raises(SpecSyntaxError) as caught:
        compile_structured(f"[INPUT]\nx:14...77\n[ENV_INIT]\n{line}\n", "spec")
    assert message in str(caught.value)
    assert caught.value.location.col == col


def test_two_variables_or_a_sum_are_translated_operator_by_operator():
    text = compile_structured(
        textwrap.dedent(
            """\
            [INPUT]
            x:0...7
            y:0...7
            [ENV_TRANS]
            x = 1 | y = 2
            x + x = 4 | x = 5
            """
        )
    )
    lines = parse_slugsin(text).env_trans
    assert any(v.startswith("y@") for v in _names(lines[0].text))
    assert "$" in lines[1].text  # the sum's adder, in its memory buffer


def _prefix(line: str) -> str:
    text = compile_structured(f"[INPUT]\nx:14...77\n[ENV_TRANS]\n{line}\n")
    return parse_slugsin(text).env_trans[0].text


def _names(text: str) -> list[str]:
    return [t for t in text.split() if "@" in t]
