"""Fresh runs of the case studies equal their golden traces (timings aside).
`make golden` regenerates tests/golden/ after an intended change; review the diff."""

from __future__ import annotations

import pytest

from support.golden_runs import RUNS, GoldenRun
from teamsynth.runtime.trace import diff, read_trace


@pytest.mark.parametrize("golden", RUNS, ids=lambda g: g.name)
def test_run_matches_its_golden_trace(golden: GoldenRun):
    assert golden.path.exists(), f"{golden.path} is missing: run `make golden`"
    fresh = golden.run().trace
    changes = diff(read_trace(golden.path), fresh, (str(golden.path), "this run"))
    assert not changes, "run differs from its golden trace:\n" + "\n".join(changes[:60])


def test_every_golden_file_belongs_to_a_run():
    names = {g.path.name for g in RUNS}
    on_disk = {p.name for p in RUNS[0].path.parent.glob("*.jsonl")}
    assert on_disk == names
