"""A resynthesis never blocks the other agents' commands (issue 13, point 1): while the
syntheses a turn needs are pending, the agents they are for hold and a teammate they do not
concern keeps getting its waypoints; when they land, the held agents take their turn again
and the run tells the story `simulate` tells.

The pending synthesis is made slow deterministically: the worker's synthesis waits on an
Event the test sets only once it has seen the teammate's commands go out."""

from __future__ import annotations

import dataclasses
import threading
import time
from pathlib import Path

import pytest

from support.live import narrative, queue_pair
from teamsynth.live import pending
from teamsynth.live.connect import End
from teamsynth.live.messages import command_from_json, encode_json, observation_from_json
from teamsynth.live.pending import WorkerResynthesis
from teamsynth.live.robot_sim import RobotSimulator, SimOptions
from teamsynth.live.service import LiveService
from teamsynth.runtime.executor import simulate
from teamsynth.runtime.world import World
from teamsynth.scenario.load import load_scenario
from teamsynth.scenario.model import Patrol
from teamsynth.scenario.motion import start_state
from teamsynth.synth.backend import get_backend
from teamsynth.synth.result import SynthOptions

ROOT = Path(__file__).resolve().parents[1]
#: the longest the test waits for anything (a bound on a hang, not a speed asserted)
PATIENCE = 60.0


def door_with_a_second_pusher():
    """The door case study with a third agent that can push, patrolling the east room: it
    is nearer the door, so it is the helper; Digit, a pusher too, is not concerned by the
    door (it can open it, so it does not avoid it) and goes on with its patrol."""
    door = load_scenario(ROOT / "scenarios/door.yaml")
    quad, digit = door.agents
    pusher = dataclasses.replace(
        quad, name="pusher", capabilities=frozenset({"push"}), start=22, objective=Patrol(22, 24)
    )
    return dataclasses.replace(door, agents=(quad, digit, pusher))


def wait_until(condition, what: str) -> None:
    deadline = time.monotonic() + PATIENCE
    while not condition():
        if time.monotonic() > deadline:
            pytest.fail(f"waited {PATIENCE:g} s for {what}")
        time.sleep(0.005)


def test_a_teammate_keeps_getting_waypoints_while_a_helpers_synthesis_is_pending(monkeypatch):
    scenario = door_with_a_second_pusher()
    simulated = simulate(scenario)
    gate, asked = threading.Event(), threading.Event()
    solve = pending.synthesize

    def slow(world, name, objective, *args, **kwargs):
        # the syntheses for the door (the helper's way there, the quadcopter's wait) wait
        # until the test lets them go; the first ones, for the agents' own patrols, do not
        if objective != scenario.agent(name).objective:
            asked.set()
            gate.wait(PATIENCE)
        return solve(world, name, objective, *args, **kwargs)

    monkeypatch.setattr(pending, "synthesize", slow)
    service_end, robots_end = queue_pair()
    live = LiveService(scenario, End(service_end, encode_json, observation_from_json))
    robots = RobotSimulator(
        scenario, End(robots_end, encode_json, command_from_json), SimOptions(speed=60)
    )
    results: dict = {}
    threads = [
        threading.Thread(target=lambda: results.setdefault("live", live.serve()), daemon=True),
        threading.Thread(target=lambda: robots.serve(timeout=PATIENCE), daemon=True),
    ]
    for thread in threads:
        thread.start()
    try:
        assert asked.wait(PATIENCE), "no synthesis for the door was asked for"
        wait_until(lambda: live.awaiting, "the service to hold the agents the door concerns")
        assert set(live.awaiting) == {"quad", "pusher"}
        since = len(service_end.sent)

        def gotos(agent: str) -> int:
            return sum(
                c["kind"] == "goto" and c["agent"] == agent for c in service_end.sent[since:]
            )

        wait_until(lambda: gotos("digit") >= 5, "Digit's waypoints while the synthesis waits")
        assert gotos("quad") == gotos("pusher") == 0  # they hold
        assert not gate.is_set() and set(live.awaiting) == {"quad", "pusher"}
        # the commands sent meanwhile are counted apart, with their latency
        assert len(live.pending_latencies) >= 5
    finally:
        gate.set()
        for thread in threads:
            thread.join(PATIENCE)
    result = results["live"]
    assert result.outcome == "completed", result.message
    assert not live.awaiting
    # the turn taken again decides with the team as it is then: Digit, which went on
    # meanwhile, may now be the nearer pusher, and then it is the one sent to the door
    story = narrative([e.to_json() for t in result.trace.ticks for e in t.events])
    assert (
        story[:2]
        == narrative([e.to_json() for t in simulated.trace.ticks for e in t.events])[:2]
        == [("discovered", "quad", 47, "door"), ("help_requested", "quad", 47, "door", "push")]
    )
    (helper,) = {e[1] for e in story if e[0] == "helper_assigned"}
    assert helper in {"digit", "pusher"}
    assert story[-1] == ("resolved", helper, 47, "door", "opened")
    assert result.trace.end["pending_commands"] == len(result.pending_latencies) >= 5


@pytest.mark.parametrize(("case", "solved"), [("door", 1), ("door-belief", 2)])
def test_a_synthesis_is_known_by_the_teammates_its_agent_models(monkeypatch, case, solved):
    """A turn taken again finds its synthesis solved when nothing it is made from changed:
    where an ignored teammate stands is not part of it (door: Digit ignores the quadcopter),
    where a modelled one stands is (door-belief: Digit models it through belief)."""
    asked: list[str] = []
    monkeypatch.setattr(pending, "synthesize", lambda world, name, *a, **k: asked.append(name))
    scenario = load_scenario(ROOT / f"scenarios/{case}.yaml")
    quad, digit = scenario.agent("quad"), scenario.agent("digit")
    worker = WorkerResynthesis(scenario, get_backend("builtin"), SynthOptions())
    worker.blocking = True
    world = World.initial(scenario)
    here = start_state(digit.motion, digit.start, digit.heading)
    for cell in (14, 15):  # the quadcopter one cell further
        quad_at = {"quad": start_state(quad.motion, cell, None)}
        worker._solve(world, "digit", digit.objective, here, False, SynthOptions(), quad_at, {})
    worker.close()
    assert asked == ["digit"] * solved


def test_a_synthesis_a_put_back_turn_had_found_solved_is_kept_for_the_turn_taken_again(
    monkeypatch,
):
    """Digit's synthesis is solved, the quadcopter's is pending: the turn is put back. While
    it waits another decision stands (a teammate's tick); the turn taken again still finds
    Digit's solved, and asks for no synthesis a second time."""
    asked: list[str] = []
    gate = threading.Event()

    def fake(world, name, *args, **kwargs):
        asked.append(name)
        if name == "quad":
            gate.wait(PATIENCE)
        return name

    monkeypatch.setattr(pending, "synthesize", fake)
    scenario = load_scenario(ROOT / "scenarios/door.yaml")
    worker = WorkerResynthesis(scenario, get_backend("builtin"), SynthOptions())
    world = World.initial(scenario)

    def solve(name: str) -> object:
        agent = scenario.agent(name)
        here = start_state(agent.motion, agent.start, agent.heading)
        return worker._solve(world, name, agent.objective, here, False, SynthOptions(), {}, {})

    def solved(name: str) -> object:
        deadline = time.monotonic() + PATIENCE
        while time.monotonic() < deadline:
            try:
                return solve(name)
            except pending.SynthesisPending:
                time.sleep(0.005)
        pytest.fail(f"{name}'s synthesis did not land")

    try:
        assert solved("digit") == "digit"
        with pytest.raises(pending.SynthesisPending):
            solve("quad")
        waits = worker.missed()
        assert set(waits) == {"quad"}
        worker.commit(set().union(*waits.values()))  # another decision stands meanwhile
        gate.set()
        assert (solved("digit"), solved("quad")) == ("digit", "quad")
        assert asked == ["digit", "quad"]
    finally:
        gate.set()
        worker.close()
