"""A campaign's runs, each a `Task`: plain data a worker process (or a Ray node) can take.

A task names its scenario by the generator's parameters or by a file (with a digest of its
text), never by a loaded model: BDD managers and scenario objects stay in the process that
makes them. Its `run_id` is a digest of everything that decides the run's result, so that
rerunning a campaign recognises the runs it has finished, and a changed file or setting is
a new run.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from teamsynth.campaign.spec import Campaign, Limits
from teamsynth.scenario.generate import Family


@dataclass(frozen=True)
class Task:
    run_id: str
    campaign: str
    #: {"family": Family's fields} or {"file": absolute path, "sha256": its text's digest}
    scenario: dict[str, Any]
    #: the run settings (RUN_DEFAULTS's keys)
    settings: dict[str, Any]
    repetition: int
    limits: Limits

    def to_json(self) -> str:
        return json.dumps(dataclasses.asdict(self), sort_keys=True)

    @staticmethod
    def from_json(text: str) -> Task:
        record = json.loads(text)
        record["limits"] = Limits(**record["limits"])
        return Task(**record)


def family_record(family: Family) -> dict[str, Any]:
    record = dataclasses.asdict(family)
    record["rooms"] = list(family.rooms)
    return record


def family_of(record: dict[str, Any]) -> Family:
    return Family(**{**record, "rooms": tuple(record["rooms"])})


def run_id(scenario: dict[str, Any], settings: dict[str, Any], repetition: int) -> str:
    """The digest of what decides a run (the campaign's name and limits do not)."""
    key = {"scenario": {k: v for k, v in scenario.items() if k != "file"}, "settings": settings,
           "repetition": repetition}  # fmt: skip
    if "file" in scenario:  # a file by its text, and by its name so two copies stay apart
        key["name"] = Path(scenario["file"]).name
    return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()[:20]


def campaign_tasks(campaign: Campaign) -> list[Task]:
    """Every run of the campaign, in a fixed order: scenarios, then settings, then
    repetitions."""
    scenarios: list[dict[str, Any]] = [{"family": family_record(f)} for f in campaign.families]
    for path in campaign.files:
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        scenarios.append({"file": str(path), "sha256": digest})
    tasks = []
    for scenario in scenarios:
        for settings in campaign.settings:
            for repetition in range(campaign.repetitions):
                tasks.append(
                    Task(
                        run_id(scenario, settings, repetition),
                        campaign.name,
                        scenario,
                        settings,
                        repetition,
                        campaign.limits,
                    )
                )
    return tasks
