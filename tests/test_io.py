"""Atomic writes: all of a file or none of it, with the mode a plain open() would give."""

from __future__ import annotations

import os

import pytest

from teamsynth.errors import TeamsynthError
from teamsynth.io import write_atomically


def test_written_file_has_the_umask_mode_not_mkstemps_private_one(tmp_path):
    old = os.umask(0o022)
    try:
        write_atomically(tmp_path / "out.txt", "hello\n")
    finally:
        os.umask(old)
    assert (tmp_path / "out.txt").read_text() == "hello\n"
    assert (tmp_path / "out.txt").stat().st_mode & 0o777 == 0o644


def test_a_failed_write_leaves_neither_the_file_nor_a_temporary(tmp_path):
    with pytest.raises(TypeError):
        write_atomically(tmp_path / "out.txt", 42)  # type: ignore[arg-type]
    assert list(tmp_path.iterdir()) == []


def test_an_unwritable_place_is_a_located_error(tmp_path):
    (tmp_path / "file").write_text("")
    with pytest.raises(TeamsynthError, match="cannot write file") as e:
        write_atomically(tmp_path / "file" / "out.txt", "x")
    assert str(tmp_path / "file" / "out.txt") in str(e.value)
