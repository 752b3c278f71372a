"""`teamsynth campaign`: every run in its own limited process, recorded in the campaign's
DuckDB file whatever its outcome; a rerun skips what is done; `campaign report` summarises."""

from __future__ import annotations

import json
import signal
import sys
import time
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

import duckdb
import pytest

from support.cli_run import assert_one_error_line, run
from teamsynth.campaign.child import fork_child, run_child
from teamsynth.campaign.execute import FAILED, LocalEngine, run_task
from teamsynth.campaign.forkserver import ForkServer
from teamsynth.campaign.run import pending, run_campaign
from teamsynth.campaign.spec import parse_campaign
from teamsynth.campaign.store import NAMES, TIMING, Store
from teamsynth.campaign.tasks import Task, campaign_tasks
from teamsynth.campaign.worker import run as run_in_process
from teamsynth.campaign.worker import scenario_of
from teamsynth.scenario.model import Sight

ROOT = Path(__file__).resolve().parents[1]
OUTCOMES = {"completed", "operator needed", "deadlock", "livelock", "tick limit", *FAILED}

TINY = """\
name: tiny
scenarios:
  generate: {size: 7, fliers: 1, walkers: 1}
seeds: 2
run: {cycles: 1, assign: [nearest, first], max_ticks: 300}
limits: {cpu_s: 60, wall_s: LIMIT}
"""


def _campaign(tmp_path: Path, text: str = TINY, limit: float = 120) -> Path:
    path = tmp_path / "c.yaml"
    path.write_text(text.replace("LIMIT", str(limit)))
    return path


def test_every_run_is_recorded_and_a_rerun_skips_them(tmp_path: Path) -> None:
    path, db = _campaign(tmp_path), tmp_path / "c.duckdb"
    first = run("campaign", path, "--db", db, "--jobs", 2, "--json")
    assert first.exit_code == 0, first.output
    assert json.loads(first.stdout) == {"db": str(db), "total": 4, "skipped": 0, "ran": 4,
                                        "failed": 0}  # fmt: skip
    with Store(db, read_only=True) as store:
        rows = store.rows()
    assert len(rows) == 4
    for r in rows:
        assert r["outcome"] in OUTCOMES and r["reason"]
        assert (r["rows"], r["cols"], r["fliers"], r["walkers"]) == (7, 7, 1, 1)
        assert r["gen_seed"] in (0, 1) and r["set_assign"] in ("nearest", "first")
        assert r["ticks"] > 0 and r["syntheses"] == len(r["synthesis_times"]) > 0
        assert len(r["first_synthesis_times"]) == r["agents"] == 2
        assert len(r["resynthesis_times"]) == r["syntheses"] - 2
        assert len(r["helpers"]) <= r["help_requests"] and r["discovered"] >= r["resolved"]
        assert r["wall_s"] > r["run_s"] > 0 and r["cpu_s"] > 0
    again = run("campaign", "run", path, "--db", db, "--json")
    assert json.loads(again.stdout)["skipped"] == 4 and json.loads(again.stdout)["ran"] == 0


def test_a_run_past_its_wall_time_is_a_timeout_and_retry_failed_runs_it_again(
    tmp_path: Path,
) -> None:
    db = tmp_path / "c.duckdb"
    # 0.05 s is less than a Python interpreter takes to start: every run is killed
    timed_out = run("campaign", _campaign(tmp_path, limit=0.05), "--db", db, "-q", "--spawn")
    assert timed_out.exit_code == 0, timed_out.output
    with Store(db, read_only=True) as store:
        rows = store.rows()
    assert [r["outcome"] for r in rows] == ["timeout"] * 4
    assert {r["reason"] for r in rows} == {"wall time limit of 0.05 s"}
    path = _campaign(tmp_path)  # the same runs, with time enough
    assert json.loads(run("campaign", path, "--db", db, "--json").stdout)["ran"] == 0
    retried = json.loads(run("campaign", path, "--db", db, "--json", "--retry-failed").stdout)
    assert retried["ran"] == 4 and retried["failed"] == 0
    with Store(db, read_only=True) as store:
        assert "timeout" not in {r["outcome"] for r in store.rows()}


def test_a_child_past_its_cpu_time_is_stopped_by_the_kernel() -> None:
    child = run_child([sys.executable, "-c", "while True: pass"], 30, cpu_limit_s=1)
    assert child.out_of_cpu and not child.killed
    assert child.exit_code == -signal.SIGXCPU, "the soft limit's signal, not the hard kill"


def _spin() -> None:
    while True:
        pass


def test_a_fork_is_limited_and_measured_as_a_fresh_process_is() -> None:
    spun = fork_child(_spin, 30, cpu_limit_s=1)
    assert spun.out_of_cpu and spun.exit_code == -signal.SIGXCPU
    slept = fork_child(lambda: time.sleep(30), 0.3)
    assert slept.killed and not slept.out_of_cpu
    said = fork_child(lambda: print("hello"), 30)
    assert (said.exit_code, said.stdout) == (0, "hello\n")
    failed = fork_child(lambda: 1 / 0, 30)
    assert failed.exit_code == 1 and "ZeroDivisionError" in failed.tail()


def test_a_fork_of_the_fork_server_records_what_a_fresh_interpreter_does() -> None:
    tasks = campaign_tasks(parse_campaign(TINY.replace("LIMIT", "120"), "tiny.yaml"))
    server = ForkServer()
    try:
        forked = [run_task(t, server) for t in tasks[:2]]
    finally:
        server.close()
    for task, there in zip(tasks, forked, strict=False):
        here = run_task(task)
        assert {k: v for k, v in there.items() if k not in TIMING} == {
            k: v for k, v in here.items() if k not in TIMING
        }


def test_a_scenario_that_fails_is_recorded_with_its_reason_and_the_others_still_run(
    tmp_path: Path,
) -> None:
    door = (ROOT / "scenarios" / "door.yaml").read_text()
    (tmp_path / "bad.yaml").write_text(door.replace("start: 14", "start: 0"))
    text = TINY.replace("scenarios:\n", "scenarios:\n  files: [bad.yaml]\n")
    db = tmp_path / "c.duckdb"
    result = run("campaign", _campaign(tmp_path, text), "--db", db, "--json")
    assert json.loads(result.stdout) == {"db": str(db), "total": 6, "skipped": 0, "ran": 6,
                                         "failed": 2}  # fmt: skip
    with Store(db, read_only=True) as store:
        bad = [r for r in store.rows() if r["file"]]
        good = [r for r in store.rows() if not r["file"]]
    assert [r["outcome"] for r in bad] == ["error", "error"]
    assert all(r["reason"].endswith("bad.yaml:22:12: agent 'quad' start 0 [0, 0] is a wall")
               for r in bad)  # fmt: skip
    assert all(r["outcome"] not in FAILED for r in good)


def test_a_run_past_its_cpu_time_is_a_timeout_saying_so() -> None:
    """The assignable spec of a 25x25 Digit takes far more than a second of CPU (README)."""
    text = """\
scenarios: {generate: {size: 25, fliers: 1, walkers: 1}}
run: {coordination: assignable}
limits: {cpu_s: 1}
"""
    server = ForkServer()
    try:
        record = run_task(campaign_tasks(parse_campaign(text, "slow.yaml"))[0], server)
    finally:
        server.close()
    assert (record["outcome"], record["reason"]) == ("timeout", "CPU time limit of 1 s")


def test_a_run_over_its_memory_limit_is_recorded_as_such() -> None:
    text = """\
scenarios: {generate: {size: 101, open: true, fliers: 1, walkers: 1}}
limits: {memory_mib: 64}
"""
    record = run_task(campaign_tasks(parse_campaign(text, "big.yaml"))[0])
    assert record["outcome"] == "memory limit" and not record["success"]
    assert record["reason"].startswith("memory limit of 64 MiB reached while ")


class _Interrupted:
    """An engine whose user presses Ctrl-C after `after` runs."""

    name = "interrupted"

    def __init__(self, after: int):
        self.after = after

    def records(self, tasks: Iterable[Task]) -> Iterator[dict[str, Any]]:
        server = ForkServer()
        try:
            for i, task in enumerate(tasks):
                if i == self.after:
                    raise KeyboardInterrupt
                yield run_task(task, server)
        finally:
            server.close()


def test_an_interrupted_campaign_keeps_the_runs_it_finished(tmp_path: Path) -> None:
    campaign = parse_campaign(TINY.replace("LIMIT", "120"), "tiny.yaml")
    with Store(tmp_path / "c.duckdb") as store:
        with pytest.raises(KeyboardInterrupt):
            run_campaign(campaign, store, _Interrupted(after=3))
        assert len(store.rows()) == 3
        assert len(pending(campaign, store)) == 1
        tally = run_campaign(campaign, store, LocalEngine(1))
    assert (tally.skipped, tally.ran) == (3, 1)


def test_a_worker_process_records_what_the_same_run_in_process_does(tmp_path: Path) -> None:
    task = campaign_tasks(parse_campaign(TINY.replace("LIMIT", "120"), "tiny.yaml"))[1]
    there, here = run_task(task), run_in_process(task)
    for key, value in here.items():
        if key not in TIMING:
            assert there[key] == value, key


def test_the_run_s_teammate_model_is_every_agent_s(tmp_path: Path) -> None:
    text = TINY.replace("LIMIT", "120").replace("run: {", "run: {others: observe, ")
    task = campaign_tasks(parse_campaign(text, "tiny.yaml"))[0]
    s = scenario_of(task)
    assert all(a.model_of(b.name).sight is Sight.OBSERVE
               for a in s.agents for b in s.agents if a is not b)  # fmt: skip


def test_the_report_summarises_the_database_and_draws_and_exports_it(tmp_path: Path) -> None:
    db = tmp_path / "c.duckdb"
    assert run("campaign", _campaign(tmp_path), "--db", db, "-q").exit_code == 0
    picture, parquet = tmp_path / "out" / "c.png", tmp_path / "out" / "runs.parquet"
    shown = run("campaign", "report", db, "--plot", picture, "--parquet", parquet)
    assert shown.exit_code == 0, shown.output
    assert "7x7" in shown.stdout and "1f 1w" in shown.stdout and "outcomes" in shown.stdout
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    exported = duckdb.connect().execute(f"SELECT * FROM '{parquet}' ORDER BY run_id")
    assert [d[0] for d in exported.description] == list(NAMES)
    with Store(db, read_only=True) as store:
        assert exported.fetchall() == store.query("SELECT * FROM runs ORDER BY run_id")
        outcomes = dict(store.query("SELECT outcome, count(*) FROM runs GROUP BY outcome"))
        succeeded = store.query("SELECT count(*) FROM runs WHERE success")[0][0]
    summary = json.loads(run("campaign", "report", db, "--json").stdout)
    assert summary["outcomes"] == outcomes and summary["runs"] == 4
    assert summary["groups"][0]["succeeded"] == succeeded
    by_rule = json.loads(run("campaign", "report", db, "--json", "--by", "set_assign").stdout)
    assert [(g["set_assign"], g["runs"]) for g in by_rule["groups"]] == [("first", 2),
                                                                        ("nearest", 2)]  # fmt: skip
    unknown = r"error: --by: unknown column 'colour'; columns are: run_id, .*"
    assert_one_error_line(run("campaign", "report", db, "--by", "colour"), unknown)


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (["report", "nowhere.duckdb"], r"error: nowhere\.duckdb: no such campaign database"),
        (
            ["CAMPAIGN", "--address", "ray://x:1"],
            r"error: --address names a Ray cluster; give it with --engine ray",
        ),
        (["CAMPAIGN", "--jobs", "0"], r"error: --jobs must be at least 1, got 0"),
        (["nowhere.yaml"], r"error: nowhere\.yaml: cannot read file: No such file or directory"),
    ],
)
def test_bad_command_lines_are_one_error_line(tmp_path: Path, args: list, pattern: str) -> None:
    path = _campaign(tmp_path)
    args = [path if a == "CAMPAIGN" else a for a in args]
    assert_one_error_line(run("campaign", *args, "--db" if args[0] != "report" else "-q",
                              *([tmp_path / "c.duckdb"] if args[0] != "report" else [])),
                          pattern)  # fmt: skip


def test_the_ray_engine_without_ray_installed_is_one_error_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray: ImportError
    result = run("campaign", _campaign(tmp_path), "--engine", "ray", "--db", tmp_path / "c.db")
    assert_one_error_line(
        result, r"error: --engine ray needs Ray: pip install 'teamsynth\[cluster\]'"
    )


def test_a_file_that_is_not_a_campaign_database_is_refused(tmp_path: Path) -> None:
    other = tmp_path / "other.duckdb"
    duckdb.connect(str(other)).execute("CREATE TABLE t (x INTEGER)").close()
    assert_one_error_line(
        run("campaign", "report", other), r"error: .*other\.duckdb: not a campaign database .*"
    )
