"""The README's Python examples run, and print what their comments say they print."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parent.parent / "README.md"
BLOCKS = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)


def expected_output(block: str) -> list[str]:
    """The `# …` comments of a block: on a line of their own or after a print."""
    return [m.group(1).strip() for m in re.finditer(r"#\s*(.+)$", block, flags=re.M)]


def test_the_readme_has_python_examples():
    assert BLOCKS


@pytest.mark.parametrize("block", BLOCKS, ids=lambda b: b.splitlines()[0][:40])
def test_a_readme_example_prints_what_it_says(block, monkeypatch):
    monkeypatch.chdir(README.parent)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(block, str(README), "exec"), {"__name__": "readme"})
    printed = out.getvalue()
    for line in expected_output(block):
        assert line in printed, f"README says it prints {line!r}; it printed:\n{printed}"
