"""The slugs backend: against tests/support/fake_slugs.py always, against a real SLUGS when
installed."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from support.backend_contract import BackendContract
from support.registry import BY_NAME
from support.scripts import FAKE_SLUGS, fake_slugs_at, shell_script
from teamsynth.errors import BackendFailure, BackendNotFound, InvariantViolation
from teamsynth.slugs.automaton import Automaton, AutomatonNode
from teamsynth.slugs.slugsin import FORMULA_SECTIONS, parse_slugsin, write_slugsin
from teamsynth.synth.backend import get_backend
from teamsynth.synth.result import Semantics, Sizes, SynthOptions, SynthResult, Timings, Verdict
from teamsynth.synth.slugs_backend import (
    REALIZABLE_LINE,
    SLUGS_ENV,
    UNREALIZABLE_LINE,
    SlugsBackend,
    find_slugs,
    parse_slugs_output,
    parse_verdict,
    slugs_flags,
)

BANNER = (
    "SLUGS: SmaLl bUt complete Gr(1) Synthesis tool (see the documentation for an author list)."
)
REAL_SLUGS = os.environ.get(SLUGS_ENV) or shutil.which("slugs")
#: SLUGS's own JSON layout (extensionExtractExplicitStrategy.hpp): tabs, blank lines, "}}"
SLUGS_JSON = (
    '{"version": 0,\n "slugs": "0.0.1",\n\n "variables": ["a", "x"],\n\n "nodes": {\n'
    '"0": {\n\t"rank": 0,\n\t"state": [0, 1],\n\t"trans": [1]\n},\n\n'
    '"1": {\n\t"rank": 0,\n\t"state": [1, 1],\n\t"trans": [0, 1]\n}\n\n}}\n'
)


@pytest.fixture(autouse=True)
def _clean_env(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in (SLUGS_ENV, "FAKE_SLUGS_MODE", "FAKE_SLUGS_LOG"):
        monkeypatch.delenv(name, raising=False)


@pytest.fixture
def calls(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Callable[[], list[dict]]:
    """What the fake was called with: one {"argv", "input"} per run."""
    log = tmp_path / "calls.jsonl"
    monkeypatch.setenv("FAKE_SLUGS_LOG", str(log))
    return lambda: (
        [json.loads(line) for line in log.read_text().splitlines()] if log.exists() else []
    )


def _solve(name: str, fake: Path, **options: object) -> SynthResult:
    return SlugsBackend().solve(BY_NAME[name].spec(), SynthOptions(slugs_path=str(fake), **options))


# --- the contract, against the fake and against a real SLUGS -------------------------------


class TestFakeSlugsContract(BackendContract):
    @pytest.fixture(autouse=True)
    def _fake(self, fake_slugs: Path) -> None:
        self.slugs_path = str(fake_slugs)

    def backend(self) -> SlugsBackend:
        return SlugsBackend()

    def options(self, semantics: Semantics) -> SynthOptions:
        return SynthOptions(semantics=semantics, slugs_path=self.slugs_path)


@pytest.mark.skipif(REAL_SLUGS is None, reason=f"no slugs binary ({SLUGS_ENV} unset, none on PATH)")
class TestRealSlugsContract(BackendContract):
    def backend(self) -> SlugsBackend:
        return SlugsBackend()

    def options(self, semantics: Semantics) -> SynthOptions:
        return SynthOptions(semantics=semantics, slugs_path=REAL_SLUGS)


# --- the parser of SLUGS's output -----------------------------------------------------------


@pytest.mark.parametrize(
    ("line", "verdict"),
    [(REALIZABLE_LINE, Verdict.REALIZABLE), (UNREALIZABLE_LINE, Verdict.UNREALIZABLE)],
)
def test_verdict_is_read_from_the_result_line(line: str, verdict: Verdict) -> None:
    stderr = f"{BANNER}\nWarning: something SLUGS says on the way\n{line}\n"
    assert parse_verdict(stderr) is verdict


@pytest.mark.parametrize(
    ("stderr", "complaint"),
    [
        (f"{BANNER}\nError: Cannot open input file 'x'\n", "no verdict"),
        ("", "no verdict"),
        (f"{REALIZABLE_LINE}\n{UNREALIZABLE_LINE}\n", "2 verdicts"),
        ("RESULT: Specification is not realizable.\n", "unrecognised verdict line"),
    ],
)
def test_verdict_parser_fails_loudly_on_text_it_does_not_know(stderr: str, complaint: str) -> None:
    with pytest.raises(BackendFailure, match=complaint):
        parse_verdict(stderr)


def test_realizable_output_is_slugs_json_automaton_in_slugs_layout() -> None:
    verdict, strategy = parse_slugs_output(SLUGS_JSON, REALIZABLE_LINE, ("a", "x"))
    assert verdict is Verdict.REALIZABLE
    assert strategy is not None
    assert strategy.variables == ("a", "x")
    assert strategy.nodes == (AutomatonNode(0, (0, 1), (1,)), AutomatonNode(0, (1, 1), (0, 1)))


@pytest.mark.parametrize(
    ("stdout", "stderr", "complaint"),
    [
        ("", REALIZABLE_LINE, "not a JSON automaton"),
        ('{"version": 0, "nodes": {', REALIZABLE_LINE, "not a JSON automaton"),
        ("State 0 with rank 0 -> <a:0, x:1>", REALIZABLE_LINE, "not a JSON automaton"),
        ("State 0 with rank (0,0) -> <a:0>", UNREALIZABLE_LINE, "said unrealizable but printed"),
        (SLUGS_JSON, "nothing", "no verdict"),
    ],
)
def test_output_parser_fails_loudly_on_text_it_does_not_know(
    stdout: str, stderr: str, complaint: str
) -> None:
    with pytest.raises(BackendFailure, match=complaint):
        parse_slugs_output(stdout, stderr)


def test_output_parser_rejects_an_automaton_over_other_variables() -> None:
    with pytest.raises(BackendFailure, match=r"over \['a', 'x'\].*declares \['x', 'a'\]"):
        parse_slugs_output(SLUGS_JSON, REALIZABLE_LINE, ("x", "a"))


def test_unrealizable_output_has_no_strategy() -> None:
    assert parse_slugs_output("", f"{BANNER}\n{UNREALIZABLE_LINE}\n") == (
        Verdict.UNREALIZABLE,
        None,
    )


# --- command line ----------------------------------------------------------------------------


def test_semantics_map_to_slugs_options() -> None:
    assert slugs_flags(Semantics.STANDARD) == ["--explicitStrategy", "--jsonOutput"]
    assert slugs_flags(Semantics.ROBOTICS) == [
        "--explicitStrategy",
        "--jsonOutput",
        "--sysInitRoboticsSemantics",
    ]
    assert slugs_flags(Semantics.STANDARD, counterstrategy=True) == ["--counterStrategy"]
    assert slugs_flags(Semantics.ROBOTICS, counterstrategy=True) == [
        "--counterStrategy",
        "--sysInitRoboticsSemantics",
    ]


@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
def test_slugs_is_run_on_the_written_slugsin_with_the_semantics_flag(
    semantics: Semantics, fake_slugs: Path, calls: Callable[[], list[dict]]
) -> None:
    example = BY_NAME["robotics_rejects_bad_initial_state"]
    result = _solve(example.name, fake_slugs, semantics=semantics)
    assert result.verdict is example.expected(semantics)
    (call,) = calls()
    *flags, path = call["argv"]
    assert flags == slugs_flags(semantics)
    assert call["input"] == write_slugsin(example.spec())
    assert not Path(path).exists(), "the temporary directory is cleaned up"


def test_the_fake_refuses_option_combinations_slugs_does_not_permit(tmp_path: Path) -> None:
    spec = tmp_path / "s.slugsin"
    spec.write_text(BY_NAME["trivial_loop"].slugsin)
    argv = [sys.executable, str(FAKE_SLUGS), "--counterStrategy", "--jsonOutput", str(spec)]
    done = subprocess.run(argv, capture_output=True, text=True, check=False)
    assert done.returncode == 1
    assert "Error: the chosen option combination is not permissible." in done.stderr


# --- finding the binary ----------------------------------------------------------------------


def test_missing_binary_raises_backend_not_found_naming_every_way_to_provide_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(BackendNotFound) as caught:
        SlugsBackend().solve(BY_NAME["trivial_loop"].spec(), SynthOptions())
    message = str(caught.value)
    for way in ("--slugs PATH", "TEAMSYNTH_SLUGS", "on PATH"):
        assert way in message


def test_slugs_option_beats_environment_variable_beats_path(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    on_path = fake_slugs_at(tmp_path / "path")
    from_env = fake_slugs_at(tmp_path / "env")
    from_option = fake_slugs_at(tmp_path / "option")
    monkeypatch.setenv("PATH", str(on_path.parent))
    assert find_slugs() == str(on_path)
    monkeypatch.setenv(SLUGS_ENV, str(from_env))
    assert find_slugs() == str(from_env)
    assert find_slugs(str(from_option)) == str(from_option)


def test_environment_variable_is_used_by_solve(
    fake_slugs: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.setenv(SLUGS_ENV, str(fake_slugs))
    result = SlugsBackend().solve(BY_NAME["trivial_loop"].spec(), SynthOptions())
    assert result.verdict is Verdict.REALIZABLE


@pytest.mark.parametrize("where", ["option", "env"])
def test_a_given_path_that_is_unusable_is_an_error_not_a_fallback(
    where: str, fake_slugs: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("PATH", str(fake_slugs.parent))  # a working slugs is on PATH
    missing = str(tmp_path / "no-such-slugs")
    if where == "env":
        monkeypatch.setenv(SLUGS_ENV, missing)
    with pytest.raises(BackendNotFound, match="not an executable file") as caught:
        find_slugs(missing if where == "option" else None)
    assert missing in str(caught.value)
    assert ("--slugs" if where == "option" else SLUGS_ENV) in str(caught.value)


# --- results ---------------------------------------------------------------------------------


def test_realizable_result_carries_the_parsed_automaton_sizes_and_log(fake_slugs: Path) -> None:
    result = _solve("two_goals_follow_env", fake_slugs)
    assert result.verdict is Verdict.REALIZABLE
    assert isinstance(result.strategy, Automaton)
    assert result.strategy.variables == ("a", "x")
    assert result.sizes == Sizes(variables=2, strategy_nodes=len(result.strategy.nodes))
    assert {n.rank for n in result.strategy.nodes} == {0, 1}  # both goals appear
    assert result.timings.realizability_s > 0
    assert result.backend == "slugs" and result.semantics is Semantics.STANDARD
    assert BANNER in result.log and REALIZABLE_LINE in result.log


def test_unrealizable_result_has_no_strategy_and_keeps_the_log(fake_slugs: Path) -> None:
    result = _solve("liveness_unrealizable", fake_slugs)
    assert result.verdict is Verdict.UNREALIZABLE
    assert result.strategy is None and result.counterstrategy is None
    assert result.sizes.strategy_nodes is None
    assert UNREALIZABLE_LINE in result.log


def test_strategy_is_requested_even_when_explicit_is_off(
    fake_slugs: Path, calls: Callable[[], list[dict]]
) -> None:
    result = _solve("trivial_loop", fake_slugs, explicit=False)
    assert result.verdict is Verdict.REALIZABLE and result.strategy is not None
    assert calls()[0]["argv"][:2] == ["--explicitStrategy", "--jsonOutput"]


@pytest.mark.parametrize("semantics", list(Semantics), ids=lambda s: s.value)
def test_counterstrategy_text_goes_to_the_log_not_the_result(
    semantics: Semantics, fake_slugs: Path, calls: Callable[[], list[dict]]
) -> None:
    result = _solve("dead_end", fake_slugs, semantics=semantics, counterstrategy=True)
    assert result.verdict is Verdict.UNREALIZABLE
    assert result.counterstrategy is None
    assert "counterstrategy as text" in result.message
    assert "State 0 with rank (0,0) -> <a:0, x:1>" in result.log
    assert [c["argv"][:-1] for c in calls()] == [
        slugs_flags(semantics),
        slugs_flags(semantics, counterstrategy=True),
    ]


def test_no_counterstrategy_run_for_a_realizable_spec(
    fake_slugs: Path, calls: Callable[[], list[dict]]
) -> None:
    result = _solve("trivial_loop", fake_slugs, counterstrategy=True)
    assert result.verdict is Verdict.REALIZABLE
    assert len(calls()) == 1


def test_timeout_gives_a_timeout_verdict_naming_the_limit(
    fake_slugs: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # the fake answers "realizable" after 20 s: a TIMEOUT verdict means slugs was stopped
    monkeypatch.setenv("FAKE_SLUGS_MODE", "sleep:20")
    result = _solve("trivial_loop", fake_slugs, timeout=0.3)
    assert result.verdict is Verdict.TIMEOUT
    assert result.verdict.exit_code == 2
    assert "0.3 s" in result.message
    assert result.strategy is None


@pytest.mark.parametrize(
    ("mode", "complaint"),
    [
        ("crash", "exited with status 1: .*Internal error"),
        ("garbage", "no verdict"),
        ("bad-json", "not a JSON automaton"),
        ("two-verdicts", "2 verdicts"),
    ],
)
def test_broken_runs_give_a_backend_error_quoting_slugs(
    mode: str, complaint: str, fake_slugs: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("FAKE_SLUGS_MODE", mode)
    result = _solve("trivial_loop", fake_slugs)
    assert result.verdict is Verdict.BACKEND_ERROR
    assert result.strategy is None
    assert re.search(complaint, result.message), result.message
    assert BANNER in result.log


def test_garbage_on_stdout_is_kept_in_the_log(
    fake_slugs: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("FAKE_SLUGS_MODE", "garbage")
    result = _solve("trivial_loop", fake_slugs)
    assert "--- stdout ---\nhello" in result.log


def test_a_slugs_killed_by_a_signal_is_a_backend_error(tmp_path: Path) -> None:
    killed = shell_script(tmp_path / "slugs", "echo 'about to die' >&2\nkill -9 $$")
    result = _solve("trivial_loop", killed)
    assert result.verdict is Verdict.BACKEND_ERROR
    assert "killed by signal 9" in result.message and "about to die" in result.message


def test_an_old_slugs_without_explicit_strategy_gets_a_hint(tmp_path: Path) -> None:
    old = shell_script(
        tmp_path / "slugs",
        f"echo '{BANNER}' >&2\necho \"Error: Parameter '$1' is unknown.\" >&2\nexit 1",
    )
    result = _solve("trivial_loop", old)
    assert result.verdict is Verdict.BACKEND_ERROR
    assert "predates --explicitStrategy" in result.message


def test_a_file_that_cannot_be_executed_is_a_backend_error(tmp_path: Path) -> None:
    not_a_program = tmp_path / "slugs"
    not_a_program.write_bytes(b"\x7fELF but not really")
    not_a_program.chmod(0o755)
    result = _solve("trivial_loop", not_a_program)
    assert result.verdict is Verdict.BACKEND_ERROR
    assert "cannot run slugs" in result.message


def test_sections_of_slugs_special_modes_are_unsupported(
    fake_slugs: Path, calls: Callable[[], list[dict]]
) -> None:
    spec = parse_slugsin(BY_NAME["trivial_loop"].slugsin + "\n[OBSERVABLE_INPUT]\nb\n")
    result = SlugsBackend().solve(spec, SynthOptions(slugs_path=str(fake_slugs)))
    assert result.verdict is Verdict.UNSUPPORTED
    assert "[OBSERVABLE_INPUT]" in result.message
    assert calls() == [], "slugs is not even started"


# --- the result invariant and the registry of backends -------------------------------------


def test_a_result_refuses_to_be_realizable_without_a_strategy() -> None:
    with pytest.raises(InvariantViolation, match="realizable result must carry a strategy"):
        SynthResult(Verdict.REALIZABLE, "slugs", Semantics.STANDARD, Sizes(variables=2))


def test_a_result_refuses_a_strategy_for_an_unrealizable_verdict() -> None:
    strategy = Automaton(("a",), (AutomatonNode(0, (0,), ()),))
    with pytest.raises(InvariantViolation, match="unrealizable result cannot carry a strategy"):
        SynthResult(Verdict.UNREALIZABLE, "slugs", Semantics.STANDARD, Sizes(1), strategy=strategy)


def test_a_results_summary_is_its_verdict_sizes_and_rounded_times() -> None:
    result = SynthResult(
        Verdict.UNREALIZABLE,
        "slugs",
        Semantics.ROBOTICS,
        Sizes(variables=3, winning_bdd_nodes=7),
        Timings(realizability_s=0.123456, extraction_s=0.5),
    )
    assert result.summary("a.slugsin") == {
        "spec": "a.slugsin",
        "verdict": "unrealizable",
        "backend": "slugs",
        "semantics": "robotics",
        "variables": 3,
        "winning_bdd_nodes": 7,
        "strategy_nodes": None,
        "realizability_s": 0.1235,
        "extraction_s": 0.5,
        "message": None,  # an empty message is no message
    }


def test_get_backend_knows_slugs() -> None:
    backend = get_backend("slugs")
    assert isinstance(backend, SlugsBackend)
    assert backend.name == "slugs"
    assert backend.capabilities.semantics == frozenset(Semantics)


def test_registry_specs_round_trip_through_the_slugsin_writer() -> None:
    for example in BY_NAME.values():
        spec = example.spec()
        again = parse_slugsin(write_slugsin(spec))
        assert again.variables == spec.variables
        for section in FORMULA_SECTIONS:
            assert [c.text for c in again.section(section)] == [
                c.text for c in spec.section(section)
            ]
