"""The "campaign" part of `make bench`: a campaign of generated 15x15 scenarios (issue 14) on
this machine's cores, as `teamsynth campaign` runs it, with runs per minute and where the
time goes.

Each run is a fresh worker process (teamsynth.campaign.execute.run_task). The split is of
the runs' wall time, summed over runs: synthesis (the trace's synthesis times), simulation
(the rest of the run: the executor's ticks and the coordination layer), set-up (generating
and checking the scenario) and overhead (the process: a fork of the fork server, or with
--spawn a fresh interpreter's start-up and imports, measured as the run's wall time outside
the worker's own clock). The campaign's database is
build/bench/campaign.duckdb, made afresh each time.

    .venv/bin/python bench/campaign_bench.py --runs 40 --jobs 2
"""

from __future__ import annotations

import argparse
import json
import os
import time
from collections.abc import Callable
from pathlib import Path

from teamsynth.campaign.execute import FAILED, LocalEngine
from teamsynth.campaign.run import run_campaign
from teamsynth.campaign.spec import parse_campaign
from teamsynth.campaign.store import Store
from teamsynth.io import write_atomically

BENCH = Path(__file__).resolve().parent
OUT = BENCH.parent / "build" / "bench"

CAMPAIGN = """\
name: bench-15x15
scenarios:
  generate: {{size: 15, rooms: 2x2, fliers: 2, walkers: 2}}
seeds: {runs}
run: {{cycles: 1, max_ticks: 2000}}
limits: {{cpu_s: 120, wall_s: 300, memory_mib: 2048}}
"""


def measure(
    runs: int, jobs: int, out_dir: Path, say: Callable[[str], None], fork: bool = True
) -> dict:
    """Run the campaign (`runs` seeds) with `jobs` at a time; its figures."""
    db = out_dir / f"campaign{'' if fork else '-spawn'}.duckdb"
    db.unlink(missing_ok=True)
    campaign = parse_campaign(CAMPAIGN.format(runs=runs), "bench-15x15.yaml")
    done = [0]

    def record(r: dict) -> None:
        done[0] += 1
        if done[0] % 20 == 0 or done[0] == runs:
            say(f"    campaign: {done[0]}/{runs} runs")

    start = time.monotonic()
    with Store(db) as store:
        tally = run_campaign(campaign, store, LocalEngine(jobs, fork), on_record=record)
        elapsed = time.monotonic() - start
        (wall, synthesis, setup, run, cpu), = store.query(
            "SELECT sum(wall_s), sum(coalesce(synthesis_s, 0)), sum(coalesce(setup_s, 0)), "
            "sum(coalesce(run_s, 0)), sum(cpu_s) FROM runs"
        )  # fmt: skip
        outcomes = dict(store.query("SELECT outcome, count(*) FROM runs GROUP BY outcome"))
    wall = wall or 0.0
    simulation = (run or 0.0) - (setup or 0.0) - (synthesis or 0.0)
    overhead = wall - (run or 0.0)

    def share(part: float | None) -> float | None:
        return (part or 0.0) / wall if wall else None

    return {
        "runs": tally.ran,
        "failed": tally.failed,
        "jobs": jobs,
        "start": "fork" if fork else "spawn",
        "elapsed_s": elapsed,
        "runs_per_minute": 60 * tally.ran / elapsed if elapsed else None,
        "outcomes": outcomes,
        "run_wall_s": wall,
        # how much of the jobs' time went on runs: the rest is the campaign's own (starting
        # the fork servers, storing records, waiting on a slow last run)
        "busy": wall / (elapsed * jobs) if elapsed else None,
        "run_cpu_s": cpu,
        "split": {
            "synthesis": share(synthesis),
            "simulation": share(simulation),
            "setup": share(setup),
            "overhead": share(overhead),
        },
        "load_average": os.getloadavg()[0],
        "db": str(db),
    }


OVERHEAD = {"fork": "forking, waiting, reporting", "spawn": "interpreter start-up, imports"}


def lines(m: dict) -> list[str]:
    split = {k: v or 0.0 for k, v in m["split"].items()}
    outcomes = ", ".join(f"{n} {o}" for o, n in sorted(m["outcomes"].items(), key=lambda x: -x[1]))
    failed = sum(n for o, n in m["outcomes"].items() if o in FAILED)
    return [
        f"campaign ({m['start']}): {m['runs']} generated 15x15 runs (2 fliers, 2 walkers) on "
        f"{m['jobs']} jobs in {m['elapsed_s']:.0f} s: {m['runs_per_minute']:.1f} runs per minute "
        f"(load average {m['load_average']:.1f}); outcomes: {outcomes}; {failed} failed",
        f"campaign time, of the runs' wall time: synthesis {100 * split['synthesis']:.0f}%, "
        f"simulation {100 * split['simulation']:.0f}%, scenario set-up "
        f"{100 * split['setup']:.0f}%, process overhead ({OVERHEAD[m['start']]}) "
        f"{100 * split['overhead']:.0f}%; the jobs spent {100 * (m['busy'] or 0):.0f}% of the "
        "campaign's time in runs (the rest: starting fork servers, storing records, the tail)",
    ]


#: runs of the campaign part of `make bench` (the issue's 200), and of `make bench-quick`
RUNS, QUICK_RUNS = 200, 20


def bench_part(quick: bool, out_dir: Path, say: Callable[[str], None]) -> dict:
    """bench/run.py's campaign part: the campaign on every core, its figures also written to
    OUT-DIR/campaign[-quick].json; its summary lines under "lines"."""
    runs = QUICK_RUNS if quick else RUNS
    jobs = os.cpu_count() or 1
    say(f"campaign: {runs} generated 15x15 runs on {jobs} jobs")
    m = measure(runs, jobs, out_dir, say)
    m["lines"] = lines(m)
    name = f"campaign{'-quick' if quick else ''}.json"
    write_atomically(out_dir / name, json.dumps(m, indent=2) + "\n")
    return m


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=200)
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--out-dir", type=Path, default=OUT)
    p.add_argument("--spawn", action="store_true", help="a fresh interpreter per run")
    args = p.parse_args(argv)
    m = measure(args.runs, args.jobs, args.out_dir, print, fork=not args.spawn)
    name = f"campaign{'-spawn' if args.spawn else ''}.json"
    write_atomically(args.out_dir / name, json.dumps(m, indent=2) + "\n")
    for line in lines(m):
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
