"""JSON automata in SLUGS's schema: write → read round trips, SLUGS's own layout, bad files;
the windowed reader gives the arrays json.loads gives, whatever the layout, whichever route
(teamsynth's line layout on arrays, or node by node) each node took, wherever a window cuts."""

from __future__ import annotations

import dataclasses
import io
import json
import random

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teamsynth.errors import AutomatonFormatError
from teamsynth.slugs import automaton_reader
from teamsynth.slugs.automaton import (
    Automaton,
    AutomatonNode,
    automaton_from_json,
    automaton_to_json,
    read_automaton,
    write_automaton,
)
from teamsynth.slugs.automaton_reader import read_node_arrays

#: an automaton exactly as SLUGS 0.0.1 prints it with --explicitStrategy --jsonOutput
SLUGS_TEXT = """{"version": 0,
 "slugs": "0.0.1",

 "variables": ["door", "pos@0.0.2", "pos@1"],

 "nodes": {
"0": {
\t"rank": 0,
\t"state": [0, 1, 0],
\t"trans": [1]
},
"1": {
\t"rank": 1,
\t"state": [1, 0, 1],
\t"trans": [0, 2]
},
"2": {
\t"rank": 1,
\t"state": [1, 1, 1],
\t"trans": []
}
}}
"""


def small_automaton(**changes) -> Automaton:
    fields = {
        "variables": ("a", "x"),
        "nodes": (AutomatonNode(0, (0, 1), (1,)), AutomatonNode(2, (1, 1), (0, 1))),
        "initial": 1,
        "meta": {"semantics": "standard", "generator": "test"},
    }
    fields.update(changes)
    return Automaton(**fields)


# --- round trip -----------------------------------------------------------------------------

json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.integers()
    | st.text(max_size=8)
    | st.floats(allow_nan=False, allow_infinity=False),
    lambda inner: (
        st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=5), inner, max_size=3)
    ),
    max_leaves=6,
)


@st.composite
def automata(draw) -> Automaton:
    names = draw(st.lists(st.text(min_size=1, max_size=6), unique=True, max_size=5))
    count = draw(st.integers(min_value=0, max_value=6))
    nodes = tuple(
        AutomatonNode(
            rank=draw(st.integers(min_value=0, max_value=10**6)),
            state=tuple(
                draw(st.lists(st.sampled_from((0, 1)), min_size=len(names), max_size=len(names)))
            ),
            trans=tuple(draw(st.lists(st.integers(min_value=0, max_value=count - 1), max_size=4)))
            if count
            else (),
        )
        for _ in range(count)
    )
    meta = draw(
        st.dictionaries(
            st.text(max_size=8).filter(lambda k: k != "initial_nodes"), json_values, max_size=3
        )
    )
    return Automaton(
        variables=tuple(names),
        nodes=nodes,
        initial=draw(st.none() | st.integers(min_value=0, max_value=count)),
        version=draw(st.integers(min_value=0, max_value=3)),
        slugs=draw(st.text(max_size=8)),
        meta=meta,
    )


@settings(max_examples=80, deadline=None)
@given(automata())
def test_writing_then_reading_an_automaton_gives_it_back(a):
    back = automaton_from_json(automaton_to_json(a))
    assert back == a
    assert back.initial == a.initial
    assert dict(back.meta) == dict(a.meta)


@settings(max_examples=30, deadline=None)
@given(automata())
def test_the_writer_is_deterministic_and_writes_slugs_keys(a):
    text = automaton_to_json(a)
    assert automaton_to_json(a) == text
    doc = json.loads(text)
    assert list(doc)[:3] == ["version", "slugs", "variables"]
    assert "nodes" in doc
    assert set(doc) <= {"version", "slugs", "variables", "teamsynth", "nodes"}
    assert list(doc["nodes"]) == [str(i) for i in range(len(a.nodes))]
    for node in doc["nodes"].values():
        assert set(node) == {"rank", "state", "trans"}


def test_writer_output_for_a_small_automaton_is_fixed_bytes():
    text = automaton_to_json(small_automaton())
    assert text == (
        '{"version": 0, "slugs": "0.0.1", "variables": ["a", "x"], '
        '"teamsynth": {"semantics": "standard", "generator": "test", "initial_nodes": 1}, '
        '"nodes": {\n'
        '  "0": {"rank": 0, "state": [0, 1], "trans": [1]},\n'
        '  "1": {"rank": 2, "state": [1, 1], "trans": [0, 1]}\n'
        "}}\n"
    )


def test_an_automaton_without_initial_count_or_meta_writes_no_teamsynth_key():
    text = automaton_to_json(small_automaton(initial=None, meta={}))
    assert "teamsynth" not in json.loads(text)
    assert automaton_from_json(text).initial is None


def test_valuation_names_each_variable():
    assert small_automaton().valuation(1) == {"a": True, "x": True}
    assert small_automaton().valuation(0) == {"a": False, "x": True}


# --- SLUGS's own files ----------------------------------------------------------------------


def test_an_automaton_in_slugs_exact_layout_is_read_with_unknown_initial_nodes():
    a = automaton_from_json(SLUGS_TEXT, "slugs.json")
    assert a.variables == ("door", "pos@0.0.2", "pos@1")
    assert a.nodes == (
        AutomatonNode(0, (0, 1, 0), (1,)),
        AutomatonNode(1, (1, 0, 1), (0, 2)),
        AutomatonNode(1, (1, 1, 1), ()),
    )
    assert a.initial is None
    assert a.meta == {}
    assert (a.version, a.slugs) == (0, "0.0.1")
    assert a.valuation(1) == {"door": True, "pos@0.0.2": False, "pos@1": True}


def test_read_automaton_reads_a_file_and_names_a_missing_one(tmp_path):
    path = tmp_path / "strategy.json"
    path.write_text(SLUGS_TEXT)
    assert len(read_automaton(path).nodes) == 3
    with pytest.raises(AutomatonFormatError) as e:
        read_automaton(tmp_path / "absent.json")
    assert str(e.value).startswith(f"{tmp_path / 'absent.json'}: cannot read file")


def test_nodes_are_ordered_by_id_even_when_the_file_lists_them_out_of_order():
    text = (
        '{"variables": ["a"], "nodes": {"1": {"rank": 5, "state": [1], "trans": [0]},'
        ' "0": {"rank": 4, "state": [0], "trans": [1]}}}'
    )
    a = automaton_from_json(text)
    assert [n.rank for n in a.nodes] == [4, 5]


# --- malformed files ------------------------------------------------------------------------


def broken(text: str) -> AutomatonFormatError:
    with pytest.raises(AutomatonFormatError) as e:
        automaton_from_json(text, "s.json")
    return e.value


def slugs_text_with(node: str, field: str, value: str) -> str:
    """SLUGS_TEXT with `field` of node `node` replaced by the JSON text `value`."""
    start = SLUGS_TEXT.index(f'"{node}": {{')
    at = SLUGS_TEXT.index(f'"{field}": ', start) + len(field) + 4
    end = SLUGS_TEXT.index("\n", at)
    comma = "," if SLUGS_TEXT[end - 1] == "," else ""
    return SLUGS_TEXT[:at] + value + comma + SLUGS_TEXT[end:]


def test_slugs_text_with_changes_only_the_named_field():
    assert automaton_from_json(slugs_text_with("1", "rank", "7")).nodes[1].rank == 7


@pytest.mark.parametrize(
    ("node", "field", "value", "message"),
    [
        ("1", "state", "[1, 0]", "node 1: 'state' must hold 3 values 0/1"),
        ("2", "state", "[1, 0, 1, 1]", "node 2: 'state' must hold 3 values 0/1"),
        ("0", "state", "[0, 2, 0]", "node 0: 'state' must hold 3 values 0/1"),
        ("0", "state", "[0, true, 0]", "node 0: 'state' must hold 3 values 0/1"),
        ("0", "state", "[0, 1.0, 0]", "node 0: 'state' must hold 3 values 0/1"),
        ("1", "trans", "[0, 3]", "node 1: 'trans' must list node ids 0..2"),
        ("1", "trans", "[-1]", "node 1: 'trans' must list node ids 0..2"),
        ("0", "trans", '["1"]', "node 0: 'trans' must list node ids 0..2"),
        ("0", "trans", "7", "node 0: 'trans' must list node ids 0..2"),
        ("2", "rank", '"0"', "node 2: 'rank' must be an integer"),
        ("2", "rank", "false", "node 2: 'rank' must be an integer"),
    ],
    ids=[
        "state-too-short",
        "state-too-long",
        "state-not-a-bit",
        "state-boolean",
        "state-float",
        "trans-out-of-range",
        "trans-negative",
        "trans-string",
        "trans-not-a-list",
        "rank-string",
        "rank-boolean",
    ],
)
def test_a_malformed_node_is_an_error_naming_the_node(node, field, value, message):
    err = broken(slugs_text_with(node, field, value))
    assert str(err) == f"s.json: {message}"


@pytest.mark.parametrize("missing", ["rank", "state", "trans"])
def test_a_node_missing_a_key_is_an_error_naming_the_node(missing):
    doc = json.loads(SLUGS_TEXT)
    del doc["nodes"]["1"][missing]
    err = broken(json.dumps(doc))
    assert str(err) == "s.json: node 1: needs 'rank', 'state' and 'trans'"


@pytest.mark.parametrize("missing", ["variables", "nodes"])
def test_a_file_missing_a_top_level_key_names_the_key(missing):
    doc = json.loads(SLUGS_TEXT)
    del doc[missing]
    err = broken(json.dumps(doc))
    assert str(err) == f"s.json: missing key '{missing}' (SLUGS's schema)"


@pytest.mark.parametrize(
    ("key", "message"),
    [
        ("3", "node id '3' is not in 0..2"),
        ("x", "node id 'x' is not in 0..2"),
        ("²", "node id '²' is not in 0..2"),
    ],
)
def test_a_node_id_outside_the_numbering_is_an_error(key, message):
    doc = json.loads(SLUGS_TEXT)
    doc["nodes"][key] = doc["nodes"].pop("2")
    assert str(broken(json.dumps(doc))) == f"s.json: {message}"


def test_text_that_is_not_json_is_an_error_at_its_line_and_column():
    text = SLUGS_TEXT.replace('\t"trans": [0, 2]', '\t"trans": [0, 2,]')
    err = broken(text)
    line = text.splitlines().index('\t"trans": [0, 2,]') + 1
    assert (err.location.line, err.location.col) == (line, 17)
    assert str(err).startswith(f"s.json:{line}:17: not JSON: ")


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[]", "expected a JSON object at the top"),
        ('{"variables": "ab", "nodes": {}}', "'variables' must be a list of names"),
        ('{"variables": [1], "nodes": {}}', "'variables' must be a list of names"),
        ('{"variables": [], "nodes": []}', "'nodes' must be an object keyed by node id"),
        ('{"variables": [], "nodes": {"0": 5}}', "node 0: needs 'rank', 'state' and 'trans'"),
        ('{"variables": [], "nodes": {}, "teamsynth": 1}', "'teamsynth' must be an object"),
    ],
)
def test_a_file_of_the_wrong_shape_says_what_was_expected(text, message):
    assert str(broken(text)) == f"s.json: {message}"


# --- the column writer (large strategies) ---------------------------------------------------


class ColumnNodes(tuple):
    """Nodes that also offer `blocks`, as synth.exploration.StrategyNodes does, in blocks
    of `size` so that lines cross block boundaries."""

    size = 2

    def blocks(self):
        width = len(self[0].state) if self else 0
        for first in range(0, len(self), self.size):
            part = self[first : first + self.size]
            codes = [int("".join(map(str, n.state)) or "0", 2) for n in part]
            offsets = [0]
            for n in part:
                offsets.append(offsets[-1] + len(n.trans))
            base = sum(len(n.trans) for n in self[:first])
            trans = np.array([t for n in part for t in n.trans], dtype=np.int64)
            assert all(len(n.state) == width for n in part)
            yield (
                first,
                np.array(codes, dtype=np.int64),
                [n.rank for n in part],
                [base + o for o in offsets],
                trans,
            )


@st.composite
def wide_automata(draw) -> Automaton:
    """Widths around the writer's byte tables, ids of every digit count up to 12."""
    width = draw(st.sampled_from((0, 1, 7, 8, 9, 16, 23)))
    count = draw(st.integers(min_value=0, max_value=7))
    ids = st.integers(min_value=0, max_value=10**12) | st.integers(min_value=0, max_value=12)
    nodes = tuple(
        AutomatonNode(
            rank=draw(st.integers(min_value=0, max_value=12)),
            state=tuple(draw(st.lists(st.sampled_from((0, 1)), min_size=width, max_size=width))),
            trans=tuple(draw(st.lists(ids, max_size=5))),
        )
        for _ in range(count)
    )
    return Automaton(variables=tuple(f"v{i}" for i in range(width)), nodes=nodes, initial=1)


@settings(max_examples=150, deadline=None)
@given(wide_automata(), st.integers(min_value=1, max_value=4))
def test_columns_are_written_as_json_dumps_writes_each_node(a, size):
    ColumnNodes.size = size
    columns = dataclasses.replace(a, nodes=ColumnNodes(a.nodes))
    assert automaton_to_json(columns) == automaton_to_json(a)


def test_write_automaton_streams_the_same_bytes(tmp_path):
    a = small_automaton()
    write_automaton(tmp_path / "a.json", dataclasses.replace(a, nodes=ColumnNodes(a.nodes)))
    assert (tmp_path / "a.json").read_text() == automaton_to_json(a)


# --- the windowed reader: the arrays json.loads gives ------------------------------------


def reference_arrays(text: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """bits, ranks, offsets, targets made straight from json.loads, node by node."""
    doc = json.loads(text)
    width, nodes = len(doc["variables"]), doc["nodes"]
    ordered = [nodes[str(i)] for i in range(len(nodes))]
    bits = np.array([n["state"] for n in ordered], dtype=np.uint8).reshape(len(ordered), width)
    degrees = [len(n["trans"]) for n in ordered]
    return (
        bits.T,
        np.array([n["rank"] for n in ordered], dtype=np.int64),
        np.concatenate(([0], np.cumsum(degrees, dtype=np.int64))),
        np.array([t for n in ordered for t in n["trans"]], dtype=np.int64),
    )


def read(text: str, source: str = "a.json"):
    return read_node_arrays(io.BytesIO(text.encode("utf-8")), source)


def assert_same_arrays(text: str, expected_text: str | None = None) -> None:
    got = read(text)
    for have, want in zip(
        (got.bits, got.ranks, got.offsets, got.targets),
        reference_arrays(expected_text or text),
        strict=True,
    ):
        assert np.array_equal(have, want), (have, want)


def other_layout(text: str, seed: int) -> str:
    """The same automaton in another valid layout: indented, keys and nodes shuffled, an
    escaped key, numbers where the line layout has none of them."""
    rng = random.Random(seed)
    doc = json.loads(text)
    nodes = list(doc.pop("nodes").items())
    rng.shuffle(nodes)
    shuffled = {}
    for key, node in nodes:
        fields = list(node.items()) + [("extra", [1.5, None])]
        rng.shuffle(fields)
        shuffled[key] = dict(fields)
    doc["nodes"] = shuffled
    top = list(doc.items())
    rng.shuffle(top)
    out = json.dumps(dict(top), indent=rng.choice([None, 1, "\t"]), ensure_ascii=True)
    return out.replace('"rank"', '"\\u0072ank"', 1)


@pytest.fixture
def small_window(monkeypatch):
    """Windows and blocks of a few characters, so that every cut falls inside some line."""
    monkeypatch.setattr(automaton_reader, "CHUNK", 7)
    monkeypatch.setattr(automaton_reader, "_FAST_BLOCK", 150)
    monkeypatch.setattr(automaton_reader, "_PENDING", 2)


# --- the same arrays ------------------------------------------------------------------------


@settings(max_examples=80, deadline=None)
@given(automata())
def test_teamsynth_layout_reads_as_json_loads_does(a):
    assert_same_arrays(automaton_to_json(a))


@settings(max_examples=60, deadline=None)
@given(automata(), st.integers(0, 10**6))
def test_any_valid_layout_reads_as_json_loads_does(a, seed):
    text = automaton_to_json(a)
    assert_same_arrays(other_layout(text, seed), text)
    assert automaton_from_json(other_layout(text, seed)) == automaton_from_json(text)


@settings(max_examples=60, deadline=None)
@given(automata(), st.integers(0, 10**6))
def test_windows_that_cut_lines_anywhere_read_the_same(a, seed):
    text = automaton_to_json(a)
    with pytest.MonkeyPatch.context() as m:
        m.setattr(automaton_reader, "CHUNK", random.Random(seed).randint(1, 40))
        m.setattr(automaton_reader, "_FAST_BLOCK", random.Random(seed).randint(2, 300))
        m.setattr(automaton_reader, "_PENDING", 3)
        assert_same_arrays(text)
        assert_same_arrays(other_layout(text, seed), text)


def test_slugs_layout_reads_as_json_loads_does():
    assert_same_arrays(SLUGS_TEXT)


def test_a_node_outside_the_line_layout_is_read_between_layout_lines(small_window):
    lines = [
        f'  "{i}": {{"rank": {i}, "state": [{i % 2}, 1], "trans": [{(i + 1) % 9}, 0]}},'
        for i in range(9)
    ]
    lines[4] = '  "4": {"trans": [5, 0], "rank": 4, "state": [0,1]},'  # other key order
    lines[6] = '  "6": {"rank": 6, "state": [0, 1], "trans": [7, 0]} ,'  # a space more
    text = '{"variables": ["a", "b"], "nodes": {\n' + "\n".join(lines)[:-1] + "\n}}\n"
    assert_same_arrays(text)


def test_the_line_layout_route_takes_teamsynths_lines_in_blocks(monkeypatch):
    calls = []
    add = automaton_reader._Nodes.add
    monkeypatch.setattr(
        automaton_reader._Nodes, "add", lambda self, *a: calls.append(a) or add(self, *a)
    )
    nodes = "".join(f'  "{i}": {{"rank": 0, "state": [1], "trans": [{i}]}},\n' for i in range(500))
    text = (
        '{"variables": ["a"], "nodes": {\n'
        + nodes
        + '  "500": {"rank": 0, "state": [0], "trans": []}\n}}\n'
    )
    assert_same_arrays(text)
    assert len(calls) == 1  # only the last node, which has no comma, goes node by node


def test_read_automaton_reads_a_file_in_windows(tmp_path, small_window):
    text = other_layout(SLUGS_TEXT, 3)
    (tmp_path / "a.json").write_text(text)
    assert read_automaton(tmp_path / "a.json") == automaton_from_json(SLUGS_TEXT)


# --- broken files: one clear error ----------------------------------------------------------


def unreadable(text: str | bytes) -> str:
    data = text.encode("utf-8") if isinstance(text, str) else text
    with pytest.raises(AutomatonFormatError) as e:
        read_node_arrays(io.BytesIO(data), "a.json")
    return str(e.value)


LINES = (
    '{"variables": ["a", "b"], "nodes": {\n'
    '  "0": {"rank": 0, "state": [0, 1], "trans": [1]},\n'
    '  "1": {"rank": 1, "state": [STATE], "trans": [TRANS]},\n'
    '  "2": {"rank": 2, "state": [1, 1], "trans": []}\n'
    "}}\n"
)


@pytest.mark.parametrize(
    ("state", "trans", "message"),
    [
        ("0, 2", "0", "a.json: node 1: 'state' must hold 2 values 0/1"),
        ("0, 01", "0", "a.json:3:34: not JSON: Expecting ',' delimiter"),  # as json.loads
        ("0", "0", "a.json: node 1: 'state' must hold 2 values 0/1"),
        ("0, 1", "3", "a.json: node 1: 'trans' must list node ids 0..2"),
        ("0, 1", "-1", "a.json: node 1: 'trans' must list node ids 0..2"),
        ("0, 1", "1" * 30, "a.json: node 1: 'trans' must list node ids 0..2"),
        ("0, 1", "1.0", "a.json: node 1: 'trans' must list node ids 0..2"),
    ],
)
def test_a_bad_node_among_layout_lines_is_named(state, trans, message):
    assert unreadable(LINES.replace("STATE", state).replace("TRANS", trans)) == message


def test_a_file_cut_short_is_an_error_at_its_end():
    text = LINES.replace("STATE", "0, 1").replace("TRANS", "0")
    message = unreadable(text[:-10])
    assert message.startswith("a.json:4:") and "not JSON" in message


def test_a_trailing_comma_after_the_last_node_is_an_error():
    text = LINES.replace("STATE", "0, 1").replace("TRANS", "0").replace("[]}\n", "[]},\n")
    assert (
        unreadable(text)
        == "a.json:5:1: not JSON: Expecting property name enclosed in double quotes"
    )


def test_text_after_the_automaton_is_an_error():
    text = LINES.replace("STATE", "0, 1").replace("TRANS", "0") + "{}"
    assert unreadable(text) == "a.json:6:1: not JSON: Extra data"


def test_a_node_id_given_twice_is_an_error():
    text = LINES.replace("STATE", "0, 1").replace("TRANS", "0").replace('"2":', '"0":')
    assert unreadable(text) == "a.json: node id '0' appears twice"


def test_a_leading_zero_id_is_read_as_its_number_and_named_as_written():
    text = LINES.replace("STATE", "0, 1").replace("TRANS", "0").replace('"2":', '"02":')
    assert np.array_equal(read(text).ranks, [0, 1, 2])
    assert unreadable(text.replace('"02":', '"05":')) == "a.json: node id '05' is not in 0..2"


def test_bytes_that_are_not_utf8_are_an_error_naming_the_byte():
    data = LINES.replace("STATE", "0, 1").replace("TRANS", "0").encode()
    at = data.index(b'"b"')
    assert unreadable(data[:at] + b"\xff" + data[at + 1 :]) == (
        f"a.json: not a text file (byte {at} is not UTF-8)"
    )


def test_a_rank_beyond_64_bits_is_named():
    text = LINES.replace("STATE", "0, 1").replace("TRANS", "0").replace('"rank": 2', '"rank": 1e99')
    assert unreadable(text) == "a.json: node 2: 'rank' must be an integer"
    text = text.replace("1e99", str(2**63))
    assert unreadable(text) == "a.json: node 2: 'rank' must lie in -2**63..2**63-1"


def test_empty_input_is_not_json():
    assert unreadable("") == "a.json:1:1: not JSON: Expecting value"
