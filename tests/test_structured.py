"""The structured-slugs compiler: SLUGS's encoding, operators, errors, and SLUGS's own output.

Formulas are compared as BDDs on one CUDD manager per test module; a failing comparison
prints the slugsin text we produced.
"""

from __future__ import annotations

import re
import textwrap
from functools import cache
from pathlib import Path

import pytest
from dd import cudd
from hypothesis import given, settings
from hypothesis import strategies as st

from support.corpus import CORPUS, corpus_cases, require_corpus
from teamsynth.errors import SpecSyntaxError
from teamsynth.slugs.slugsin import FORMULA_SECTIONS, Spec, parse_slugsin
from teamsynth.slugs.structured import compile_structured, is_structured, read_structured
from teamsynth.synth.symbolic import formula_to_bdd

SOURCE = "spec.structuredslugs"

#: the variables of most tests: inputs a, b, c, x (6 values), outputs d, y (5 values from 3),
#: z (the single value 4: no bits at all)
DECLARATIONS = """\
[INPUT]
a
b
c
x:0...5

[OUTPUT]
d
y:3...7
z:4...4
"""
BITS = ["a", "b", "c", "x@0.0.5", "x@1", "x@2", "d", "y@0.3.7", "y@1", "y@2"]

MGR = cudd.BDD()
MGR.configure(reordering=False)
for _bit in BITS:
    MGR.declare(_bit, _bit + "'")
V = MGR.var


def compiled(text: str) -> str:
    return compile_structured(textwrap.dedent(text), SOURCE)


def spec_of(text: str) -> Spec:
    return parse_slugsin(compiled(text), SOURCE)


def bdd_of(formula: str, section: str = "SYS_TRANS") -> cudd.Function:
    """The BDD of one formula line, compiled in `section` with DECLARATIONS."""
    text = compiled(f"{DECLARATIONS}\n[{section}]\n{formula}\n")
    clause = parse_slugsin(text, SOURCE).section(section)[0]
    return formula_to_bdd(MGR, clause.formula)


def code(bits: list[str], value: int, primed: bool = False) -> cudd.Function:
    tick = "'" if primed else ""
    return MGR.cube({b + tick: bool(value >> i & 1) for i, b in enumerate(bits)})


X_BITS = ["x@0.0.5", "x@1", "x@2"]
Y_BITS = ["y@0.3.7", "y@1", "y@2"]


def holds_for_codes(u: cudd.Function, bits: list[str], primed: bool = False) -> set[int]:
    return {k for k in range(1 << len(bits)) if (u & code(bits, k, primed)) != MGR.false}


def error_of(text: str) -> SpecSyntaxError:
    with pytest.raises(SpecSyntaxError) as caught:
        compiled(text)
    return caught.value


# --- the bit encoding ------------------------------------------------------------------


def test_integer_with_six_values_takes_three_bits_and_excludes_codes_6_and_7():
    text = compiled("[INPUT]\nx:0...5\n")
    spec = parse_slugsin(text)
    assert spec.inputs == ("x@0.0.5", "x@1", "x@2")
    assert "## Variable limits: 0<=x<=5\n| ! x@2 | ! x@1 & ! x@0.0.5 0\n" in text
    assert "## Variable limits: 0<=x'<=5\n| ! x@2' | ! x@1' & ! x@0.0.5' 0\n" in text
    (init,) = spec.env_init
    (trans,) = spec.env_trans
    assert holds_for_codes(formula_to_bdd(MGR, init.formula), X_BITS) == set(range(6))
    assert holds_for_codes(formula_to_bdd(MGR, trans.formula), X_BITS, primed=True) == set(range(6))
    assert not spec.sys_init and not spec.sys_trans


def test_integer_3_to_107_takes_seven_bits_and_excludes_codes_from_105():
    text = compiled("[OUTPUT]\nlevel: 3...107\n")
    spec = parse_slugsin(text)
    bits = ["level@0.3.107"] + [f"level@{i}" for i in range(1, 7)]
    assert spec.outputs == tuple(bits)
    mgr = cudd.BDD()
    for b in bits:
        mgr.declare(b, b + "'")
    limit = formula_to_bdd(mgr, spec.sys_init[0].formula)  # outputs: SYS_INIT / SYS_TRANS
    allowed = {
        k
        for k in range(128)
        if mgr.let({b: bool(k >> i & 1) for i, b in enumerate(bits)}, limit) == mgr.true
    }
    assert allowed == set(range(105))
    assert "## Variable limits: 3<=level'<=107" in text.split("[SYS_TRANS]")[1]


def test_power_of_two_range_has_no_limit_constraint():
    text = compiled("[INPUT]\nx:0...3\n[OUTPUT]\ny:4...11\n")
    assert "Variable limits" not in text
    assert parse_slugsin(text).variables == ("x@0.0.3", "x@1", "y@0.4.11", "y@1", "y@2")


def test_single_value_range_has_no_bits_and_is_a_constant():
    assert parse_slugsin(compiled("[OUTPUT]\nz:4...4\n")).outputs == ()
    assert bdd_of("z = 4") == MGR.true
    assert bdd_of("z' > 4") == MGR.false


def test_negative_minimum_is_offset_like_any_other():
    # SLUGS's compiler loops forever on a negative minimum; the encoding is the same idea
    spec = spec_of("[OUTPUT]\nt:-2...1\n[SYS_TRANS]\nt + 2 = 0\nt < 0\nt' = t - 1\n")
    bits = ["t@0.-2.1", "t@1"]
    assert spec.outputs == tuple(bits)
    mgr = cudd.BDD()
    for b in bits:
        mgr.declare(b, b + "'")
    is_zero, negative, step = (formula_to_bdd(mgr, c.formula) for c in spec.sys_trans)
    assert is_zero == ~mgr.var("t@0.-2.1") & ~mgr.var("t@1")  # code 0 is -2
    assert negative == ~mgr.var("t@1")  # codes 0, 1 are -2, -1

    def at(value: int, tick: str = "") -> cudd.Function:
        return mgr.cube({b + tick: bool(value >> i & 1) for i, b in enumerate(bits)})

    assert step == at(1) & at(0, "'") | at(2) & at(1, "'") | at(3) & at(2, "'")


def test_variables_keep_declaration_order_booleans_and_integers_mixed():
    spec = spec_of(DECLARATIONS)
    assert spec.inputs == tuple(BITS[:6])
    assert spec.outputs == tuple(BITS[6:])


def test_equality_with_a_constant_is_the_hand_computed_code():
    # 3 = 0b011
    assert bdd_of("x = 3") == V("x@0.0.5") & V("x@1") & ~V("x@2")


def test_comparison_counts_the_minimum_and_includes_unused_codes():
    # y = code + 3, so y >= 5 iff code >= 2: codes 2..7 (5, 6, 7 are outside the range)
    assert bdd_of("y >= 5") == V("y@1") | V("y@2")
    assert holds_for_codes(bdd_of("y' < 5"), Y_BITS, primed=True) == {0, 1}


def test_transition_comparison_against_truth_table():
    u = bdd_of("x' + 1 = x")
    expected = MGR.false
    for old in range(8):
        for new in range(8):
            if new + 1 == old:
                expected |= code(X_BITS, old) & code(X_BITS, new, primed=True)
    assert u == expected


def test_integers_of_different_ranges_compare_by_value():
    u = bdd_of("x = y")  # x = code_x, y = code_y + 3
    expected = MGR.false
    for cx in range(8):
        for cy in range(8):
            if cx == cy + 3:
                expected |= code(X_BITS, cx) & code(Y_BITS, cy)
    assert u == expected


# --- operators, precedence, constants, next --------------------------------------------


@pytest.mark.parametrize(
    "spelling, canonical",
    [
        ("a & b", "a && b"),
        ("a /\\ b", "a && b"),
        ("a | b", "a || b"),
        ("a \\/ b", "a || b"),
        ("! a", "~a"),
        ("a -> b", "a --> b"),
        ("a -> b", "!a | b"),
        ("a <-> b", "a <--> b"),
        ("a <-> b", "(a & b) | (!a & !b)"),
        ("a ^ b", "(a & !b) | (!a & b)"),
        ("x != 3", "!(x = 3)"),
        ("x <= 3", "x < 4"),
        ("x > 3", "!(x <= 3)"),
        ("x >= 3", "3 <= x"),
        ("[a & b]", "(a & b)"),
        ("[a | b] & c", "(a | b) & c"),
        ("TRUE", "a | !a"),
        ("FALSE", "a & !a"),
    ],
)
def test_operator_spellings_mean_the_same(spelling, canonical):
    assert bdd_of(spelling) == bdd_of(canonical), compiled(f"{DECLARATIONS}[SYS_TRANS]\n{spelling}")


@pytest.mark.parametrize(
    "plain, grouped",
    [
        ("a | b & c", "a | (b & c)"),
        ("a & b | c", "(a & b) | c"),
        ("a ^ b | c", "a ^ (b | c)"),
        ("a -> b ^ c", "a -> (b ^ c)"),
        ("a <-> b -> c", "a <-> (b -> c)"),
        ("a -> b -> c", "(a -> b) -> c"),  # SLUGS's grammar: left-associative
        ("a <-> b <-> c", "(a <-> b) <-> c"),
        ("! a & b", "(! a) & b"),
        ("! x = 1", "! (x = 1)"),
        ("! x + 1 = y & a", "(! (x + 1 = y)) & a"),
        ("X a & b", "(X a) & b"),
        ("x + 1 = y | a", "((x + 1) = y) | a"),
    ],
)
def test_precedence_is_slugs(plain, grouped):
    assert bdd_of(plain) == bdd_of(grouped)


def test_implication_chains_to_the_left_not_the_right():
    assert bdd_of("a -> b -> c") != bdd_of("a -> (b -> c)")


@pytest.mark.parametrize("form", ["X a", "next(a)", "next a", "() a", "X(a)", "a'"])
def test_next_forms(form):
    assert bdd_of(form) == V("a'")


def test_next_of_a_formula_primes_every_variable_in_it():
    assert bdd_of("next(a & x = 1)") == bdd_of("a' & x' = 1")
    assert bdd_of("X (x + 1 = y)") == bdd_of("x' + 1 = y'")


def test_zero_and_one_are_slugsin_constants_on_their_own():
    assert bdd_of("1") == MGR.true
    assert bdd_of("0") == MGR.false


# --- subtraction ---------------------------------------------------------------------


def test_subtraction_is_over_the_true_integers():
    assert bdd_of("x - y < 0") == bdd_of("x < y")
    assert bdd_of("x - y = 1") == bdd_of("x = y + 1")
    assert bdd_of("x - y - 1 = 0") == bdd_of("x = y + 1")  # left-associative
    assert bdd_of("x - (y - 1) = 0") == bdd_of("x + 1 = y")


def test_subtraction_never_wraps_around():
    # x - 6 < 0 holds exactly on the codes 0..5: no code of x makes x - 6 wrap to a big number
    assert holds_for_codes(bdd_of("x - 6 < 0"), X_BITS) == set(range(6))
    assert bdd_of("0 - 1 < 0") == MGR.true
    assert bdd_of("x' - x <= 1 & x - x' <= 1") == bdd_of("x' <= x + 1 & x <= x' + 1")


# --- slugsin lines, comments, layout -------------------------------------------------


@pytest.mark.parametrize(
    "line", ["| ! a b", "& x@1 a'", "^ d' ! c", "$ 2 & a b | ? 0 c", "! a", "1", "| y@2' 0"]
)
def test_slugsin_lines_are_copied_unchanged(line):
    text = compiled(f"{DECLARATIONS}[SYS_TRANS]\n   {line}\n")
    assert text.split("[SYS_TRANS]\n")[1].splitlines()[0] == line


def test_layout_follows_slugs_compiler():
    text = compiled(
        """\
        # a comment before the first section is dropped
        [INPUT]
        a
        x:0...2   # trailing comments are dropped

        [OUTPUT]
        b

        [SYS_TRANS]
        # whole-line comments are kept
        b' -> a   # trailing
        | ! a b

        [ENV_INIT]
        x = 1
        """
    )
    assert text == textwrap.dedent(
        """\
        [INPUT]
        a
        x@0.0.2
        x@1


        [OUTPUT]
        b


        [ENV_TRANS]
        ## Variable limits: 0<=x'<=2
        | ! x@1' | ! x@0.0.2' 0

        [ENV_INIT]
        & ! x@1 x@0.0.2
        ## Variable limits: 0<=x<=2
        | ! x@1 | ! x@0.0.2 0

        [SYS_TRANS]
        # whole-line comments are kept
        | ! b' a
        | ! a b


        """
    )


def test_sections_in_any_order_and_repeated_are_joined_in_file_order():
    spec = spec_of(
        """\
        [SYS_TRANS]
        a
        [OUTPUT]
        d
        [SYS_TRANS]
        d'
        [INPUT]
        a
        [SYS_LIVENESS]
        d
        [ENV_LIVENESS]
        a
        """
    )
    assert (spec.inputs, spec.outputs) == (("a",), ("d",))
    assert [c.text for c in spec.sys_trans] == ["a", "d'"]
    assert [c.text for c in spec.env_liveness] == ["a"]
    assert [c.text for c in spec.sys_liveness] == ["d"]


def test_formula_sections_are_written_in_slugs_order():
    text = compiled(
        "[INPUT]\na\n[OUTPUT]\nd\n[SYS_LIVENESS]\nd\n[ENV_LIVENESS]\na\n[SYS_INIT]\nd\n"
        "[ENV_INIT]\na\n[SYS_TRANS]\nd\n[ENV_TRANS]\na\n"
    )
    headers = [line for line in text.splitlines() if line.startswith("[")]
    assert headers == ["[INPUT]", "[OUTPUT]", "[ENV_TRANS]", "[ENV_INIT]", "[SYS_TRANS]",
                       "[SYS_INIT]", "[ENV_LIVENESS]", "[SYS_LIVENESS]"]  # fmt: skip


def test_extra_input_sections_are_passed_through_and_limited_like_inputs():
    text = compiled(
        "[INPUT]\na\n[OUTPUT]\nd\n[OBSERVABLE_INPUT]\nseen\n[UNOBSERVABLE_INPUT]\nh:0...2\n"
    )
    assert "[OBSERVABLE_INPUT]\nseen\n" in text
    assert "[UNOBSERVABLE_INPUT]\nh@0.0.2\nh@1\n" in text
    env_init = text.split("[ENV_INIT]\n")[1]
    assert env_init.startswith("## Variable limits: 0<=h<=2\n| ! h@1 | ! h@0.0.2 0\n")
    assert "0<=h'<=2" in text.split("[ENV_TRANS]\n")[1]
    assert "[SYS_INIT]" not in text
    plain = compiled("[INPUT]\na\n[OBSERVABLE_INPUT]\nseen\n[CONTROLLABLE_INPUT]\nk:0...1\n")
    assert parse_slugsin(plain).extra == (
        ("OBSERVABLE_INPUT", ("seen",)),
        ("CONTROLLABLE_INPUT", ("k@0.0.1",)),
    )


def test_is_structured_tells_slugsin_from_structured():
    assert not is_structured("[INPUT]\na\n[OUTPUT]\nb\n[SYS_TRANS]\n| ! a b'\n# note\n")
    assert is_structured("[INPUT]\nx:0...3\n")
    assert is_structured("[INPUT]\na\n[SYS_TRANS]\na -> a'\n")
    assert is_structured("[INPUT]\na\n[SYS_TRANS]\n! a   # trailing comment\n")
    assert is_structured("[BOGUS]\n")


def test_read_structured_reads_a_file_and_names_it_in_errors(tmp_path):
    good = tmp_path / "ok.structuredslugs"
    good.write_text("[INPUT]\nx:0...2\n")
    assert parse_slugsin(read_structured(good)).inputs == ("x@0.0.2", "x@1")
    bad = tmp_path / "bad.structuredslugs"
    bad.write_text("[INPUT]\na\n[SYS_TRANS]\na &\n")
    with pytest.raises(SpecSyntaxError, match=rf"^{re.escape(str(bad))}:4:4: "):
        read_structured(bad)
    with pytest.raises(SpecSyntaxError) as caught:
        read_structured(tmp_path / "missing.structuredslugs")
    assert str(caught.value).startswith(f"{tmp_path / 'missing.structuredslugs'}: cannot read")


# --- errors: file:line:col and what would have been valid ----------------------------


@pytest.mark.parametrize(
    "text, where, message",
    [
        ("[INPUTS]\na\n", "1:1", "unknown section '[INPUTS]'; sections are: [INPUT], [OUTPUT]"),
        ("[input]\na\n", "1:1", "did you mean [INPUT]?"),
        ("a\n[INPUT]\n", "1:1", "text before the first section header"),
        ("[INPUT]\n  a b\n", "2:3", "'a b' is not a variable name"),
        ("[INPUT]\nx'\n", "2:1", "'x'' is not a variable name"),
        ("[INPUT]\nX\n", "2:1", "'X' is not a variable name (a keyword)"),
        ("[INPUT]\nx:0..5\n", "2:3", "expected a range MIN...MAX after 'x:'"),
        ("[INPUT]\nx:5...0\n", "2:3", "empty range 5...0"),
        ("[INPUT]\na\n[OUTPUT]\na\n", "4:1", "variable 'a' declared twice"),
        ("[INPUT]\na\nb\n[SYS_TRANS]\na & q'\n", "5:5",
         "unknown variable 'q'; variables are: a, b"),
        ("[INPUT]\na\n[OUTPUT]\nd\n[ENV_INIT]\na | d\n", "6:5",
         "variable 'd' is not allowed in ENV_INIT (only unprimed inputs)"),
        ("[INPUT]\na\n[OUTPUT]\nd\n[ENV_TRANS]\na' -> d'\n", "6:7",
         "variable 'd'' is not allowed in ENV_TRANS (no primed outputs)"),
        ("[INPUT]\na\n[SYS_INIT]\n! a'\n", "4:3", "not allowed in SYS_INIT"),
        ("[INPUT]\nx:0...3\n[SYS_TRANS]\nx & x'\n", "4:1",
         "'x' is an integer (0...3), not a truth value; compare it, e.g. 'x = 0'"),
        ("[INPUT]\na\n[SYS_TRANS]\na + 1 = 2\n", "4:1", "'a' is a boolean, not an integer"),
        ("[INPUT]\na\n[SYS_TRANS]\na & 1\n", "4:5", "the number 1 is not a truth value"),
        ("[INPUT]\na\n[SYS_TRANS]\na & & a\n", "4:5",
         "unexpected '&'; expected a variable, a number, TRUE, FALSE, '!'"),
        ("[INPUT]\na\n[SYS_TRANS]\n(a | a\n", "4:7", "a bracket is not closed; expected ')'"),
        ("[INPUT]\na\n[SYS_TRANS]\na ->\n", "4:5", "the formula ends too early; expected"),
        ("[INPUT]\na\n[SYS_TRANS]\na % a\n", "4:3", "unexpected character '%'"),
        ("[INPUT]\na\n[SYS_LIVENESS]\nG a\n", "4:1", "temporal operator 'G' is not allowed"),
        ("[INPUT]\na\n[SYS_TRANS]\na U a\n", "4:3", "temporal operator 'U' is not allowed"),
        ("[INPUT]\nx:0...3\n[SYS_TRANS]\nx * 2 = 2\n", "4:3", "multiplication is not supported"),
        ("[INPUT]\na\n[SYS_TRANS]\nX (a & next a)\n", "4:8", "next(...) inside next(...)"),
        ("[INPUT]\na\n[SYS_TRANS]\nX (a')\n", "4:4", "'a'' is primed inside next(...)"),
        ("[INPUT]\na\n[SYS_TRANS]\n& a q\n", "4:5",
         "not a slugsin (prefix) formula: 'q' is not a declared boolean"),
        ("[INPUT]\na\n[SYS_TRANS]\n| a\n", "4:1", "operator '|' lacks its two operands"),
        ("[INPUT]\na\n[SYS_TRANS]\n$ 2 a\n", "4:6", "premature end of formula"),
        ("[INPUT]\na\n[OUTPUT]\nd\n[ENV_INIT]\n$ 1 d\n", "6:5", "not allowed in ENV_INIT"),
    ],
)  # fmt: skip
def test_errors_name_file_line_and_column(text, where, message):
    e = error_of(text)
    assert str(e).startswith(f"{SOURCE}:{where}: "), str(e)
    assert message in e.message, e.message


# --- round trip: random formula → structured text → slugsin → BDD --------------------

#: operands of the round trip: booleans a, b; integers x (0...5), y (3...7), z (4...4)
_INTS = {"x": (0, X_BITS), "y": (3, Y_BITS), "z": (4, [])}
_LEVEL = {"iff": 1, "imp": 2, "xor": 3, "or": 4, "and": 5, "not": 7, "next": 7, "cmp": 8,
          "+": 9, "-": 9}  # fmt: skip
_SPELLING = {"iff": ["<->", "<-->"], "imp": ["->", "-->"], "xor": ["^"],
             "or": ["|", "||", "\\/"], "and": ["&", "&&", "/\\"]}  # fmt: skip
_CMP = {"=": int.__eq__, "!=": int.__ne__, "<": int.__lt__, "<=": int.__le__,
        ">": int.__gt__, ">=": int.__ge__}  # fmt: skip


def _ints(primes: bool) -> st.SearchStrategy:
    leaf = st.one_of(
        st.tuples(st.just("num"), st.integers(0, 9)),
        st.tuples(st.just("ivar"), st.sampled_from(sorted(_INTS)), st.booleans() if primes
                  else st.just(False)),
    )  # fmt: skip
    return st.recursive(leaf, lambda t: st.tuples(st.sampled_from(["+", "-"]), t, t), max_leaves=3)


def _formulas(primes: bool) -> st.SearchStrategy:
    ints = _ints(primes)
    leaf = st.one_of(
        st.tuples(st.just("var"), st.sampled_from(["a", "b"]), st.booleans() if primes
                  else st.just(False)),
        st.tuples(st.just("const"), st.booleans()),
        st.tuples(st.just("cmp"), st.sampled_from(sorted(_CMP)), ints, ints),
    )  # fmt: skip

    def grow(f: st.SearchStrategy) -> st.SearchStrategy:
        nodes = [st.tuples(st.just("not"), f),
                 st.tuples(st.sampled_from(sorted(_SPELLING)), f, f)]  # fmt: skip
        if primes:
            nodes.append(st.tuples(st.just("next"), _formulas(primes=False)))
        return st.one_of(*nodes)

    return st.recursive(leaf, grow, max_leaves=5)


def _text(t: tuple, draw) -> str:
    """Structured text with as few parentheses as SLUGS's precedence allows."""
    kind = t[0]

    def sub(child: tuple, strictly: bool) -> str:
        inner = _text(child, draw)
        level = _LEVEL.get(child[0], 10)
        needs = level <= _LEVEL[kind] if strictly else level < _LEVEL[kind]
        return f"({inner})" if needs else inner

    if kind in ("num", "ivar", "var"):
        return str(t[1]) + ("'" if len(t) > 2 and t[2] else "")
    if kind == "const":
        return "TRUE" if t[1] else "FALSE"
    if kind == "not":
        return draw(st.sampled_from(["! ", "~", "!"])) + sub(t[1], strictly=False)
    if kind == "next":
        form = draw(st.sampled_from(["X ", "next ", "() "]))
        return form + sub(t[1], strictly=False)
    if kind == "cmp":
        return f"{sub(t[2], False)} {t[1]} {sub(t[3], True)}"
    op = t[0] if kind in ("+", "-") else draw(st.sampled_from(_SPELLING[kind]))
    return f"{sub(t[1], False)} {op} {sub(t[2], True)}"


def _values(t: tuple, primed: bool) -> dict[int, cudd.Function]:
    """An integer expression as {value: condition}: the semantics, by enumeration."""
    if t[0] == "num":
        return {t[1]: MGR.true}
    if t[0] == "ivar":
        low, bits = _INTS[t[1]]
        return {low + k: code(bits, k, primed or t[2]) for k in range(1 << len(bits))}
    left, right = _values(t[1], primed), _values(t[2], primed)
    out: dict[int, cudd.Function] = {}
    for u, cu in left.items():
        for v, cv in right.items():
            w = u + v if t[0] == "+" else u - v
            out[w] = out.get(w, MGR.false) | (cu & cv)
    return out


def _meaning(t: tuple, primed: bool = False) -> cudd.Function:
    kind = t[0]
    if kind == "var":
        return V(t[1] + ("'" if primed or t[2] else ""))
    if kind == "const":
        return MGR.true if t[1] else MGR.false
    if kind == "not":
        return ~_meaning(t[1], primed)
    if kind == "next":
        return _meaning(t[1], primed=True)
    if kind == "cmp":
        result = MGR.false
        for u, cu in _values(t[2], primed).items():
            for v, cv in _values(t[3], primed).items():
                if _CMP[t[1]](u, v):
                    result |= cu & cv
        return result
    p, q = _meaning(t[1], primed), _meaning(t[2], primed)
    return {"and": p & q, "or": p | q, "xor": (p & ~q) | (~p & q), "imp": ~p | q,
            "iff": (p & q) | (~p & ~q)}[kind]  # fmt: skip


@settings(max_examples=150, deadline=None)
@given(formula=_formulas(primes=True), data=st.data())
def test_round_trip_random_formula_means_what_it_says(formula, data):
    text = _text(formula, data.draw)
    assert bdd_of(text) == _meaning(formula), (text, compiled(f"{DECLARATIONS}[SYS_TRANS]\n{text}"))


# --- the corpus: SLUGS's own translations --------------------------------------------


def _corpus_files() -> list[Path]:
    if not CORPUS.is_dir():
        return []
    return sorted(CORPUS.rglob("*.structuredslugs")) + sorted(CORPUS.rglob("*.structureslugs"))


def _name(p: Path) -> str:
    return p.name


@cache
def _ours(path: Path) -> Spec:
    return parse_slugsin(read_structured(path), str(path))


@pytest.mark.parametrize("path", corpus_cases(_corpus_files()), ids=_name)
def test_corpus_structured_file_compiles_to_slugsin(path):
    require_corpus()
    assert is_structured(path.read_text())
    spec = _ours(path)
    assert spec.inputs or spec.outputs


def _same(mgr: cudd.BDD, ours: tuple, theirs: tuple) -> bool:
    """Same conjunction; tried line by line first (cheaper, and implies it)."""
    if len(ours) == len(theirs) and all(
        formula_to_bdd(mgr, a.formula) == formula_to_bdd(mgr, b.formula)
        for a, b in zip(ours, theirs, strict=True)
    ):
        return True
    u, v = mgr.true, mgr.true
    for c in ours:
        u &= formula_to_bdd(mgr, c.formula)
    for c in theirs:
        v &= formula_to_bdd(mgr, c.formula)
    return u == v


def _plain_slugsin_files() -> list[Path]:
    if not CORPUS.is_dir():
        return []
    small = [p for p in CORPUS.rglob("*") if p.suffix in (".slugsin", ".txt")]
    return sorted(p for p in small if p.stat().st_size < 100_000)


@pytest.mark.parametrize("path", corpus_cases(_plain_slugsin_files()), ids=_name)
def test_corpus_slugsin_file_needs_no_compiling(path):
    require_corpus()
    assert not is_structured(path.read_text())


@pytest.mark.parametrize(
    "path",
    corpus_cases(p for p in _corpus_files() if p.with_suffix(".slugsin").exists()),
    ids=_name,
)
def test_corpus_translation_equals_slugs_compiler(path):
    require_corpus()
    ours = _ours(path)
    ref = path.with_suffix(".slugsin")
    theirs = parse_slugsin(ref.read_text(), str(ref))
    assert (ours.inputs, ours.outputs) == (theirs.inputs, theirs.outputs)
    mgr = cudd.BDD()
    mgr.configure(reordering=False)
    for v in theirs.variables:
        mgr.declare(v, v + "'")
    for section in FORMULA_SECTIONS:
        a, b = ours.section(section), theirs.section(section)
        if section.endswith("LIVENESS"):
            assert len(a) == len(b), section
            for x, y in zip(a, b, strict=True):
                assert formula_to_bdd(mgr, x.formula) == formula_to_bdd(mgr, y.formula), x.text
        else:
            assert _same(mgr, a, b), section


def test_a_line_translated_before_follows_the_declarations_of_this_spec():
    """Translations are kept across compiles (resynthesis compiles specs that differ in a
    few lines): the same line over an integer of another range, or an undeclared name, must
    come out as this spec says."""
    line = "[SYS_TRANS]\nx' = 2\n"
    narrow = compile_structured("[OUTPUT]\nx:0...3\n" + line)
    wide = compile_structured("[OUTPUT]\nx:0...7\n" + line)
    assert narrow != wide and "x@2" in wide and "x@2" not in narrow
    with pytest.raises(SpecSyntaxError, match="x"):
        compile_structured("[OUTPUT]\ny:0...3\n" + line)


def test_lines_of_one_shape_are_parsed_once_yet_each_means_what_it_says():
    """A shape's tree is parsed once and rebuilt with each line's own tokens (infix._parse):
    names, numbers, primes and columns must all be the line's own."""
    shape = [("x = 1 -> y' = 4", ~code(X_BITS, 1) | code(Y_BITS, 1, True)),
             ("y = 6 -> x' = 3", ~code(Y_BITS, 3) | code(X_BITS, 3, True)),
             ("x' = 2 -> y = 7", ~code(X_BITS, 2, True) | code(Y_BITS, 4))]  # fmt: skip
    for text, meaning in shape:
        assert bdd_of(text) == meaning, text
    # same shape, an unknown name: reported at its own column, not the first line's
    error = error_of(f"{DECLARATIONS}\n[SYS_TRANS]\nx = 1 -> wrong' = 4\n")
    assert "unknown variable 'wrong'" in str(error) and error.location.col == 10
    # a shape seen before, but a number where the first line had a name, is a new shape
    assert bdd_of("x = 1 -> 3 = y'") == ~code(X_BITS, 1) | code(Y_BITS, 0, True)


def test_a_line_of_a_new_shape_is_lexed_once_and_parses_as_before(monkeypatch):
    """Lark reads the tokens `infix._parse` lexed for the line's shape, not the text again."""
    from teamsynth.slugs import infix

    calls = []
    real = infix._tokens
    monkeypatch.setattr(infix, "_tokens", lambda text: calls.append(text) or real(text))
    text = "(x = 2 | y' = 5) & !(x' = 1 -> y = 6) & TRUE"  # a shape no other test has
    tree = infix._parse.__wrapped__(text)
    assert calls == [text] and not infix._LEXED
    assert tree == infix._parser().parse(text)  # what Lark makes of the text by itself
    # y ranges over 3...7: its code is y - 3
    assert bdd_of(text) == (code(X_BITS, 2) | code(Y_BITS, 2, True)) & ~(
        ~code(X_BITS, 1, True) | code(Y_BITS, 3)
    )
