"""JSON automata in SLUGS's schema: write → read round trips, SLUGS's own layout, bad files."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from teamsynth.errors import AutomatonFormatError
from teamsynth.slugs.automaton import (
    Automaton,
    AutomatonNode,
    automaton_from_json,
    automaton_to_json,
    read_automaton,
    write_automaton,
)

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
