"""The slugsin reader and writer: sections, memory buffers, located errors, round trips."""

from __future__ import annotations

import itertools
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from support.randspec import random_spec
from teamsynth.errors import SpecSyntaxError
from teamsynth.slugs.formula import FALSE, TRUE, Formula, evaluate, fold, var, variables
from teamsynth.slugs.slugsin import (
    FORMULA_SECTIONS,
    Spec,
    parse_slugsin,
    read_slugsin,
    write_slugsin,
)

HEADER = "[INPUT]\na\nb\n\n[OUTPUT]\nx\ny\n"


def spec_with(section: str, *formulas: str) -> Spec:
    return parse_slugsin(HEADER + f"[{section}]\n" + "\n".join(formulas) + "\n", "t.slugsin")


def formula_of(text: str, section: str = "SYS_TRANS") -> Formula:
    return spec_with(section, text).section(section)[0].formula


def truth_table(f: Formula, names: list[str]) -> list[bool]:
    return [
        evaluate(f, dict(zip(names, bits, strict=True)))
        for bits in itertools.product((False, True), repeat=len(names))
    ]


def node_count(f: Formula) -> int:
    """Distinct nodes of the DAG (fold visits each shared node once)."""
    seen: list[None] = []
    fold(f, lambda g: seen.append(None), lambda op, args: seen.append(None))
    return len(seen)


# --- sections, comments, blank lines -------------------------------------------------------


def test_every_section_is_read_into_its_own_clauses_with_text_and_line():
    text = """\
[INPUT]
a
[OUTPUT]
x
[ENV_INIT]
a
[SYS_INIT]
! x
[ENV_TRANS]
| a' x
[SYS_TRANS]
^ x' a'
[ENV_LIVENESS]
a
[SYS_LIVENESS]
x
& x a
"""
    spec = parse_slugsin(text, "s.slugsin")
    assert spec.inputs == ("a",)
    assert spec.outputs == ("x",)
    assert spec.variables == ("a", "x")
    assert [c.text for c in spec.env_init] == ["a"]
    assert [c.text for c in spec.sys_init] == ["! x"]
    assert [c.text for c in spec.env_trans] == ["| a' x"]
    assert [(c.text, c.line) for c in spec.sys_trans] == [("^ x' a'", 12)]
    assert [c.text for c in spec.env_liveness] == ["a"]
    assert [(c.text, c.line) for c in spec.sys_liveness] == [("x", 16), ("& x a", 17)]
    assert spec.source == "s.slugsin"


def test_comments_blank_lines_and_indentation_are_ignored():
    text = (
        "# a spec\n\n[INPUT]\n  # inputs\n  a  \n\n\n"
        "[OUTPUT]\n\tx\n[SYS_TRANS]\n\n   x'   \n# end\n"
    )
    spec = parse_slugsin(text)
    assert spec.inputs == ("a",) and spec.outputs == ("x",)
    assert [(c.text, c.line) for c in spec.sys_trans] == [("x'", 12)]
    assert spec.env_init == spec.sys_liveness == ()


def test_variables_keep_declaration_order():
    spec = parse_slugsin("[INPUT]\nc\na\nb\n[OUTPUT]\nz\nx\n")
    assert spec.inputs == ("c", "a", "b")
    assert spec.outputs == ("z", "x")


def test_a_section_may_appear_twice_and_formulas_may_precede_later_declarations():
    text = "[INPUT]\na\n[SYS_TRANS]\n| a x'\n[OUTPUT]\nx\n[SYS_TRANS]\n! x\n"
    spec = parse_slugsin(text)
    assert [c.text for c in spec.sys_trans] == ["| a x'", "! x"]


def test_imperfect_information_sections_are_kept_verbatim():
    spec = parse_slugsin("[INPUT]\na\n[OUTPUT]\nx\n[OBSERVABLE_INPUT]\nb\n")
    assert spec.extra == (("OBSERVABLE_INPUT", ("b",)),)
    assert "[OBSERVABLE_INPUT]\nb" in write_slugsin(spec)


def test_read_slugsin_names_the_file_in_locations(tmp_path):
    path = tmp_path / "spec.slugsin"
    path.write_text("[INPUT]\na\n[SYS_TRANS]\nq\n")
    with pytest.raises(SpecSyntaxError) as e:
        read_slugsin(path)
    assert str(e.value) == f"{path}:4:1: unknown variable 'q'"


def test_read_slugsin_of_a_missing_file_is_a_spec_error_naming_it(tmp_path):
    path = tmp_path / "absent.slugsin"
    with pytest.raises(SpecSyntaxError) as e:
        read_slugsin(path)
    assert str(e.value).startswith(f"{path}: cannot read file")


def test_read_slugsin_of_a_binary_file_is_a_spec_error_not_a_decode_crash(tmp_path):
    path = tmp_path / "spec.slugsin"
    path.write_bytes(b"[INPUT]\n\xff\xfe\n")
    with pytest.raises(SpecSyntaxError) as e:
        read_slugsin(path)
    assert str(e.value) == f"{path}: not a text file (byte 8 is not UTF-8)"


def test_variables_of_imperfect_information_sections_may_be_used_like_inputs():
    spec = parse_slugsin("[INPUT]\na\n[OUTPUT]\nx\n[OBSERVABLE_INPUT]\nb\n[ENV_INIT]\nb\n")
    assert [c.text for c in spec.env_init] == ["b"]


# --- formulas, memory buffers ---------------------------------------------------------------


def test_constants_are_the_shared_true_and_false_nodes():
    assert formula_of("1") is TRUE
    assert formula_of("0") is FALSE


def test_primed_variables_keep_their_prime():
    f = formula_of("& x' a")
    assert set(variables(f)) == {"x'", "a"}
    assert f.args[0].primed and f.args[0].base_name == "x"
    assert not f.args[1].primed and f.args[1].base_name == "a"


def test_a_memory_buffer_is_its_last_entry_and_recalls_are_the_same_node():
    f = formula_of("$ 3 a | ? 0 x ^ ? 1 ? 0")
    assert f.op == "^"
    left, right = f.args
    assert left.op == "|" and right.name == "a"
    assert left.args[0] is right  # `? 0` recalls the very node, not a copy
    assert truth_table(f, ["a", "x"]) == [
        (a or x) != a for a, x in itertools.product((False, True), repeat=2)
    ]


def test_a_nested_buffer_recalls_its_own_entries_not_the_outer_ones():
    # the inner buffer's `? 0` is `x`, the outer one's is `a`
    f = formula_of("$ 2 a & ? 0 $ 2 x ! ? 0")
    assert f.op == "&"
    assert f.args[0].name == "a"
    assert f.args[1].op == "!" and f.args[1].args[0].name == "x"


def test_a_recall_may_follow_a_nested_buffer_inside_the_same_entry():
    f = formula_of("$ 2 a | $ 1 ! x ? 0")
    assert f.op == "|"
    assert f.args[0].op == "!" and f.args[1].name == "a"


def test_sixty_nested_doublings_share_nodes_so_parse_and_evaluate_stay_fast():
    text = "b"
    for _ in range(60):
        text = f"$ 2 {text} & ? 0 ? 0"  # as a tree: 2**60 leaves
    f = formula_of(text)
    assert node_count(f) == 61
    assert evaluate(f, {"b": True}) is True
    assert evaluate(f, {"b": False}) is False
    assert list(variables(f)) == ["b"]
    # a count, not a clock: each shared node is combined once (a tree walk: 2**60 - 1 times)
    combined: list[str] = []
    fold(f, lambda g: True, lambda op, args: combined.append(op) or args[0])
    assert len(combined) == 60


def test_a_sixty_entry_buffer_of_doublings_shares_every_entry():
    entries = ["a"] + [f"^ ? {i} ? {i}" for i in range(60)]
    f = formula_of(f"$ {len(entries)} " + " ".join(entries))
    assert node_count(f) == 61
    assert f.args[0] is f.args[1]
    assert evaluate(f, {"a": True}) is False  # x ^ x


# --- evaluate() against truth tables --------------------------------------------------------


@pytest.mark.parametrize(
    ("formula", "table"),
    [
        (Formula("!", (var("p"),)), lambda p, q: not p),
        (Formula("&", (var("p"), var("q"))), lambda p, q: p and q),
        (Formula("|", (var("p"), var("q"))), lambda p, q: p or q),
        (Formula("^", (var("p"), var("q"))), lambda p, q: p != q),
        (Formula("|", (Formula("!", (var("p"),)), var("q"))), lambda p, q: (not p) or q),
        (Formula("&", (TRUE, var("q"))), lambda p, q: q),
        (Formula("|", (FALSE, FALSE)), lambda p, q: False),
        (Formula("^", (TRUE, Formula("&", (var("p"), var("q"))))), lambda p, q: not (p and q)),
    ],
    ids=["not", "and", "or", "xor", "implies", "true-and", "false-or", "nand-by-xor"],
)
def test_evaluate_matches_the_truth_table(formula, table):
    for p, q in itertools.product((False, True), repeat=2):
        assert evaluate(formula, {"p": p, "q": q}) is table(p, q), (p, q)


def test_evaluate_reads_primed_and_unprimed_values_separately():
    f = formula_of("^ x x'")
    assert evaluate(f, {"x": True, "x'": False}) is True
    assert evaluate(f, {"x": True, "x'": True}) is False


def test_evaluate_of_a_deep_chain_does_not_hit_the_recursion_limit():
    f = var("p")
    for _ in range(20_000):
        f = Formula("!", (f,))
    assert evaluate(f, {"p": True}) is True


# --- errors: file:line:col: message ---------------------------------------------------------


def error_of(text: str) -> SpecSyntaxError:
    with pytest.raises(SpecSyntaxError) as e:
        parse_slugsin(text, "bad.slugsin")
    return e.value


@pytest.mark.parametrize(
    ("body", "line", "col", "message"),
    [
        ("[SYS_TRANS]\n& x q", 9, 5, "unknown variable 'q'"),
        ("[SYS_TRANS]\nx''", 9, 1, "unknown variable 'x'''"),
        (
            "[ENV_TRANS]\n| a' x'",
            9,
            6,
            "variable 'x'' is not allowed in ENV_TRANS (no primed outputs)",
        ),
        (
            "[ENV_INIT]\n& a x",
            9,
            5,
            "variable 'x' is not allowed in ENV_INIT (only unprimed inputs)",
        ),
        (
            "[SYS_INIT]\n  | x a'",
            9,
            7,
            "variable 'a'' is not allowed in SYS_INIT (only unprimed inputs and outputs)",
        ),
        ("[SYS_TRANS]\n& x a b", 9, 7, "stray characters after the end of the formula: 'b'"),
        ("[SYS_TRANS]\n& x", 9, 4, "premature end of formula: expected a formula"),
        ("[SYS_TRANS]\n$ 2", 9, 4, "premature end of formula: expected a formula"),
        ("[SYS_TRANS]\n$", 9, 2, "premature end of formula: expected the size of a memory buffer"),
        ("[SYS_TRANS]\n$ two a", 9, 3, "expected the size of a memory buffer, found 'two'"),
        ("[SYS_TRANS]\n$ 0 a", 9, 1, "a memory buffer '$ 0' holds no formula"),
        (
            "[SYS_TRANS]\n$ 2 a | ? 0 ? 1",
            9,
            13,
            "bad recall '? 1': the buffer holds entries 0..0",
        ),
        ("[SYS_TRANS]\n$ 1 ? 0", 9, 5, "bad recall '? 0': the buffer holds entries none yet"),
        ("[SYS_TRANS]\n& x ? 0", 9, 5, "bad recall '? 0' outside any memory buffer '$ N'"),
        ("[SYS_TRANS]\n? x", 9, 3, "expected a memory index, found 'x'"),
    ],
    ids=[
        "unknown-variable",
        "doubly-primed",
        "primed-output-in-env-trans",
        "output-in-env-init",
        "primed-input-in-sys-init",
        "stray-token",
        "premature-end",
        "premature-end-in-buffer",
        "buffer-without-size",
        "buffer-size-not-a-number",
        "empty-buffer",
        "recall-beyond-buffer",
        "recall-of-unfilled-entry",
        "recall-outside-buffer",
        "recall-index-not-a-number",
    ],
)
def test_formula_errors_give_file_line_col_and_what_is_wrong(body, line, col, message):
    err = error_of(HEADER + body + "\n")
    assert (err.location.line, err.location.col) == (line, col)
    assert err.message == message
    assert str(err) == f"bad.slugsin:{line}:{col}: {message}"


def test_an_unknown_section_header_lists_the_valid_ones():
    err = error_of("[INPUT]\na\n  [SYS_TRANSITIONS]\n")
    assert (err.location.line, err.location.col) == (3, 3)
    assert str(err).startswith(
        "bad.slugsin:3:3: unknown section '[SYS_TRANSITIONS]'; sections are: "
    )
    assert "[SYS_TRANS]" in err.message and "[ENV_LIVENESS]" in err.message


def test_an_unclosed_section_header_is_an_unknown_section():
    err = error_of("[INPUT\na\n")
    assert (err.location.line, err.location.col) == (1, 1)
    assert "unknown section '[INPUT'" in err.message


def test_text_before_the_first_section_is_an_error_at_its_column():
    err = error_of("# comment\n\n   a\n[INPUT]\na\n")
    assert str(err) == "bad.slugsin:3:4: text before the first section header"


@pytest.mark.parametrize("second", ["[INPUT]\na", "[OUTPUT]\na"])
def test_a_variable_declared_twice_is_an_error_at_the_second_declaration(second):
    err = error_of(f"[INPUT]\na\n{second}\n")
    assert str(err) == "bad.slugsin:4:1: variable 'a' declared twice"


@pytest.mark.parametrize("name", ["a b", "1", "!a", "x'"])
def test_a_declaration_must_be_one_variable_name(name):
    err = error_of(f"[OUTPUT]\n{name}\n")
    assert str(err) == f"bad.slugsin:2:1: '{name}' is not a variable name"


# --- write_slugsin round trip ---------------------------------------------------------------


def test_write_slugsin_puts_sections_in_slugs_order():
    spec = parse_slugsin("[SYS_LIVENESS]\nx\n[OUTPUT]\nx\n[INPUT]\na\n[ENV_INIT]\na\n")
    text = write_slugsin(spec)
    headers = [line for line in text.splitlines() if line.startswith("[")]
    assert headers == [
        "[INPUT]",
        "[OUTPUT]",
        "[ENV_INIT]",
        "[SYS_INIT]",
        "[ENV_TRANS]",
        "[SYS_TRANS]",
        "[ENV_LIVENESS]",
        "[SYS_LIVENESS]",
    ]


def same_function(f: Formula, g: Formula) -> bool:
    names = sorted(set(variables(f)) | set(variables(g)))
    return truth_table(f, names) == truth_table(g, names)


@settings(max_examples=60, deadline=None)
@given(st.integers(min_value=0, max_value=2**32))
def test_write_then_parse_gives_back_the_same_variables_and_formulas(seed):
    first = parse_slugsin(random_spec(random.Random(seed)), "first")
    text = write_slugsin(first)
    second = parse_slugsin(text, "second")
    assert (second.inputs, second.outputs) == (first.inputs, first.outputs)
    for section in FORMULA_SECTIONS:
        a, b = first.section(section), second.section(section)
        assert len(a) == len(b), section
        for c, d in zip(a, b, strict=True):
            assert same_function(c.formula, d.formula), f"{section}: {c.text!r} vs {d.text!r}"
    assert write_slugsin(second) == text


def test_a_formula_read_before_is_reused_only_where_its_names_are_allowed():
    """Formulas are kept across parses (resynthesis reads specs that differ in a few lines);
    a kept formula must not let a name through that this spec does not allow there."""
    first = parse_slugsin("[INPUT]\na\n[OUTPUT]\nb\n[SYS_TRANS]\n| a' b'\n")
    again = parse_slugsin("[INPUT]\na\n[OUTPUT]\nb\n[SYS_TRANS]\n| a' b'\n")
    assert again.sys_trans[0].formula is first.sys_trans[0].formula
    with pytest.raises(SpecSyntaxError, match="'b'' is not allowed in ENV_TRANS"):
        parse_slugsin("[INPUT]\na\n[OUTPUT]\nb\n[ENV_TRANS]\n| a' b'\n")
    with pytest.raises(SpecSyntaxError, match=r"<spec>:6:3: unknown variable 'a''"):
        parse_slugsin("[INPUT]\nc\n[OUTPUT]\nb\n[SYS_TRANS]\n| a' b'\n")


def test_a_spec_keeps_the_whole_text_it_was_read_from():
    """`Spec.text` is what backends hash for provenance and what the slugs backend hands
    SLUGS: the whole text, never one of its lines."""
    text = "[INPUT]\na\n[OUTPUT]\nb\n[SYS_TRANS]\n| a' b'\n[SYS_LIVENESS]\nb\n"
    assert parse_slugsin(text).text == text
