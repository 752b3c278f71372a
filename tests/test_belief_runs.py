"""Runs with teammates modelled through belief (issue 11, points 3 and 5): what each agent is
fed and what its trace says it saw or believed, the case studies' stories told again with
Digit believing the quadcopter, the belief scenarios of tests/scenarios, replay's refusal of a
malformed `observed` record, and every belief strategy checked by the verifier."""

from __future__ import annotations

import dataclasses
import json

import pytest

from support.cli_run import assert_one_error_line, run
from support.scenario_cases import RUNS, ScenarioRun, scenario_run
from support.trace_checks import cells_of, check_observed, events
from teamsynth.compiler.compile import compile_agent
from teamsynth.runtime import executor, resynthesis
from teamsynth.runtime.executor import simulate
from teamsynth.runtime.replay import replay
from teamsynth.runtime.trace import TraceError, parse_trace, read_trace, scenario_from_header
from teamsynth.scenario.load import load_scenario
from teamsynth.scenario.model import Scenario, Sight
from teamsynth.scenario.visibility import visible
from teamsynth.synth.agent import solve_agent
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.result import SynthOptions, Verdict
from teamsynth.synth.verify import verify

CASE_STUDIES = ("door", "scouting", "chain")


def believes(scenario: Scenario) -> bool:
    return any(
        a.model_of(o.name).sight is Sight.BELIEF
        for a in scenario.agents
        for o in scenario.agents
        if o is not a
    )


BELIEF_RUNS = [r for r in RUNS if believes(r.case.scenario())]


def test_the_registry_holds_the_belief_scenarios_of_issue_11():
    names = {r.name for r in BELIEF_RUNS}
    assert names == {f"{c}-belief" for c in CASE_STUDIES} | {"doorway_belief", "three_belief"}


def story(trace) -> list[tuple]:
    """The coordination of a run: who discovered, asked for, was sent to and resolved what."""
    wanted = ("discovered", "help_requested", "helper_assigned", "resolved")
    return [
        (e.kind, e["agent"], e["cell"], e["obstacle"], e.get("outcome"))
        for _, e in trace.events()
        if e.kind in wanted
    ]


@pytest.mark.parametrize("study", CASE_STUDIES)
def test_case_study_through_belief_makes_the_same_discoveries_helpers_and_resolutions(study):
    believing = scenario_run(f"{study}-belief").run()
    observed_fully = read_trace(scenario_run(study).golden_path)
    assert story(believing.trace) == story(observed_fully)
    assert believing.outcome.value == observed_fully.end["outcome"] == "completed"


@pytest.mark.parametrize("case", BELIEF_RUNS, ids=lambda r: r.name)
def test_each_believing_agent_records_the_teammate_where_it_sees_it_and_its_region_elsewhere(
    case: ScenarioRun,
):
    """check_trace's rule (support/trace_checks.py, run on every trace), and here both forms
    met: every belief run both sees its teammate and loses sight of it."""
    assert check_observed(case.case.scenario(), case.run().trace) == {int, str}


def test_the_trace_header_keeps_the_belief_models_so_a_replay_knows_the_regions():
    trace = read_trace(scenario_run("doorway_belief").golden_path)
    rebuilt = scenario_from_header(trace.header)
    walker = rebuilt.agent("walker")
    model = walker.model_of("flier")
    assert model.sight is Sight.BELIEF and model.radius == 4
    assert [r.name for r in model.regions] == ["west", "door", "east"]
    assert rebuilt.collide(walker, rebuilt.agent("flier"))  # the override, read back


def test_walker_and_low_flier_both_cross_the_doorway_one_giving_way_to_the_other():
    result = scenario_run("doorway_belief").run()
    scenario = scenario_run("doorway_belief").case.scenario()
    grid = scenario.grid
    (doorway,) = [c for c in grid.free_cells if grid.row_col(c)[1] == grid.cols // 2]
    for name in ("walker", "flier"):
        assert doorway in cells_of(result.trace, name), name
    given = events(result.trace, "gave_way")
    assert given, "a crossing at a one-cell doorway needs one to give way"
    assert {e["agent"] for _, e in given} <= {"walker", "flier"}
    for _, e in given:
        assert e["pocket"] != doorway


def test_three_agents_through_belief_sense_the_region_and_open_the_door():
    result = scenario_run("three_belief").run()
    assert story(result.trace) == [
        ("discovered", "walker", 20, "uncertain", None),
        ("help_requested", "walker", 20, "uncertain", None),
        ("helper_assigned", "quad", 20, "uncertain", None),
        ("resolved", "quad", 20, "uncertain", "traversable"),
        ("discovered", "quad", 22, "door", None),
        ("help_requested", "quad", 22, "door", None),
        ("helper_assigned", "pusher", 22, "door", None),
        ("resolved", "pusher", 22, "door", "opened"),
    ]


# ---- replay refuses a malformed observed record ------------------------------------------
def doorway_lines() -> list[dict]:
    text = scenario_run("doorway_belief").golden_path.read_text()
    return [json.loads(line) for line in text.splitlines()]


def with_observed(agent: str, observed) -> str:
    lines = doorway_lines()
    lines[3]["agents"][agent]["observed"] = observed
    return "".join(json.dumps(line) + "\n" for line in lines)


@pytest.mark.parametrize(
    ("agent", "observed", "said"),
    [
        ("walker", {"quad": 19}, "naming the teammates it models through belief \\(flier\\)"),
        ("walker", {"flier": "north"}, 'flier is "north"; expected .*: west, door, east'),
        ("walker", {"flier": 13}, "flier is 13; expected a free cell"),
        ("walker", {"flier": True}, "flier is true"),
        ("walker", ["flier"], "is an object"),
        ("flier", {"walker": 19}, "\\(none\\)"),
    ],
)
def test_replay_refuses_a_malformed_observed_record_with_one_line(agent, observed, said, tmp_path):
    text = with_observed(agent, observed)
    with pytest.raises(TraceError, match=f"tick 2: {agent}'s observed .*{said}"):
        replay(parse_trace(text))
    path = tmp_path / "bad.jsonl"
    path.write_text(text)
    good = scenario_run("doorway_belief").golden_path
    assert_one_error_line(run("trace", "diff", good, path, "-q"), f".*tick 2: {agent}'s .*")


def test_replay_accepts_the_observed_record_it_wrote():
    assert replay(parse_trace(with_observed("walker", {"flier": "east"}))).last > 0


# ---- verification ------------------------------------------------------------------------
SPECS = sorted({(r.case.path, a.name) for r in BELIEF_RUNS for a in r.case.scenario().agents})
#: SLUGS's layers, and the attractor route's (`--layers attractor`), each read off as an
#: automaton for the verifier
LAYERINGS = {n: SynthOptions(strategy_layers=n) for n in ("slugs", "attractor")}


@pytest.mark.parametrize("layering", LAYERINGS)
@pytest.mark.parametrize(("path", "agent"), SPECS, ids=lambda x: getattr(x, "stem", x))
def test_every_belief_scenario_strategy_passes_verification(path, agent, layering):
    scenario = load_scenario(path)
    compiled = compile_agent(scenario, agent)
    options = LAYERINGS[layering]
    result = solve_agent(compiled, BuiltinBackend(), options)
    assert result.verdict is Verdict.REALIZABLE
    report = verify(compiled.spec(), result.strategy, options.semantics)
    assert report.ok, report


#: every run in the registry that completes and whose agents model a teammate, seen or
#: through belief (the corridor's true deadlock has no strategy to check)
MODELLING_RUNS = [
    r.name
    for r in RUNS
    if r.options.coordination == "resynthesis"
    and r.expected is executor.Outcome.COMPLETED
    and any(
        a.model_of(b.name).sight is not Sight.IGNORE
        for a in r.case.scenario().agents
        for b in r.case.scenario().agents
        if a is not b
    )
]


def test_the_verified_runs_include_belief_and_collision_avoidance():
    assert {"door-belief", "three_belief", "doorway_digits", "three_walkers"} <= set(MODELLING_RUNS)


@pytest.mark.parametrize("name", MODELLING_RUNS)
def test_every_spec_a_run_with_teammates_synthesizes_has_a_strategy_that_passes_verification(
    name, monkeypatch
):
    """Not only the start: each spec the run compiles for an agent that models a teammate
    (resyntheses from where the agents stand, with the teammates' cells seen or believed
    from there, collision avoidance on where they can collide), solved with an explicit
    automaton and checked by the verifier."""
    compiled = []

    def recording(*args, **kwargs):
        compiled.append(compile_agent(*args, **kwargs))
        return compiled[-1]

    monkeypatch.setattr(resynthesis, "compile_agent", recording)
    case = scenario_run(name)
    run = simulate(case.case.scenario(), case.options)
    modelling = [c for c in compiled if c.encoding.other_cells]
    assert modelling, "the run synthesizes for an agent that models a teammate"
    options = SynthOptions()
    for c in modelling:
        result = solve_agent(c, BuiltinBackend(), options)
        if result.verdict is not Verdict.REALIZABLE and run.trace.events("held"):
            continue  # a hold's release tried in vain (deadlock_hold.py): no strategy made
        assert result.verdict is Verdict.REALIZABLE, c.source
        report = verify(c.spec(), result.strategy, options.semantics)
        assert report.ok, (c.source, report)


def test_the_run_feeds_a_believing_controller_what_its_agent_sees_before_its_move(monkeypatch):
    """Before each move the walker's controller gets the flier's cell where the walker, from
    the cell it stands on, sees it, else the value of the belief region holding it (the
    values after the cells, in the regions' order)."""
    fed = []
    inputs = executor.Execution.inputs

    def recording(run, agent):
        got = inputs(run, agent)
        fed.append((agent.name, dict(run.team.states), got))
        return got

    monkeypatch.setattr(executor.Execution, "inputs", recording)
    case = scenario_run("doorway_belief")
    scenario = case.case.scenario()
    simulate(scenario, case.options)
    grid, model = scenario.grid, scenario.agent("walker").model_of("flier")
    first = max(grid.free_cells) + 1
    regions = model.partition(grid)
    forms = set()
    for name, states, got in fed:
        if name != "walker":
            assert "cell_walker" in got and got["cell_walker"] == states["walker"]  # observed
            continue
        here, there = states["walker"], states["flier"]
        if visible(grid, here, there, model.radius):
            expected = there
        else:
            (expected,) = [first + k for k, r in enumerate(regions) if there in r.cells]
        assert got["cell_flier"] == expected, (here, there, got)
        forms.add(expected >= first)
    assert forms == {True, False}


def test_a_held_believing_agent_still_records_what_it_sees():
    """With SLUGS's layers the doorway's walker is held while the flier passes (its wait
    models no teammate); its trace still says, each tick, where it sees or believes the
    flier."""
    case = scenario_run("doorway_belief")
    options = dataclasses.replace(case.options, synth=SynthOptions(strategy_layers="slugs"))
    run = simulate(case.case.scenario(), options)
    assert [e.agent for _, e in run.trace.events("held")] == ["walker"]
    assert check_observed(case.case.scenario(), run.trace) == {int, str}
