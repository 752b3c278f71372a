"""Budgets that hold: --timeout covers every phase, --memory-limit fails with one line, and
no reader or translator recurses on nesting.

Clocks are fakes, so that no test depends on how fast this machine is: one that jumps past
every deadline once a given phase runs shows that the phase checks its budget; one that
jumps after so many readings shows that a loop checks while it runs, not only at its end.
"""

from __future__ import annotations

import inspect
import subprocess
import sys
from pathlib import Path

import pytest

from support.cli_run import assert_one_error_line, run
from teamsynth import budget
from teamsynth.budget import Budget
from teamsynth.errors import MemoryLimitExceeded, SpecSyntaxError, SynthesisTimeout
from teamsynth.slugs.load import load_spec
from teamsynth.slugs.slugsin import parse_slugsin, read_slugsin
from teamsynth.slugs.structured import compile_structured
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.result import SynthOptions, Verdict
from teamsynth.synth.run import synthesize_file
from teamsynth.synth.symbolic import build, formula_to_bdd
from teamsynth.view.terminal import Progress, consoles

#: x must hold infinitely often, and the system may always set it: realizable
REALIZABLE = "[INPUT]\na\n[OUTPUT]\nx\n[SYS_LIVENESS]\nx\n"
#: x must hold infinitely often but may never be set again: unrealizable
UNREALIZABLE = "[INPUT]\na\n[OUTPUT]\nx\n[SYS_TRANS]\n! x'\n[SYS_LIVENESS]\nx\n"


class StepClock:
    """Reads 0 the first `readings` times, then a time past any deadline."""

    def __init__(self, readings: int):
        self.left = readings

    def __call__(self) -> float:
        self.left -= 1
        return 0.0 if self.left >= 0 else 1e9


class PhaseClock:
    """Reads past any deadline once the active budget is `doing` what starts with `phase`."""

    def __init__(self, phase: str):
        self.phase = phase

    def __call__(self) -> float:
        return 1e9 if budget.current().doing.startswith(self.phase) else 0.0


def timeout_message(work, clock, timeout: float = 5) -> str:
    with pytest.raises(SynthesisTimeout) as e, Budget(timeout, clock=clock).active():
        work()
    return e.value.message


def many_formulas(n: int) -> str:
    return "[INPUT]\na\n[OUTPUT]\nx\n[SYS_TRANS]\n" + "| a x'\n" * n


# --- the budget itself ---------------------------------------------------------------------


def test_a_timeout_says_how_long_was_allowed_and_what_was_running():
    b = Budget(5, clock=StepClock(2))  # made, then the phase begins
    with b.running("building the BDDs", total=40, unit="formula"):
        with pytest.raises(SynthesisTimeout) as e:
            b.advance()
    assert e.value.message == "timed out after 5 s while building the BDDs (formula 1 of 40)"


def test_a_phase_in_a_phase_names_the_outer_one_again_when_it_ends():
    b = Budget(None, clock=lambda: 0.0)
    with b.running("compiling the structured slugs"):
        with b.running("parsing the slugsin"):
            assert b.doing == "parsing the slugsin"
        assert b.doing == "compiling the structured slugs"


def test_a_part_ends_at_the_earlier_deadline_and_names_the_limit_it_reached():
    now = [0.0]
    whole = Budget(10, clock=lambda: now[0])
    now[0] = 4.0
    assert whole.within(3).at == 7.0 and whole.within(3).timeout == 3
    assert whole.within(8).at == 10.0 and whole.within(8).timeout == 10
    assert whole.within(None).at == 10.0
    assert Budget(None, clock=lambda: 0.0).within(None).at is None


def test_progress_counts_the_formulas_while_the_slugsin_is_parsed():
    notes: list[str] = []
    clock = iter(range(10**6))  # every reading a second later: every check reports
    with Budget(None, notes.append, clock=lambda: float(next(clock))).active():
        parse_slugsin(many_formulas(3))
    assert notes[0] == "parsing the slugsin"
    assert "parsing the slugsin (formula 1 of 3)" in notes
    assert "parsing the slugsin (formula 3 of 3)" in notes


def test_the_progress_line_shows_the_phase_after_the_title():
    _, err = consoles(no_color=True, quiet=True)
    p = Progress(err, "synthesizing big.slugsin")
    p.update("parsing the slugsin (formula 120 of 9,000)")
    assert p._text().startswith("synthesizing big.slugsin: parsing the slugsin (formula 120")


# --- every phase checks the budget ---------------------------------------------------------


def test_reading_the_spec_checks_the_budget(tmp_path: Path):
    path = tmp_path / "spec.slugsin"
    path.write_text(REALIZABLE)
    message = timeout_message(lambda: read_slugsin(path), PhaseClock("reading the spec"))
    assert message == "timed out after 5 s while reading the spec"


@pytest.mark.parametrize(
    ("readings", "unit", "total"), [(200, "line", "1,005"), (1500, "formula", "1,000")]
)
def test_parsing_the_slugsin_checks_the_budget_at_every_line_and_formula(readings, unit, total):
    # a first pass reads the sections line by line, a second parses the formulas; too few
    # readings for both passes stop the parse part way through one
    message = timeout_message(lambda: parse_slugsin(many_formulas(1000)), StepClock(readings))
    assert message.startswith(f"timed out after 5 s while parsing the slugsin ({unit} ")
    assert message.endswith(f" of {total})")


def test_one_long_slugsin_line_checks_the_budget_while_it_is_read():
    text = "[OUTPUT]\nx\n[SYS_TRANS]\n" + "! " * 100_000 + "x\n"
    # a handful of line checks, then every few thousand tokens of the one formula
    message = timeout_message(lambda: parse_slugsin(text), StepClock(12))
    assert message == "timed out after 5 s while parsing the slugsin (formula 1 of 1)"


def test_compiling_structured_slugs_checks_the_budget_at_every_line():
    text = "[INPUT]\na\n[OUTPUT]\nx\n[SYS_TRANS]\n" + "a -> x'\n" * 1000
    message = timeout_message(lambda: compile_structured(text), StepClock(1200))
    assert message.startswith("timed out after 5 s while compiling the structured slugs (line ")
    assert message.endswith(" of 1,000)")


def test_building_the_bdds_checks_the_budget_at_every_formula():
    spec = parse_slugsin(many_formulas(500))
    message = timeout_message(lambda: build(spec), StepClock(100))
    assert message.startswith("timed out after 5 s while building the BDDs (formula ")


def test_one_huge_formula_checks_the_budget_at_its_operators():
    spec = parse_slugsin("[OUTPUT]\nx\n[SYS_TRANS]\n" + "! " * 10_000 + "x\n")
    mgr = build(parse_slugsin("[OUTPUT]\nx\n")).mgr
    with pytest.raises(SynthesisTimeout), Budget(5, clock=StepClock(50)).active():
        formula_to_bdd(mgr, spec.sys_trans[0].formula)


@pytest.mark.parametrize(
    ("text", "options", "phase", "message"),
    [
        (REALIZABLE, SynthOptions(), "solving (Z iteration 1)", "solving (Z iteration 1)"),
        (REALIZABLE, SynthOptions(), "extracting the strategy", "extracting the strategy"),
        (
            UNREALIZABLE,
            SynthOptions(counterstrategy=True),
            "computing the counterstrategy",
            "computing the counterstrategy",
        ),
    ],
    ids=["fixpoints", "extraction", "counterstrategy"],
)
def test_the_solve_checks_the_budget_in_every_phase(text, options, phase, message):
    spec = parse_slugsin(text)
    with Budget(5, clock=PhaseClock(phase)).active():
        result = BuiltinBackend().solve(spec, options)
    assert result.verdict is Verdict.TIMEOUT
    assert result.message == f"timed out after 5 s while {message}"


def test_the_solve_runs_on_the_callers_clock_which_started_before_it():
    spec = parse_slugsin(REALIZABLE)
    readings = iter([0.0] + [6.0] * 1000)  # the command's budget made at 0, the solve at 6 s
    with Budget(5, clock=lambda: next(readings)).active():
        result = BuiltinBackend().solve(spec, SynthOptions(timeout=100))
    assert result.verdict is Verdict.TIMEOUT
    assert result.message.startswith("timed out after 5 s while building the BDDs")


def test_synthesize_file_counts_reading_and_parsing_against_the_timeout(tmp_path: Path):
    path = tmp_path / "spec.slugsin"
    path.write_text(REALIZABLE)
    # a deadline a nanosecond after the call began has passed by the first check, which is
    # made before the spec is read: the error comes from reading, not from the solve
    with pytest.raises(SynthesisTimeout) as e:
        synthesize_file(str(path), SynthOptions(timeout=1e-9))
    assert e.value.message == "timed out after 1e-09 s while reading the spec"


# --- memory --------------------------------------------------------------------------------


def test_a_memory_limit_below_what_the_process_holds_stops_the_parse_naming_it():
    with pytest.raises(MemoryLimitExceeded) as e, budget.watching_memory(1), Budget().active():
        parse_slugsin(REALIZABLE)
    assert e.value.message == "memory limit of 1 MiB reached while parsing the slugsin"
    assert e.value.exit_code == 2


def equivalence_pairs(n: int) -> str:
    """x_i <-> y_i for every i, all x before all y: without reordering, 2^n BDD nodes."""
    xs = [f"x{i}" for i in range(n)]
    ys = [f"y{i}" for i in range(n)]
    pairs = "".join(f"! ^ x{i} y{i}\n" for i in range(n))
    return "[INPUT]\n" + "\n".join(xs) + "\n[OUTPUT]\n" + "\n".join(ys) + "\n[SYS_INIT]\n" + pairs


def test_bdds_over_the_memory_limit_stop_the_build_at_cudds_ceiling():
    spec = parse_slugsin(equivalence_pairs(24))  # ~2^24 nodes, far beyond 40 MiB
    # a clock that stands still: the resident set is read once, at the start, so only the
    # BDD manager's own ceiling can stop the build
    with (
        pytest.raises(MemoryLimitExceeded) as e,
        budget.watching_memory(int(budget.resident_mib()) + 40),
        Budget(clock=lambda: 0.0).active(),
    ):
        build(spec, reorder=False)
    assert e.value.message.startswith("memory limit of ")
    assert " MiB reached while building the BDDs (formula " in e.value.message


def test_without_a_memory_limit_bdd_managers_get_no_ceiling():
    with budget.watching_memory(None):
        assert budget.headroom_bytes() is None


def test_memory_error_inside_an_active_budget_is_one_error_naming_the_phase():
    with pytest.raises(MemoryLimitExceeded) as e, budget.watching_memory(None):
        with Budget(phase="building the BDDs").active():
            raise MemoryError
    assert e.value.message == "out of memory while building the BDDs"


def test_simulate_over_the_memory_limit_stops_with_one_line():
    door = Path(__file__).resolve().parents[1] / "scenarios" / "door.yaml"
    result = run("simulate", door, "--memory-limit", "1", "-q")
    assert_one_error_line(result, r"error: memory limit of 1 MiB reached while [a-z].*")


def test_memory_limit_undoes_the_address_space_backstop_afterwards():
    import resource

    before = resource.getrlimit(resource.RLIMIT_AS)
    with budget.memory_limit(budget.default_memory_limit_mib() or 4096):
        assert budget.memory_limit_mib() is not None
    assert resource.getrlimit(resource.RLIMIT_AS) == before
    assert budget.memory_limit_mib() is None


# --- no recursion on nesting ---------------------------------------------------------------


@pytest.fixture
def shallow_stack():
    """Python's recursion limit a couple of hundred frames above the test's own depth."""
    saved = sys.getrecursionlimit()
    sys.setrecursionlimit(len(inspect.stack()) + 250)
    yield
    sys.setrecursionlimit(saved)


def test_a_hundred_thousand_nested_negations_parse_and_build(shallow_stack):
    spec = parse_slugsin("[OUTPUT]\nx\n[SYS_INIT]\n" + "! " * 100_000 + "! x\n")
    sym = build(spec, reorder=False)
    assert sym.sys_init == ~sym.mgr.var("x")  # an odd number of negations


def test_a_slugsin_line_of_fifty_thousand_conjunctions_parses(shallow_stack):
    n = 50_000
    line = "& " * n + "x " * (n + 1)
    spec = parse_slugsin("[OUTPUT]\nx\n[SYS_INIT]\n" + line + "\n")
    sym = build(spec, reorder=False)
    assert sym.sys_init == sym.mgr.var("x")


def test_deeply_nested_buffers_recall_their_own_entries(shallow_stack):
    depth = 20_000
    line = "$ 1 " * depth + "x"
    spec = parse_slugsin("[OUTPUT]\nx\n[SYS_INIT]\n" + line + "\n")
    assert spec.sys_init[0].formula.name == "x"


def test_a_deeply_nested_slugsin_formula_that_ends_too_early_is_one_located_error(
    shallow_stack,
):
    with pytest.raises(SpecSyntaxError) as e:
        parse_slugsin("[OUTPUT]\nx\n[SYS_INIT]\n" + "& x " * 100_000 + "\n", "deep.slugsin")
    assert str(e.value) == "deep.slugsin:4:400001: premature end of formula: expected a formula"


NESTED = {
    "parentheses": ("(" * 1000 + "a" + ")" * 1000, "a"),
    "negations": ("!(" * 1000 + "a" + ")" * 1000, "a"),  # an even number
    "right-nested conjunctions": ("(b & " * 1000 + "a" + ")" * 1000, "& b a"),
    "nested sums": ("(" * 1000 + "x + " + "(" * 1000 + "1" + ")" * 2000 + " = 3", None),
}


@pytest.mark.parametrize("line", [v for v, _ in NESTED.values()], ids=list(NESTED))
def test_a_thousand_nested_parentheses_in_structured_slugs_compile(line, shallow_stack):
    text = f"[INPUT]\na\nb\nx:0...7\n[OUTPUT]\n[ENV_TRANS]\n{line}\n"
    spec = parse_slugsin(compile_structured(text))
    assert len(spec.env_trans) == 1


def test_nested_structured_formulas_mean_what_they_say(shallow_stack):
    text = "[INPUT]\na\nb\n[OUTPUT]\n[ENV_TRANS]\n" + "\n".join(
        line for line, _ in list(NESTED.values())[:3]
    )
    spec = parse_slugsin(compile_structured(text + "\n"))
    sym = build(spec, reorder=False)
    a, b = sym.mgr.var("a"), sym.mgr.var("b")
    assert sym.env_trans == a & b


def test_an_unclosed_bracket_a_thousand_deep_is_one_located_error(shallow_stack):
    line = "(" * 1000 + "a" + ")" * 999
    with pytest.raises(SpecSyntaxError) as e:
        compile_structured(f"[INPUT]\na\n[ENV_TRANS]\n{line}\n", "deep.structuredslugs")
    assert str(e.value) == "deep.structuredslugs:4:2001: a bracket is not closed; expected ')'"


# --- the command line ----------------------------------------------------------------------


def heading_motion(cells: int) -> str:
    """Structured slugs shaped like a heading agent's motion model: one line per cell and
    heading (a 64x64 map's spec is ~5 MB of such lines)."""
    lines = ["[INPUT]", "[OUTPUT]", f"cell:0...{cells - 1}", "heading:0...3", "moving"]
    lines += ["[SYS_INIT]", "cell = 0", "heading = 1", "!moving", "[SYS_TRANS]"]
    for c in range(cells):
        ahead, back = min(c + 1, cells - 1), max(c - 1, 0)
        for h in range(4):
            lines.append(
                f"cell = {c} & heading = {h} -> (cell' = {c} & heading' = {h} & !moving') | "
                f"(cell' = {ahead} & heading' = {h} & moving') | "
                f"(moving & cell' = {back} & heading' = {(h + 1) % 4} & moving')"
            )
    lines += ["[SYS_LIVENESS]", f"cell = {cells - 1}", "cell = 0", ""]
    return "\n".join(lines)


#: the console script, as a user runs it
TEAMSYNTH = str(Path(sys.executable).parent / "teamsynth")


def test_synthesize_with_a_timeout_stops_a_big_spec_with_one_line_naming_the_phase(
    tmp_path: Path,
):
    path = tmp_path / "big.structuredslugs"
    path.write_text(heading_motion(8000))
    assert path.stat().st_size > 5_000_000
    done = subprocess.run(
        [TEAMSYNTH, "synthesize", str(path), "--timeout", "1", "-q"],
        capture_output=True,
        text=True,
        timeout=120,  # a bound for a hung process, not a speed target
        check=False,
    )
    assert done.returncode == 2, done.stderr
    lines = done.stderr.splitlines()
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith("error: timed out after 1 s while compiling the structured slugs")


def test_synthesize_over_the_memory_limit_stops_with_one_line(tmp_path: Path):
    path = tmp_path / "pairs.slugsin"
    path.write_text(equivalence_pairs(26))
    done = subprocess.run(
        [TEAMSYNTH, "synthesize", str(path), "--no-reorder", "--memory-limit", "100", "-q"],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )  # fmt: skip
    assert done.returncode == 2, done.stderr
    lines = done.stderr.splitlines()
    assert len(lines) == 1, done.stderr
    assert lines[0].startswith("error: memory limit of 100 MiB reached while building the BDDs")


@pytest.mark.parametrize("command", ["synthesize", "simulate"])
def test_memory_limit_must_be_positive(command: str, tmp_path: Path):
    path = tmp_path / ("spec.slugsin" if command == "synthesize" else "s.yaml")
    path.write_text(REALIZABLE)
    result = run(command, path, "--memory-limit", "0")
    assert_one_error_line(result, r"error: --memory-limit must be at least 1, got 0")


@pytest.mark.parametrize("command", ["synthesize", "simulate"])
def test_help_says_what_the_memory_limit_defaults_to(command: str):
    result = run(command, "--help")
    assert "--memory-limit MIB" in result.stdout
    assert "half the physical memory" in " ".join(result.stdout.split())


def test_load_spec_reads_structured_slugs_under_the_callers_budget(tmp_path: Path):
    path = tmp_path / "spec.structuredslugs"
    path.write_text("[INPUT]\na\n[OUTPUT]\nx\n[SYS_TRANS]\na -> x'\n")
    clock = PhaseClock("compiling the structured slugs")
    message = timeout_message(lambda: load_spec(path), clock)
    assert message.startswith("timed out after 5 s while compiling the structured slugs")
