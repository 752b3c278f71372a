"""The golden runs: each case study (and each in assignable mode where that mode works) with
the options its golden trace in tests/golden/ was made with. `make golden` runs this file to
regenerate them; tests/test_golden.py compares fresh runs with them."""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
GOLDEN = ROOT / "tests" / "golden"
sys.path.insert(0, str(ROOT / "src"))

from teamsynth.runtime.executor import RunOptions, RunResult, simulate  # noqa: E402
from teamsynth.runtime.trace import diff, read_trace, write_trace  # noqa: E402
from teamsynth.scenario.load import load_scenario  # noqa: E402


@dataclass(frozen=True)
class GoldenRun:
    name: str
    scenario: str
    options: RunOptions = field(default_factory=RunOptions)

    @property
    def path(self) -> Path:
        return GOLDEN / f"{self.name}.jsonl"

    def run(self) -> RunResult:
        """The run (made once per process: the tests share it)."""
        return _run(self.scenario, self.options)


@cache
def _run(scenario: str, options: RunOptions) -> RunResult:
    return simulate(load_scenario(ROOT / "scenarios" / f"{scenario}.yaml"), options)


def golden(name: str) -> GoldenRun:
    return next(r for r in RUNS if r.name == name)


RUNS = (
    *(GoldenRun(n, n) for n in ("door", "scouting", "chain", "door-flipped", "door-even")),
    *(
        GoldenRun(f"{n}-assignable", n, RunOptions(coordination="assignable"))
        for n in ("door", "scouting")
    ),
)


def main() -> None:
    """Rewrite the golden traces whose runs changed; the others stay byte for byte, so
    timings alone never show up in review."""
    for run in RUNS:
        result = run.run()
        name = run.path.relative_to(ROOT)
        if run.path.exists() and not diff(read_trace(run.path), result.trace):
            print(f"{name}: unchanged")
            continue
        write_trace(run.path, result.trace)
        print(f"{name}: written ({result.outcome.value}, {len(result.trace.ticks)} ticks)")


if __name__ == "__main__":
    main()
