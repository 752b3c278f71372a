"""Fresh runs of the scenario cases equal their golden traces (timings aside) and end as their
cases expect. `make golden` regenerates tests/golden/ after an intended change; review the diff."""

from __future__ import annotations

import pytest

from support.scenario_cases import GOLDEN, RUNS, ScenarioRun
from teamsynth.runtime.trace import diff, read_trace


@pytest.mark.parametrize("golden", RUNS, ids=lambda r: r.name)
def test_run_matches_its_golden_trace(golden: ScenarioRun):
    assert golden.golden_path.exists(), f"{golden.golden_path} is missing: run `make golden`"
    fresh = golden.run().trace
    changes = diff(read_trace(golden.golden_path), fresh, (str(golden.golden_path), "this run"))
    assert not changes, "run differs from its golden trace:\n" + "\n".join(changes[:60])


@pytest.mark.parametrize("golden", RUNS, ids=lambda r: r.name)
def test_run_ends_with_the_outcome_its_case_expects(golden: ScenarioRun):
    result = golden.run()
    assert result.outcome is golden.expected, result.message
    assert read_trace(golden.golden_path).end["outcome"] == golden.expected.value


def test_every_golden_file_belongs_to_a_run():
    assert {p.name for p in GOLDEN.glob("*.jsonl")} == {r.golden_path.name for r in RUNS}
