"""The same campaign gives the same database on both engines: local processes, and Ray tasks
on a real local Ray cluster the test starts (offline: no dashboard, no usage reports)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from support.cli_run import run
from teamsynth.campaign.execute import LocalEngine, RayEngine
from teamsynth.campaign.run import run_campaign
from teamsynth.campaign.spec import load_campaign
from teamsynth.campaign.store import NAMES, TIMING, Store

ray = pytest.importorskip("ray", reason="the [cluster] extra (make install has it)")

SMALL = Path(__file__).resolve().parents[1] / "campaigns" / "small.yaml"
#: what the runs decided, not how long they took
COMPARED = [n for n in NAMES if n not in TIMING]


@pytest.fixture(scope="module")
def ray_cluster():
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, logging_level="ERROR")
    yield
    ray.shutdown()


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
    assert len({r["outcome"] for r in local}) >= 1
    assert all(r["ticks"] and r["syntheses"] for r in local)


def test_the_command_line_runs_a_campaign_on_ray(tmp_path: Path, ray_cluster) -> None:
    path = tmp_path / "c.yaml"
    path.write_text(
        "scenarios: {generate: {size: 7, fliers: 1, walkers: 1}}\nseeds: 2\nrun: {cycles: 1}\n"
    )
    result = run("campaign", path, "--engine", "ray", "--db", tmp_path / "c.duckdb", "--json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["ran"] == 2
