"""The infix parser's LALR tables, kept in the user's cache folder between processes."""

from __future__ import annotations

import os

import pytest
from lark import Lark

from teamsynth.slugs import parser_tables
from teamsynth.slugs.infix import GRAMMAR, _Lexer
from teamsynth.slugs.parser_tables import cached_lalr

OPTIONS = dict(lexer=_Lexer, maybe_placeholders=False)
LINE = "cell = 14 -> (cell' = 15 | !moving)"


@pytest.fixture
def cache_home(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    return tmp_path / "teamsynth"


class _NotWorkedOut(Lark):
    """A Lark that may only be loaded: working out tables again fails the test."""

    def __init__(self, *args, **kwargs):
        raise AssertionError("the tables were worked out again instead of loaded")


def test_tables_worked_out_once_are_loaded_by_the_next_parser(cache_home, monkeypatch):
    first = cached_lalr(GRAMMAR, "infix", **OPTIONS)
    saved = cache_home / "infix.lark"
    assert saved.exists() and os.stat(saved).st_mode & 0o077 == 0  # the user's alone
    monkeypatch.setattr(parser_tables, "Lark", _NotWorkedOut)
    second = cached_lalr(GRAMMAR, "infix", **OPTIONS)
    assert second.parse(LINE) == first.parse(LINE)
    assert [p.name for p in cache_home.iterdir()] == ["infix.lark"]  # no temporary left


def test_another_grammar_works_its_tables_out_anew(cache_home):
    cached_lalr(GRAMMAR, "infix", **OPTIONS)
    other = GRAMMAR.replace("?conj: until | conj AND until -> conj", "?conj: until")
    parser = cached_lalr(other, "infix", **OPTIONS)
    with pytest.raises(Exception, match="AND"):
        parser.parse("a & b")  # the other grammar's parser, not the saved one
    # and the file now holds the other grammar's tables
    assert cached_lalr(other, "infix", **OPTIONS).parse("a") is not None


@pytest.mark.parametrize("content", [b"", b"not a key\n", b"garbage"])
def test_a_damaged_file_is_replaced_and_the_parser_still_parses(cache_home, content):
    reference = Lark(GRAMMAR, parser="lalr", **OPTIONS).parse(LINE)
    cache_home.mkdir(parents=True)
    (cache_home / "infix.lark").write_bytes(content)
    assert cached_lalr(GRAMMAR, "infix", **OPTIONS).parse(LINE) == reference
    key = (cache_home / "infix.lark").read_bytes().split(b"\n", 1)[0]
    assert len(key) == 64  # a sha256, the tables saved again


def test_a_cache_folder_that_cannot_be_made_costs_only_the_time(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("a file where the cache folder's parent should be")
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))
    reference = Lark(GRAMMAR, parser="lalr", **OPTIONS).parse(LINE)
    assert cached_lalr(GRAMMAR, "infix", **OPTIONS).parse(LINE) == reference
