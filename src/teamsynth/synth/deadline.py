"""The solve's limits: a `Budget` (see `teamsynth.budget`), under the name the engines use.

The class lives below `slugs/` because the readers check it too. A solver that has no
caller's budget to run under (`budget.current().within(timeout)` is the way to get one)
makes a Deadline, whose work outside any named phase is called solving.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from teamsynth.budget import Budget


class Deadline(Budget):
    def __init__(
        self,
        timeout: float | None,
        progress: Callable[[str], None] | None = None,
        clock: Callable[[], float] = time.monotonic,
        phase: str = "solving",
    ):
        super().__init__(timeout, progress, clock, phase)
