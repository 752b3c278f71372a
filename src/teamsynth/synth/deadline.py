"""One time limit for a whole solve: fixpoints, extraction and counterstrategy share it."""

from __future__ import annotations

import time

from teamsynth.errors import SynthesisTimeout


class Deadline:
    """Raises SynthesisTimeout once `timeout` seconds have passed since it was made."""

    def __init__(self, timeout: float | None):
        self.timeout = timeout
        self.at = None if timeout is None else time.monotonic() + timeout

    def check(self, what: str = "synthesis") -> None:
        if self.at is not None and time.monotonic() > self.at:
            raise SynthesisTimeout(f"{what} did not finish within {self.timeout:g} s")

    def __call__(self) -> None:
        """The `timeout_check` that extraction calls now and then."""
        self.check("extraction")
