"""The contract every controller kind is held to (`teamsynth.runtime.controller.Controller`).

Not collected itself (no `Test` prefix): a controller kind's test module subclasses it as
`class TestXxxContract(ControllerContract)` and implements `start()` (and `inputs()` if the
run sets inputs of its spec, as assignable coordination does).

The world is a ring corridor that Digit walks round on its patrol: at each corner it arrives
walking into a wall and must turn. Stopping there would strand it for good (standing, it
restarts only straight ahead), so a controller that knows its spec's winning set refuses that
safe action, as it refuses a reversal, which Digit's motion model does not have.
"""

from __future__ import annotations

from collections.abc import Iterator

from teamsynth.runtime.controller import Controller
from teamsynth.scenario.load import parse_scenario
from teamsynth.scenario.model import Patrol, Scenario
from teamsynth.scenario.motion import Pose, State, left_of, moves, right_of, start_state

RING = """\
name: ring
grid:
  map: |
    #######
    #.....#
    #.###.#
    #.....#
    #######
obstacle_types:
  door: {action: push, resolve_at: self}
hidden: []
agents:
  digit: {capabilities: [push], motion: heading, start: 8, heading: E, patrol: [12, 22]}
"""
#: more than two rounds of the ring (14 cells, four turns)
STEPS = 40

_SCENARIO: list[Scenario] = []
#: one start per (contract class): a synthesis each, shared by its tests
_STARTED: dict[str, Controller] = {}


def ring() -> Scenario:
    if not _SCENARIO:
        _SCENARIO.append(parse_scenario(RING, "ring.yaml"))
    return _SCENARIO[0]


class ControllerContract:
    #: whether the controller knows its spec's winning set (a SLUGS automaton does not: it
    #: takes every move the motion model allows as safe)
    knows_winning_set = True
    #: whether an accepted safe action moves the controller onto it (an automaton has no node
    #: there: it answers itself, and the run resynthesizes it)
    follows_safe_actions = False

    def start(self, scenario: Scenario, agent: str) -> Controller:
        """The kind's controller for `agent`'s own objective, on its start state."""
        raise NotImplementedError("a contract subclass says which controller it tests")

    def inputs(self, controller: Controller) -> dict[str, int | bool]:
        """What the run tells the controller before a step (nothing: no agent to observe)."""
        return {}

    # -- helpers -----------------------------------------------------------------------------
    def started(self) -> Controller:
        key = f"{type(self).__module__}.{type(self).__qualname__}"
        if key not in _STARTED:
            _STARTED[key] = self.start(ring(), "digit")
        return _STARTED[key]

    def walk(self, steps: int = STEPS) -> Iterator[tuple[Controller, State, Controller]]:
        """(controller, proposed state, controller moved there), following its proposals."""
        controller = self.started()
        for _ in range(steps):
            state, moved = controller.propose(self.inputs(controller))
            yield controller, state, moved
            controller = moved

    def at_a_corner(self) -> Controller:
        """The controller where Digit walks into the wall ahead."""
        grid = ring().grid
        for controller, _, _ in self.walk():
            s = controller.state
            if isinstance(s, Pose) and s.moving and grid.neighbour(s.cell, s.heading) is None:
                return controller
        raise AssertionError("Digit never reached a corner of the ring")

    # -- the contract --------------------------------------------------------------------------
    def test_it_starts_on_the_agents_start_state_for_its_own_objective(self) -> None:
        digit = ring().agent("digit")
        controller = self.started()
        assert controller.agent == "digit" and controller.objective == Patrol(12, 22)
        assert controller.state == start_state(digit.motion, digit.start, digit.heading)
        assert controller.avoided == ()

    def test_its_values_encode_its_state(self) -> None:
        for controller, _, _ in self.walk(10):
            assert controller.encoding.state(controller.values()) == controller.state

    def test_each_proposal_is_a_move_of_the_motion_model_and_the_controller_moved_there(
        self,
    ) -> None:
        grid = ring().grid
        for controller, state, moved in self.walk():
            before = controller.state
            assert state in moves(ring().agent("digit").motion, grid, before), (before, state)
            assert moved.state == state
            assert controller.state == before, "proposing moved the controller itself"

    def test_following_its_proposals_patrols_the_ring(self) -> None:
        cells = [state.cell for _, state, _ in self.walk() if isinstance(state, Pose)]
        visits = [c for c in cells if c in (12, 22)]
        # A then B, over and over: two patrol cycles at least
        assert visits[:4] == [12, 22, 12, 22], cells

    def test_equal_memories_on_equal_states_make_equal_moves(self) -> None:
        """What the run's livelock check relies on; the ring is a cycle, so memories recur."""
        seen: dict[object, State] = {}
        recurred = 0
        for controller, state, _ in self.walk():
            key = (controller.memory(), controller.state)
            recurred += key in seen
            assert seen.setdefault(key, state) == state, key
        assert recurred, "the walk never came back to a memory it had"

    def test_its_own_move_is_an_accepted_safe_action(self) -> None:
        for controller, state, _ in self.walk(20):
            accepted = controller.accepts(state, self.inputs(controller))
            assert accepted is not None, (controller.state, state)
            assert accepted.agent == controller.agent
            assert accepted.objective == controller.objective
            if self.follows_safe_actions:
                assert accepted.state == state

    def test_stopping_where_it_could_never_move_again_is_refused(self) -> None:
        controller = self.at_a_corner()
        here = controller.state
        assert isinstance(here, Pose)
        stop = Pose(here.cell, here.heading, False)
        accepted = controller.accepts(stop, self.inputs(controller))
        if self.knows_winning_set:
            assert accepted is None, f"stopping at {here} strands Digit for good"
        else:
            assert accepted is controller
        # the turn along the ring is what it does, and accepted
        grid = ring().grid
        turns = [
            Pose(n, side, True)
            for side in (left_of(here.heading), right_of(here.heading))
            if (n := grid.neighbour(here.cell, side)) is not None
        ]
        turn, _ = controller.propose(self.inputs(controller))
        assert turn in turns
        assert controller.accepts(turn, self.inputs(controller)) is not None

    def test_a_move_the_motion_model_forbids_is_refused(self) -> None:
        """A reversal, which only a controller that knows its spec can tell apart: safe action
        replanning offers only the motion model's moves anyway."""
        controller = next(c for c, _, _ in self.walk() if getattr(c.state, "moving", False))
        here = controller.state
        assert isinstance(here, Pose)
        behind = right_of(right_of(here.heading))
        back = ring().grid.neighbour(here.cell, behind)
        assert back is not None, f"Digit walks from {here.cell}, so the cell behind is free"
        reversal = Pose(back, behind, True)
        assert reversal not in moves(ring().agent("digit").motion, ring().grid, here)
        accepted = controller.accepts(reversal, self.inputs(controller))
        assert (accepted is None) is self.knows_winning_set
