"""Skip a test whose resource is missing, or fail it where the resource is required.

A fresh clone elsewhere may lack the corpus beside it or a headless browser, and its tests
skip, saying why. CI must not go green by skipping them, so `.ci/run` exports
TEAMSYNTH_CORPUS=required and TEAMSYNTH_BROWSER_TESTS=required, and there a missing
resource fails the test instead.
"""

from __future__ import annotations

import os
from typing import NoReturn

import pytest


def unavailable(variable: str, reason: str, hint: str) -> NoReturn:
    """Fail the calling test if `variable` is "required" in the environment; else skip it."""
    if os.environ.get(variable) == "required":
        pytest.fail(f"{variable}=required, but {reason}")
    pytest.skip(f"{reason} ({hint})")
