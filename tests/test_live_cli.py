"""Live mode's commands on bad input: one clear line and exit 2, before any robot is waited for."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from teamsynth.cli import main

DOOR = str(Path(__file__).resolve().parents[1] / "scenarios" / "door.yaml")


@pytest.mark.parametrize(
    ("args", "line"),
    [
        (
            ["robot-sim", DOOR, "--speed-of", "qaud=3"],
            "unknown agent 'qaud'; agents are: digit, quad",
        ),
        (["robot-sim", DOOR, "--speed-of", "digit=fast"], "--speed-of takes AGENT=N"),
        (["robot-sim", DOOR, "--speed-of", "digit=0"], "a speed is more than 0"),
        (["robot-sim", DOOR, "--silent", "digit"], "--silent takes AGENT=S"),
        (["run", "missing.yaml", "--live", "jsonl"], "missing.yaml: cannot read file"),
        (
            ["run", DOOR, "--live", "lcm", "--lcm-url", "nowhere://x"],
            "LCM cannot start on nowhere://x",
        ),
    ],
)
def test_bad_input_is_one_line_and_exit_2(args, line):
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 2, result.output
    errors = [x for x in result.output.splitlines() if x.startswith("error:")]
    assert len(errors) == 1 and line in errors[0], result.output


def test_run_needs_a_transport():
    result = CliRunner().invoke(main, ["run", DOOR])
    assert result.exit_code == 2
    assert "Missing option '--live'" in result.output
