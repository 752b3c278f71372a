"""A campaign's run: the tasks not yet in its database, on an engine, each record stored as
its run ends."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from teamsynth.campaign.execute import FAILED, Engine
from teamsynth.campaign.spec import Campaign
from teamsynth.campaign.store import Store
from teamsynth.campaign.tasks import Task, campaign_tasks


@dataclass(frozen=True)
class Tally:
    """How a campaign's run went: its runs, those already done before, those run now and
    how many of them failed (a limit, an error, a crash)."""

    total: int
    skipped: int
    ran: int
    failed: int


def pending(campaign: Campaign, store: Store, retry_failed: bool = False) -> list[Task]:
    """The campaign's tasks without a record (`retry_failed`: or with a failed one)."""
    done = store.finished(failed_too=not retry_failed)
    return [t for t in campaign_tasks(campaign) if t.run_id not in done]


def run_campaign(
    campaign: Campaign,
    store: Store,
    engine: Engine,
    retry_failed: bool = False,
    on_start: Callable[[int, int], None] | None = None,
    on_record: Callable[[dict[str, Any]], None] | None = None,
) -> Tally:
    """Run what is pending; `on_start(total, pending)` once, `on_record` after each run."""
    total = len(campaign_tasks(campaign))
    todo = pending(campaign, store, retry_failed)
    if on_start:
        on_start(total, len(todo))
    ran = failed = 0
    for record in engine.records(todo):
        store.insert(record)
        ran += 1
        failed += record["outcome"] in FAILED
        if on_record:
            on_record(record)
    return Tally(total, total - len(todo), ran, failed)
