"""teamsynth.io.write_atomically writes bytes too (pictures, animations): whole or not at all."""

from __future__ import annotations

import pytest

from teamsynth.errors import TeamsynthError
from teamsynth.io import write_atomically


def test_bytes_are_written_as_they_are(tmp_path):
    data = bytes(range(256)) * 3  # not text in any encoding
    write_atomically(tmp_path / "x.png", data)
    assert (tmp_path / "x.png").read_bytes() == data
    assert [p.name for p in tmp_path.iterdir()] == ["x.png"]


def test_bytes_over_a_folder_fail_with_one_error_and_leave_nothing(tmp_path):
    (tmp_path / "x.png").mkdir()
    with pytest.raises(TeamsynthError, match="cannot write file"):
        write_atomically(tmp_path / "x.png", b"\x89PNG")
    assert [p.name for p in tmp_path.iterdir()] == ["x.png"]
    assert (tmp_path / "x.png").is_dir()
