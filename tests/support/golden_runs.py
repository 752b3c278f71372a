"""`make golden`: rewrite the golden trace of every run in the registry of scenario cases
(support/scenario_cases.py) whose fresh run differs from it; tests/test_golden.py compares."""

from __future__ import annotations

import sys
from pathlib import Path

# this checkout's teamsynth, whatever else is installed (`make golden` runs from tests/)
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "src"))

from support.scenario_cases import ROOT, RUNS  # noqa: E402
from teamsynth.runtime.trace import diff, read_trace, write_trace  # noqa: E402


def main() -> None:
    """Rewrite the golden traces whose runs changed; the others stay byte for byte, so
    timings alone never show up in review."""
    for run in RUNS:
        result = run.run()
        name = run.golden_path.relative_to(ROOT)
        if run.golden_path.exists() and not diff(read_trace(run.golden_path), result.trace):
            print(f"{name}: unchanged")
            continue
        write_trace(run.golden_path, result.trace)
        print(f"{name}: written ({result.outcome.value}, {len(result.trace.ticks)} ticks)")


if __name__ == "__main__":
    main()
