"""Campaign engines: one contract every engine is held to (`EngineContract`, subclassed for
local processes and for Ray tasks on a real local Ray cluster the test starts, offline: no
dashboard, no usage reports), and the same campaign giving the same database on both."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from support.cli_run import run
from teamsynth.campaign.execute import Engine, LocalEngine, RayEngine
from teamsynth.campaign.run import run_campaign
from teamsynth.campaign.spec import load_campaign, parse_campaign
from teamsynth.campaign.store import NAMES, TIMING, Store
from teamsynth.campaign.tasks import campaign_tasks

if os.environ.get("TEAMSYNTH_RAY_TESTS") == "required":  # .ci/run: a missing Ray fails
    import ray
else:
    ray = pytest.importorskip("ray", reason="the [cluster] extra (make install has it)")

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "campaigns" / "small.yaml"
#: what the runs decided, not how long they took
COMPARED = [n for n in NAMES if n not in TIMING]


@pytest.fixture(scope="module")
def ray_cluster():
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, logging_level="ERROR")
    yield
    ray.shutdown()


def _tasks(tmp_path: Path, text: str) -> list:
    path = tmp_path / "c.yaml"
    path.write_text(text)
    return campaign_tasks(load_campaign(path))


class EngineContract:
    """What every engine does, whichever machine the runs are on."""

    def engine(self) -> Engine:
        raise NotImplementedError

    def test_one_record_per_task_whatever_the_order_they_end_in(self, tmp_path: Path) -> None:
        tasks = _tasks(tmp_path, "scenarios: {generate: {size: [7, 9], fliers: 1, walkers: 1}}\n"
                                 "run: {cycles: 1}\n")  # fmt: skip
        records = list(self.engine().records(tasks))
        assert sorted(r["run_id"] for r in records) == sorted(t.run_id for t in tasks)
        assert all(r["outcome"] == "completed" and r["success"] for r in records)

    def test_a_failing_run_is_a_record_too(self, tmp_path: Path) -> None:
        (tmp_path / "broken.yaml").write_text("grid: {map: '#'}\n")
        tasks = _tasks(tmp_path, "scenarios: {files: [broken.yaml]}\n")
        (record,) = self.engine().records(tasks)
        assert record["outcome"] == "error" and "broken.yaml" in record["reason"]

    def test_no_tasks_no_records(self) -> None:
        assert list(self.engine().records([])) == []


class TestLocalEngine(EngineContract):
    def engine(self) -> Engine:
        return LocalEngine(2)


class TestLocalEngineInFreshInterpreters(EngineContract):
    def engine(self) -> Engine:
        return LocalEngine(2, fork=False)


@pytest.mark.usefixtures("ray_cluster")
class TestRayEngine(EngineContract):
    def engine(self) -> Engine:
        return RayEngine(2)


def test_local_and_ray_engines_record_the_same_runs(tmp_path: Path, ray_cluster) -> None:
    campaign = load_campaign(SMALL)
    tallies, runs = [], []
    for name, engine in (("local", LocalEngine(2)), ("ray", RayEngine(2))):
        with Store(tmp_path / f"{name}.duckdb") as store:
            tallies.append(run_campaign(campaign, store, engine))
            runs.append(store.rows(COMPARED))
    assert tallies[0] == tallies[1] and tallies[0].ran >= 20 and tallies[0].failed == 0
    local, on_ray = runs
    assert [r["run_id"] for r in local] == [r["run_id"] for r in on_ray]
    for here, there in zip(local, on_ray, strict=True):
        assert here == there, here["run_id"]
    assert all(r["ticks"] and r["syntheses"] for r in local)


def test_the_command_line_runs_a_campaign_on_ray(tmp_path: Path, ray_cluster) -> None:
    path = tmp_path / "c.yaml"
    path.write_text(
        "scenarios: {generate: {size: 7, fliers: 1, walkers: 1}}\nseeds: 2\nrun: {cycles: 1}\n"
    )
    result = run("campaign", path, "--engine", "ray", "--db", tmp_path / "c.duckdb", "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["ran"] == 2


def test_a_campaign_s_tasks_are_plain_data_that_name_their_scenario_not_a_model() -> None:
    """What crosses to a worker (a Ray node too): JSON of parameters or a file name."""
    text = "scenarios: {generate: {size: 7}}\n"
    (task,) = campaign_tasks(parse_campaign(text, "c.yaml"))
    assert set(json.loads(task.to_json())["scenario"]) == {"family"}
