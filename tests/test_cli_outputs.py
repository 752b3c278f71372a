"""Nothing lost: every output path is checked before any work (exit 2, nothing written), a
failure leaves no output half-written, and a second run replaces the first one's files."""

from __future__ import annotations

import dataclasses
import json
import os
import re
from pathlib import Path

import pytest

from support.cli_run import assert_one_error_line, run
from support.failing_writes import disk_full_for
from teamsynth import io
from teamsynth.errors import TeamsynthError
from teamsynth.runtime import executor
from teamsynth.synth import team
from teamsynth.synth.result import Verdict

ROOT = Path(__file__).parents[1]
DOOR = ROOT / "scenarios" / "door.yaml"
CORRIDOR = ROOT / "examples" / "corridor.structuredslugs"
GOLDEN_DOOR = ROOT / "tests" / "golden" / "door.jsonl"
KEEP_X = "[INPUT]\na\n\n[OUTPUT]\nx\n\n[SYS_INIT]\nx\n\n[SYS_TRANS]\nx'\n\n[SYS_LIVENESS]\nx\n"
NO_MOVE = "[INPUT]\na\n\n[OUTPUT]\nx\n\n[SYS_TRANS]\n0\n"


@pytest.fixture
def no_work(monkeypatch):
    """Make the work itself fail loudly: a check that passes too late would hit this."""

    def work(*args, **kwargs):
        raise AssertionError("the work started before the output paths were checked")

    monkeypatch.setattr(executor, "simulate", work)
    monkeypatch.setattr(team, "synthesize_team", work)
    monkeypatch.setattr(team, "compile_team", work)


def _copy(source: Path, target: Path) -> Path:
    target.write_text(source.read_text())
    return target


# --- checked before any work ------------------------------------------------------------------


def test_the_same_path_for_trace_and_waypoints_is_refused_before_the_run(tmp_path, no_work):
    shared = tmp_path / "run.out"
    result = run("simulate", DOOR, "--trace", shared, "--waypoints", shared)
    assert_one_error_line(
        result,
        re.escape(f"error: {shared}: --trace and --waypoints name the same file; ") + ".+",
    )
    assert list(tmp_path.iterdir()) == []


def test_a_trace_path_that_is_the_scenario_is_refused(tmp_path, no_work):
    scenario = _copy(DOOR, tmp_path / "door.yaml")
    result = run("simulate", scenario, "--trace", scenario)
    assert_one_error_line(result, r"error: .+: --trace would overwrite the input .+")
    assert scenario.read_text() == DOOR.read_text()


def test_a_trace_path_that_is_a_folder_is_refused(tmp_path, no_work):
    result = run("simulate", DOOR, "--trace", tmp_path, "--waypoints", tmp_path / "w.csv")
    assert_one_error_line(result, r"error: .+: --trace names a folder; give a file name")
    assert list(tmp_path.iterdir()) == []


def test_a_bad_last_output_stops_the_run_before_it_writes_the_first(tmp_path, no_work):
    blocker = tmp_path / "a-file"
    blocker.write_text("x\n")
    trace = tmp_path / "t.jsonl"
    result = run("simulate", DOOR, "--trace", trace, "--html", blocker / "r.html")
    assert_one_error_line(result, r"error: .+r\.html: cannot write file: .+ is not a folder")
    assert not trace.exists()


def test_an_output_folder_that_is_not_writable_is_refused_before_the_run(
    tmp_path, monkeypatch, no_work
):
    # access() says no, as it does for a folder without write permission (but never to root,
    # who runs CI: hence the stand-in)
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda p, mode: Path(p) != tmp_path and real_access(p, mode))
    result = run("simulate", DOOR, "--trace", tmp_path / "t.jsonl")
    assert_one_error_line(result, r"error: .+: cannot write file: folder .+ is not writable")


def test_compile_and_synthesize_refuse_to_overwrite_their_input(tmp_path):
    spec = _copy(CORRIDOR, tmp_path / "corridor.structuredslugs")
    for argv in (["compile", spec, "-o", spec], ["synthesize", spec, "-o", spec],
                 ["synthesize", spec, "--counterstrategy", spec]):  # fmt: skip
        result = run(*argv)
        assert_one_error_line(result, r"error: .+: (-o|--counterstrategy) would overwrite .+")
        assert spec.read_text() == CORRIDOR.read_text()


def test_synthesize_refuses_one_path_for_strategy_and_counterstrategy(tmp_path):
    spec = tmp_path / "keep.slugsin"
    spec.write_text(KEEP_X)
    out = tmp_path / "same.json"
    result = run("synthesize", spec, "-o", out, "--counterstrategy", out)
    assert_one_error_line(result, r"error: .+: -o and --counterstrategy name the same file; .+")
    assert not out.exists()


@pytest.mark.parametrize("command", ["plot", "animate", "replay"])
def test_a_picture_over_its_own_trace_is_refused(tmp_path, command):
    trace = _copy(GOLDEN_DOOR, tmp_path / "door.jsonl")
    result = run(command, trace, "-o", trace)
    assert_one_error_line(result, r"error: .+: -o would overwrite the input .+")
    assert trace.read_text() == GOLDEN_DOOR.read_text()


def test_a_scenario_folder_that_is_a_file_is_refused(tmp_path, no_work):
    blocker = tmp_path / "out"
    blocker.write_text("mine\n")
    for command in ("compile", "synthesize"):
        result = run(command, DOOR, "-o", blocker)
        assert_one_error_line(result, r"error: .+out: -o names a file; give a folder")
        assert blocker.read_text() == "mine\n"


# --- no output half-written -------------------------------------------------------------------


def test_a_run_whose_last_file_fails_leaves_none_of_its_files(tmp_path, monkeypatch):
    disk_full_for(monkeypatch, lambda path: path.suffix == ".csv")
    trace, waypoints = tmp_path / "t.jsonl", tmp_path / "w.csv"
    result = run("simulate", DOOR, "-q", "--steps", "2", "--trace", trace, "--waypoints", waypoints)
    assert result.exit_code == 2, result.output
    assert list(tmp_path.iterdir()) == []


def test_write_all_atomically_writes_every_file_or_none(tmp_path):
    io.write_all_atomically({tmp_path / "a": "1\n", tmp_path / "sub" / "b": ["2", "\n"]})
    assert (tmp_path / "a").read_text() == "1\n"
    assert (tmp_path / "sub" / "b").read_text() == "2\n"
    with pytest.raises(TypeError):
        io.write_all_atomically({tmp_path / "a": "new\n", tmp_path / "c": 3})  # type: ignore[dict-item]
    assert (tmp_path / "a").read_text() == "1\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a", "sub"]


def test_compile_of_a_scenario_that_fails_midway_writes_no_agent(tmp_path, monkeypatch):
    disk_full_for(monkeypatch, lambda path: path.name == "digit.structuredslugs")
    result = run("compile", DOOR, "-o", tmp_path / "door")
    assert result.exit_code == 2
    assert not (tmp_path / "door" / "quad.structuredslugs").exists()


# --- synthesize SCENARIO -o DIR, twice --------------------------------------------------------


def test_synthesize_scenario_into_an_existing_folder_replaces_its_own_files(tmp_path):
    out = tmp_path / "door"
    first = run("synthesize", DOOR, "-o", out, "--json")
    assert first.exit_code == 0, first.output
    (out / "notes.txt").write_text("mine\n")
    (out / "quad.json").write_text("stale\n")
    again = run("synthesize", DOOR, "-o", out, "--json")
    assert again.exit_code == 0, again.output
    files = {f for row in json.loads(again.stdout)["agents"] for f in row["files"]}
    assert files == {str(out / f"{a}.{s}") for a in ("quad", "digit")
                     for s in ("structuredslugs", "slugsin", "json")}  # fmt: skip
    assert json.loads((out / "quad.json").read_text())["nodes"]  # replaced, not stale
    assert (out / "notes.txt").read_text() == "mine\n"  # not ours: left alone
    assert sorted(p.name for p in tmp_path.iterdir()) == ["door"]  # no staging folder left


def test_an_agent_now_unrealizable_loses_its_earlier_strategy(tmp_path, monkeypatch):
    out = tmp_path / "door"
    assert run("synthesize", DOOR, "-o", out, "-q").exit_code == 0
    assert (out / "quad.json").exists()
    real = team.solve_agent

    def quad_loses(compiled, *args, **kwargs):
        result = real(compiled, *args, **kwargs)
        if compiled.agent != "quad":
            return result
        return dataclasses.replace(
            result, verdict=Verdict.UNREALIZABLE, strategy=None, symbolic=None
        )

    monkeypatch.setattr(team, "solve_agent", quad_loses)
    result = run("synthesize", DOOR, "-o", out, "-q")
    assert result.exit_code == 1, result.output
    assert not (out / "quad.json").exists()  # no strategy left that this run did not make
    assert (out / "digit.json").exists()


def test_a_failed_team_synthesis_leaves_the_earlier_folder_as_it_was(tmp_path, monkeypatch):
    out = tmp_path / "door"
    assert run("synthesize", DOOR, "-o", out, "-q").exit_code == 0
    before = {p.name: p.read_text() for p in out.iterdir()}
    real = team.compile_agent

    def digit_breaks(scenario, name, *args, **kwargs):
        if name == "digit":
            raise TeamsynthError("the compiler gave up")
        return real(scenario, name, *args, **kwargs)

    monkeypatch.setattr(team, "compile_agent", digit_breaks)
    result = run("synthesize", DOOR, "-o", out, "-q")
    assert_one_error_line(result, r"error: the compiler gave up")
    assert {p.name: p.read_text() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["door"]
