"""Exit codes that mean one thing: 0 success, 1 a negative answer, 2 bad input or a tool
failure, 3 a bug in teamsynth, 130 an interrupt; each with at most one stderr line."""

from __future__ import annotations

import os
import re
import signal
import stat
from pathlib import Path

import pytest

from support.cli_run import assert_one_error_line, run
from teamsynth import io
from teamsynth.cli import exits
from teamsynth.errors import check
from teamsynth.scenario import validate

ROOT = Path(__file__).parents[1]
DOOR = ROOT / "scenarios" / "door.yaml"
GOLDEN_DOOR = ROOT / "tests" / "golden" / "door.jsonl"
CORRIDOR = ROOT / "examples" / "corridor.structuredslugs"
KEEP_X = "[INPUT]\na\n\n[OUTPUT]\nx\n\n[SYS_INIT]\nx\n\n[SYS_TRANS]\nx'\n\n[SYS_LIVENESS]\nx\n"


def _bug(*args, **kwargs):
    return 1 / 0


# --- 3: an internal error ---------------------------------------------------------------------


def test_an_unexpected_exception_is_one_line_naming_the_bug_and_exit_3(monkeypatch):
    monkeypatch.setattr(validate, "check_scenario", _bug)
    result = run("check", DOOR)
    assert result.exit_code == exits.EXIT_BUG == 3, result.output
    assert "Traceback" not in result.stderr
    (line,) = result.stderr.splitlines()
    assert re.fullmatch(
        r"error: internal error, a bug in teamsynth: ZeroDivisionError: division by zero "
        r"at teamsynth/cli/synthesis\.py:\d+ in check; please report it .+`teamsynth --debug`.+",
        line,
    ), line


def test_a_failed_invariant_is_a_bug_too_with_where_to_report_it(monkeypatch):
    def broken(*args, **kwargs):
        check(False, "a state outside the grid")

    monkeypatch.setattr(validate, "check_scenario", broken)
    result = run("check", DOOR)
    assert result.exit_code == 3, result.output
    (line,) = result.stderr.splitlines()
    assert line.startswith(
        "error: internal error, a bug in teamsynth: InvariantViolation: internal invariant "
        "failed: a state outside the grid at teamsynth/errors.py:"
    ), line
    assert "please report it" in line


def test_debug_adds_the_traceback_to_the_internal_error(monkeypatch):
    monkeypatch.setattr(validate, "check_scenario", _bug)
    result = run("--debug", "check", DOOR)
    assert result.exit_code == 3
    assert result.stderr.startswith("Traceback (most recent call last):")
    assert "in _bug" in result.stderr
    assert result.stderr.splitlines()[-1].startswith("error: internal error, a bug")


# --- 2: tool failures that are not bugs -------------------------------------------------------


def test_recursion_error_is_a_tool_failure_in_one_line(tmp_path):
    deep = tmp_path / "deep.json"  # the JSON reader recurses once per bracket
    deep.write_text("[" * 100_000 + "]" * 100_000)
    result = run("verify", CORRIDOR, deep)
    assert_one_error_line(result, r"error: input nested too deeply \(beyond Python's .+\)")


def test_memory_error_outside_a_budget_is_a_tool_failure_in_one_line(monkeypatch):
    def exhausted(*args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(validate, "check_scenario", exhausted)
    assert_one_error_line(run("check", DOOR), r"error: out of memory")


@pytest.mark.parametrize("value", ["nan", "inf", "-1"])
@pytest.mark.parametrize(
    "command",
    [
        ["animate", GOLDEN_DOOR, "--fps"],
        ["simulate", DOOR, "--delay"],
        ["simulate", DOOR, "--timeout"],
        ["synthesize", CORRIDOR, "--timeout"],
    ],
    ids=["fps", "delay", "simulate-timeout", "synthesize-timeout"],
)
def test_a_number_that_is_not_finite_or_is_negative_is_bad_input(command, value, tmp_path):
    result = run(*command, value, "-q")
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert f"Invalid value for '{command[-1]}'" in result.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.fixture
def crashing_slugs(tmp_path) -> Path:
    slugs = tmp_path / "slugs"
    slugs.write_text("#!/bin/sh\necho 'Segmentation fault' >&2\nexit 139\n")
    slugs.chmod(slugs.stat().st_mode | stat.S_IXUSR)
    return slugs


def test_a_slugs_failure_is_reported_on_stderr_not_only_in_the_table(tmp_path, crashing_slugs):
    spec = tmp_path / "keep.structuredslugs"
    spec.write_text(KEEP_X)
    result = run("synthesize", spec, "--backend", "slugs", "--slugs", crashing_slugs)
    assert result.exit_code == 2, result.output
    assert "backend error" in result.stdout  # the table still says it
    (line,) = result.stderr.splitlines()
    assert line == (
        f"error: {spec}: backend error: slugs exited with status 139: Segmentation fault"
    )


def test_each_agent_s_slugs_failure_is_a_line_on_stderr(tmp_path, crashing_slugs):
    out = tmp_path / "door"
    result = run("synthesize", DOOR, "-o", out, "--backend", "slugs", "--slugs", crashing_slugs)
    assert result.exit_code == 2, result.output
    assert result.stderr.splitlines() == [
        f"error: {DOOR} ({agent}): backend error: slugs exited with status 139: Segmentation fault"
        for agent in ("quad", "digit")
    ]


@pytest.mark.parametrize(
    "argv",
    [
        lambda d: ["synthesize", d],
        lambda d: ["compile", d, "-o", d.parent / "out"],
        lambda d: ["check", d],
        lambda d: ["simulate", d],
        lambda d: ["verify", CORRIDOR, d],
        lambda d: ["plot", d, "-o", d.parent / "x.png"],
        lambda d: ["trace", "diff", GOLDEN_DOOR, d],
    ],
    ids=["synthesize", "compile", "check", "simulate", "verify", "plot", "trace diff"],
)
def test_a_folder_given_as_an_input_file_is_one_error_line(tmp_path, argv):
    folder = tmp_path / "folder.yaml"
    folder.mkdir()
    result = run(*argv(folder))
    assert_one_error_line(result, re.escape(f"error: {folder}: ") + r".*(folder|directory).*")


# --- 130: an interrupt ------------------------------------------------------------------------


def test_ctrl_c_exits_130_without_aborted_or_a_done_line(monkeypatch):
    from teamsynth.synth import run as synth_run
    from teamsynth.view import terminal

    class Clock:  # each look at the clock is 5 s later: the spinner's "done in" would print
        now = 0.0

        def monotonic(self):
            self.now += 5.0
            return self.now

    def interrupted(*args, **kwargs):
        os.kill(os.getpid(), signal.SIGINT)  # a real Ctrl-C, arriving while synthesizing
        raise AssertionError("SIGINT did not interrupt")

    monkeypatch.setattr(terminal, "time", Clock())
    monkeypatch.setattr(synth_run, "synthesize_file", interrupted)
    result = run("synthesize", CORRIDOR)
    assert result.exit_code == exits.EXIT_INTERRUPTED == 130, result.output
    assert "Aborted" not in result.stderr
    assert "done in" not in result.output
    assert result.stderr == "" and result.stdout == ""


def test_ctrl_c_while_the_run_files_are_written_leaves_none_of_them(tmp_path, monkeypatch):
    written = []
    real_umask = io._umask

    def umask_then_interrupt():  # called once per file, when its text is written
        written.append(1)
        if len(written) == 2:
            os.kill(os.getpid(), signal.SIGINT)  # the trace staged, the waypoints half done
        return real_umask()

    monkeypatch.setattr(io, "_umask", umask_then_interrupt)
    trace, waypoints = tmp_path / "t.jsonl", tmp_path / "w.csv"
    result = run("simulate", DOOR, "-q", "--steps", "3", "--trace", trace, "--waypoints", waypoints)
    assert result.exit_code == 130, result.output
    assert len(written) == 2
    assert list(tmp_path.iterdir()) == []  # neither the files nor their temporaries
