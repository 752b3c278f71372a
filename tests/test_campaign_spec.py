"""A campaign file: its variations multiply into runs with stable ids, and every mistake in it
is one `file:line:col: what is wrong` line, as a scenario's are."""

from __future__ import annotations

from pathlib import Path

import pytest

from support.cli_run import assert_one_error_line, run
from teamsynth.campaign.spec import RUN_DEFAULTS, Limits, load_campaign, parse_campaign
from teamsynth.campaign.tasks import Task, campaign_tasks
from teamsynth.errors import ScenarioError

ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "campaigns" / "small.yaml"

FAMILY = """\
name: grid
scenarios:
  generate:
    size: [7, 9x13]
    fliers: [1, 2]
    walkers: 1
    doors: 1
seeds: [4, 5]
repetitions: 2
run:
  coordination: [resynthesis, assignable]
  others: observe
  cycles: 1
limits: {cpu_s: 5, wall_s: 10.5, memory_mib: 512}
"""


def test_every_combination_of_the_variations_is_a_run() -> None:
    c = parse_campaign(FAMILY, "grid.yaml")
    assert len(c.families) == 2 * 2 * 2  # sizes x fliers x seeds
    assert {(f.rows, f.cols) for f in c.families} == {(7, 7), (9, 13)}
    assert {f.seed for f in c.families} == {4, 5}
    assert all(f.doors == 1 and f.walkers == 1 for f in c.families)
    assert [s["coordination"] for s in c.settings] == ["resynthesis", "assignable"]
    assert all(s["others"] == "observe" and s["cycles"] == 1 for s in c.settings)
    assert c.settings[0]["deadlock_ticks"] == RUN_DEFAULTS["deadlock_ticks"]
    assert c.limits == Limits(cpu_s=5, wall_s=10.5, memory_mib=512)
    tasks = campaign_tasks(c)
    assert len(tasks) == 8 * 2 * 2  # scenarios x settings x repetitions
    assert len({t.run_id for t in tasks}) == len(tasks)


def test_run_ids_are_stable_and_name_only_what_decides_the_run() -> None:
    ids = [t.run_id for t in campaign_tasks(parse_campaign(FAMILY, "grid.yaml"))]
    assert ids == [t.run_id for t in campaign_tasks(parse_campaign(FAMILY, "other.yaml"))]
    renamed = FAMILY.replace("name: grid", "name: renamed").replace("cpu_s: 5", "cpu_s: 50")
    assert ids == [t.run_id for t in campaign_tasks(parse_campaign(renamed, "grid.yaml"))]
    changed = FAMILY.replace("doors: 1", "doors: 2")
    assert not set(ids) & {t.run_id for t in campaign_tasks(parse_campaign(changed, "g.yaml"))}


def test_a_task_goes_to_a_worker_and_back_as_json() -> None:
    task = campaign_tasks(parse_campaign(FAMILY, "grid.yaml"))[3]
    assert Task.from_json(task.to_json()) == task


def test_scenario_files_are_relative_to_the_campaign_and_named_by_their_text(
    tmp_path: Path,
) -> None:
    (tmp_path / "maps").mkdir()
    door = (ROOT / "scenarios" / "door.yaml").read_text()
    (tmp_path / "maps" / "door.yaml").write_text(door)
    path = tmp_path / "c.yaml"
    path.write_text("scenarios:\n  files: [maps/door.yaml]\nrun: {assign: [nearest, first]}\n")
    c = load_campaign(path)
    assert c.name == "c" and c.files == ((tmp_path / "maps" / "door.yaml").resolve(),)
    before = [t.run_id for t in campaign_tasks(c)]
    assert len(before) == 2
    (tmp_path / "maps" / "door.yaml").write_text(door + "# edited\n")
    assert not set(before) & {t.run_id for t in campaign_tasks(c)}, "a changed file: new runs"


def test_the_example_campaign_has_at_least_twenty_runs() -> None:
    assert len(campaign_tasks(load_campaign(SMALL))) >= 20


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        ("", "1:1", "empty campaign; expected a mapping with keys: name, scenarios, .*"),
        ("name: x\n", "1:1", "campaign has no 'scenarios'"),
        (
            "scenarios: {generate: {size: 7}}\nrun: {cycle: 2}\n",
            "2:7",
            r"unknown key 'cycle' in run \(did you mean 'cycles'\?\); keys are: .*",
        ),
        (
            "scenarios: {generate: {size: 7}}\nrun:\n  assign: [nearest, closest]\n",
            "3:21",
            "unknown assign 'closest' for the campaign; assign settings are: nearest, first",
        ),
        ("scenarios: {generate: {size: [7, 7]}}\n", "1:34", "size lists int 7 twice"),
        ("scenarios: {generate: {size: []}}\n", "1:30", "size lists no values; give one or more"),
        (
            "scenarios: {generate: {size: 7by9}}\n",
            "1:30",
            "size must be N or ROWSxCOLS, e.g. 9 or 7x13, not '7by9'",
        ),
        (
            "scenarios: {generate: {size: 7, fliers: -1}}\n",
            "1:41",
            "fliers must be at least 0, not -1",
        ),
        (
            "scenarios: {generate: {size: 5}}\n",
            "1:23",
            "scenarios generate: gen_5x5_2x2rooms_2f2w_s0: a 5x5 grid is too small .*",
        ),
        ("scenarios: {files: [nowhere.yaml]}\n", "1:21", "scenario file nowhere.yaml not found .*"),
        ("scenarios: {}\n", "1:12", "scenarios names none; give generate, files or both"),
        (
            "scenarios: {generate: {size: 7}}\nseeds: 0\n",
            "2:8",
            r"seeds \(a count\) must be at least 1, not 0",
        ),
        (
            "scenarios: {generate: {size: 7}}\nlimits: {wall_s: -3}\n",
            "2:18",
            "wall_s must be a positive number of seconds, not int -3",
        ),
        (
            "scenarios: {generate: {size: 7}}\nlimits: {memory_mib: 10}\n",
            "2:22",
            "memory_mib must be at least 64, not 10",
        ),
        (
            "scenarios: {generate: {size: 7}}\nrepetitions: two\n",
            "2:14",
            "repetitions must be an integer, not 'two'",
        ),
    ],
)
def test_a_mistake_is_one_error_line_at_its_place(
    tmp_path: Path, text: str, where: str, message: str
) -> None:
    path = tmp_path / "c.yaml"
    path.write_text(text)
    with pytest.raises(ScenarioError) as e:
        load_campaign(path)
    assert str(e.value.location).endswith(f"c.yaml:{where}"), str(e.value)
    assert_one_error_line(run("campaign", path, "--db", tmp_path / "c.duckdb"),
                          f"error: .*c\\.yaml:{where}: {message}")  # fmt: skip
    assert not (tmp_path / "c.duckdb").exists(), "a bad campaign file runs nothing"
