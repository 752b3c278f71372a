"""The bench's scripts (bench/*.py, not a package) as modules, for the tests of their
generators and the tests that borrow them."""

from __future__ import annotations

import importlib.util
import sys
from functools import cache
from pathlib import Path
from types import ModuleType

BENCH = Path(__file__).resolve().parents[2] / "bench"


@cache
def bench_module(name: str) -> ModuleType:
    """bench/<name>.py, imported once as `bench_<name>` (its dataclasses look it up in
    sys.modules while it runs)."""
    spec = importlib.util.spec_from_file_location(f"bench_{name}", BENCH / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[f"bench_{name}"] = module
    spec.loader.exec_module(module)
    return module
