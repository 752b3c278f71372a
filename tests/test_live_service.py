"""The live service's own rules, without robots: a waypoint into a colliding teammate's cell
is held until the teammate has moved on; the team's world holds only what robots reported,
and a region whose truth no robot has told is not resolved by the blocks."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

from teamsynth.live.connect import End
from teamsynth.live.messages import Observation, encode_json, observation_from_json
from teamsynth.live.service import LiveService
from teamsynth.live.world import LiveWorld
from teamsynth.runtime.world import Status
from teamsynth.scenario.load import load_scenario
from teamsynth.scenario.model import CollisionRule

ROOT = Path(__file__).resolve().parents[1]


class Outbox:
    """A transport that keeps what the service sends and brings nothing in."""

    closed = False

    def __init__(self):
        self.sent: list[dict] = []

    def receive(self, timeout):
        return []

    def send(self, data):
        self.sent.append(json.loads(data))

    def close(self):
        pass


def service(scenario) -> tuple[LiveService, Outbox]:
    out = Outbox()
    return LiveService(scenario, End(out, encode_json, observation_from_json)), out


def test_a_waypoint_into_a_colliding_teammates_cell_is_held_until_it_moves_on():
    door = load_scenario(ROOT / "scenarios/door.yaml")
    # the quadcopter flies over Digit in the paper; here the two are made to collide
    colliding = dataclasses.replace(
        door, collisions=(CollisionRule(frozenset({"quad", "digit"}), True),)
    )
    live, out = service(colliding)
    live.robots["digit"].cell = 15  # Digit reported standing in 15
    live.command(colliding.agent("quad"), 14, 15, ())
    assert [(c["kind"], c["agent"]) for c in out.sent] == [("hold", "quad")]
    assert not live.robots["quad"].ready
    live.observe(Observation("position", "digit", 1.0, 16), received=0.0)
    assert [(c["kind"], c.get("cell")) for c in out.sent] == [("hold", None), ("goto", 15)]
    assert out.sent[-1]["x"] == 2.5 and out.sent[-1]["y"] == 5.5  # the cell's centre, metres


def test_a_flier_is_not_held_by_a_walker_below():
    door = load_scenario(ROOT / "scenarios/door.yaml")
    live, out = service(door)
    live.robots["digit"].cell = 15
    live.command(door.agent("quad"), 14, 15, ())
    assert [(c["kind"], c.get("cell")) for c in out.sent] == [("goto", 15)]


def test_the_team_knows_only_what_robots_reported():
    scouting = load_scenario(ROOT / "scenarios/scouting.yaml")
    live, _ = service(scouting)
    assert scouting.hidden and not live.world.obstacles  # the ground truth is not read
    quad, digit = scouting.agent("quad"), scouting.agent("digit")
    world = live.world.reported(60, "uncertain", "unknown")
    assert world.obstacles[60].status is Status.HIDDEN and 60 in world.awaiting
    known = world.discover(60)
    # the quadcopter stands next to it, but its truth is not told: the blocks cannot resolve it
    assert known.resolvable_from(quad, 61) == [] and known.to_act_on(quad, 61)
    told = known.told(60, "traversable")
    assert [o.cell for o in told.resolvable_from(quad, 61)] == [60]
    assert told.resolve(60)[1] == "traversable"
    assert known.resolvable_from(digit, 61) == []  # Digit cannot sense
    # a sensing robot's report of the truth counts; a second "unknown" changes nothing
    assert known.reported(60, "uncertain", "not traversable").resolve(60)[1] == "not traversable"
    assert known.reported(60, "uncertain", "unknown") == known
    assert isinstance(told, LiveWorld)


def test_an_arrival_reported_before_the_last_one_completes_nothing():
    """A repeated `arrived` at 14 from before the robot left it for 15 is delayed on the way;
    the robot is sent back to 14: the stale report must not count as arriving there."""
    door = load_scenario(ROOT / "scenarios/door.yaml")
    live, out = service(door)
    quad = door.agent("quad")
    live.command(quad, 14, 15, ())
    live.observe(Observation("arrived", "quad", 2.0, 15), received=0.0)
    assert live.robots["quad"].ready
    live.command(quad, 15, 14, ())
    live.observe(Observation("arrived", "quad", 1.0, 14), received=0.0)  # stale
    assert not live.robots["quad"].ready
    live.observe(Observation("arrived", "quad", 3.0, 14), received=0.0)
    assert live.robots["quad"].ready
