"""The one registry of scenario cases: each file in scenarios/ (and the test scenarios in
tests/scenarios/ that have a golden trace), the options it runs with, the outcome expected in
each coordination mode it is run in, and that run's golden trace.

The golden tests (tests/test_golden.py, and `make golden` through support/golden_runs.py),
the narratives (tests/test_runtime_narratives.py) and the checked-in specs
(tests/test_specs_fresh.py) all iterate over it; a scenario file without a case fails there.
A mode is listed only where its run is checked: each listed run has a golden trace. (Chain in
assignable mode ends in a deadlock, as the README says; it is left out for the 12 s it costs.)
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import cache
from pathlib import Path

from teamsynth.runtime.executor import Outcome, RunOptions, RunResult, simulate
from teamsynth.scenario.load import load_scenario
from teamsynth.scenario.model import Scenario

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"
TEST_SCENARIOS = ROOT / "tests" / "scenarios"
GOLDEN = ROOT / "tests" / "golden"
RESYNTHESIS, ASSIGNABLE = "resynthesis", "assignable"


@dataclass(frozen=True)
class ScenarioCase:
    name: str
    #: coordination mode -> the outcome its run ends with
    outcomes: Mapping[str, Outcome]
    options: RunOptions = field(default_factory=RunOptions)
    folder: Path = SCENARIOS

    @property
    def path(self) -> Path:
        return self.folder / f"{self.name}.yaml"

    def scenario(self) -> Scenario:
        return load_scenario(self.path)

    def runs(self) -> tuple[ScenarioRun, ...]:
        return tuple(ScenarioRun(self, mode) for mode in self.outcomes)


@dataclass(frozen=True)
class ScenarioRun:
    """One case in one coordination mode."""

    case: ScenarioCase
    mode: str

    @property
    def name(self) -> str:
        """The golden trace's name: the scenario's, with the mode unless it is the paper's."""
        return self.case.name if self.mode == RESYNTHESIS else f"{self.case.name}-{self.mode}"

    @property
    def expected(self) -> Outcome:
        return self.case.outcomes[self.mode]

    @property
    def options(self) -> RunOptions:
        return replace(self.case.options, coordination=self.mode)

    @property
    def golden_path(self) -> Path:
        return GOLDEN / f"{self.name}.jsonl"

    def run(self) -> RunResult:
        """The run (made once per process: the tests share it)."""
        return _run(self.case.path, self.options)


@cache
def _run(path: Path, options: RunOptions) -> RunResult:
    return simulate(load_scenario(path), options)


def _completes(*modes: str) -> dict[str, Outcome]:
    return {mode: Outcome.COMPLETED for mode in modes}


CASES: tuple[ScenarioCase, ...] = (
    ScenarioCase("door", _completes(RESYNTHESIS, ASSIGNABLE)),
    ScenarioCase("scouting", _completes(RESYNTHESIS, ASSIGNABLE)),
    ScenarioCase("chain", _completes(RESYNTHESIS)),
    ScenarioCase("door-flipped", _completes(RESYNTHESIS)),
    ScenarioCase("door-even", _completes(RESYNTHESIS)),
    # the case studies with Digit modelling the quadcopter through belief (issue 11)
    ScenarioCase("door-belief", _completes(RESYNTHESIS)),
    ScenarioCase("scouting-belief", _completes(RESYNTHESIS)),
    ScenarioCase("chain-belief", _completes(RESYNTHESIS)),
)
#: teammates that avoid each other (issue 11): deadlock resolution, and a true deadlock
TEST_CASES: tuple[ScenarioCase, ...] = (
    ScenarioCase("two_fliers", _completes(RESYNTHESIS), folder=TEST_SCENARIOS),
    ScenarioCase("corridor_bay", _completes(RESYNTHESIS), folder=TEST_SCENARIOS),
    ScenarioCase("doorway", _completes(RESYNTHESIS), folder=TEST_SCENARIOS),
    ScenarioCase("doorway_three", _completes(RESYNTHESIS), folder=TEST_SCENARIOS),
    ScenarioCase("corridor", {RESYNTHESIS: Outcome.DEADLOCK}, folder=TEST_SCENARIOS),
    # three agents that all avoid each other: walkers at a doorway, fliers in an open room
    ScenarioCase("three_walkers", _completes(RESYNTHESIS), folder=TEST_SCENARIOS),
    ScenarioCase("three_fliers", _completes(RESYNTHESIS), folder=TEST_SCENARIOS),
    # two Digits (heading motion) crossing at a doorway between 5x5 rooms
    ScenarioCase("doorway_digits", _completes(RESYNTHESIS), folder=TEST_SCENARIOS),
    # between 3x3 rooms: one held still while the other passes it (deadlock_hold.py)
    ScenarioCase("doorway_digits_small", _completes(RESYNTHESIS), folder=TEST_SCENARIOS),
    # through belief: a walker and a low flier crossing at a doorway; two walkers believing
    # each other, a flier, a door and an uncertain region
    ScenarioCase("doorway_belief", _completes(RESYNTHESIS), folder=TEST_SCENARIOS),
    ScenarioCase("three_belief", _completes(RESYNTHESIS), folder=TEST_SCENARIOS),
)
RUNS: tuple[ScenarioRun, ...] = tuple(run for case in CASES + TEST_CASES for run in case.runs())


def scenario_run(name: str) -> ScenarioRun:
    """The run whose golden trace is `name` ("door", "door-assignable", …)."""
    return next(r for r in RUNS if r.name == name)


if len({r.name for r in RUNS}) != len(RUNS):
    raise ValueError("scenario cases must have one run per name")
