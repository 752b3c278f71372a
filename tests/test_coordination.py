"""Coordination that finishes and says what happened (issue 10, point 8): each run ends in a
true outcome, for the true reason, as soon as that outcome is certain."""

from __future__ import annotations

from pathlib import Path

import pytest

from support.cli_run import assert_one_error_line, run
from teamsynth.errors import SynthesisTimeout
from teamsynth.runtime.executor import RunOptions, simulate
from teamsynth.scenario.load import load_scenario
from teamsynth.synth.result import SynthOptions

ROOT = Path(__file__).parents[1]
SCENARIOS = ROOT / "scenarios"


@pytest.mark.parametrize("coordination", ["resynthesis", "assignable"])
def test_a_synthesis_timeout_is_a_tool_failure_not_an_operator_call(coordination):
    door = load_scenario(SCENARIOS / "door.yaml")
    options = RunOptions(coordination=coordination, synth=SynthOptions(timeout=1e-9))
    with pytest.raises(SynthesisTimeout, match=r"timed out after 1e-09 s while .*controller"):
        simulate(door, options)


def test_simulate_with_a_tiny_timeout_exits_2_naming_what_timed_out():
    result = run("simulate", SCENARIOS / "door.yaml", "-q", "--timeout", "0.000001")
    assert_one_error_line(result, r"error: timed out after 1e-06 s while .*, synthesizing .*")
