"""Live mode's LCM tests skip where LCM cannot pass a message on this machine, except where CI
requires them (TEAMSYNTH_LCM_TESTS=required, set by `.ci/run` after it adds the multicast
route): there they fail."""

from __future__ import annotations

from pathlib import Path

import lcm
import pytest

from support import live

ROOT = Path(__file__).resolve().parents[1]


class NoMulticast:
    def __init__(self, url):
        raise RuntimeError("Couldn't create LCM")


def test_lcm_that_cannot_start_skips_the_test_saying_what_it_needs(monkeypatch):
    monkeypatch.delenv("TEAMSYNTH_LCM_TESTS", raising=False)
    monkeypatch.setattr(lcm, "LCM", NoMulticast)
    with pytest.raises(pytest.skip.Exception, match="ip route add 224.0.0.0/4 dev lo"):
        live.lcm_url()


def test_lcm_that_cannot_start_fails_the_test_where_it_is_required(monkeypatch):
    monkeypatch.setenv("TEAMSYNTH_LCM_TESTS", "required")
    monkeypatch.setattr(lcm, "LCM", NoMulticast)
    with pytest.raises(pytest.fail.Exception, match="TEAMSYNTH_LCM_TESTS=required, but LCM"):
        live.lcm_url()


def test_ci_adds_the_route_and_requires_the_lcm_tests_before_it_runs_them():
    script = (ROOT / ".ci" / "run").read_text().splitlines()
    required = script.index("export TEAMSYNTH_LCM_TESTS=required")
    route = next(i for i, line in enumerate(script) if "ip route add 224.0.0.0/4 dev lo" in line)
    assert route < required < script.index("make test")
