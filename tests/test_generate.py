"""`teamsynth generate`: seeded scenario families that pass `teamsynth check`, with the counts
asked for and every room reachable whatever the hidden world turns out to be."""

from __future__ import annotations

import dataclasses
from collections import deque
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from support.cli_run import assert_one_error_line, run
from teamsynth.scenario.generate import Family, generate, layout, rooms_of
from teamsynth.scenario.load import parse_scenario
from teamsynth.scenario.model import Motion, Patrol, Sight, Visit

FAMILIES = [
    Family(7, 7, fliers=1, walkers=1),
    Family(9, 9, fliers=2, walkers=1, seed=3),
    Family(9, 13, rooms=(2, 3), fliers=1, walkers=2, seed=1),
    Family(15, 15, rooms=(3, 3), doors=3, uncertain=4, blocked=2, interior_walls=3, seed=2),
    Family(15, 15, gaps=3, doors=2, uncertain=6, blocked=3, fliers=3, walkers=3, seed=4),
    Family(15, 21, rooms=(1, 3), fliers=1, walkers=1, objective="visit", seed=5),
    Family(12, 12, rooms=(1, 1), interior_walls=4, fliers=1, walkers=1, seed=6),
    Family(11, 11, open=True, fliers=2, walkers=0, others="observe", seed=7),
    Family(25, 25, rooms=(4, 4), walkers=5, fliers=5, seed=8),
]


@pytest.mark.parametrize("family", FAMILIES, ids=lambda f: f.default_name())
def test_every_generated_scenario_passes_check(tmp_path: Path, family: Family) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(generate(family))
    result = run("check", path)
    assert result.exit_code == 0, result.output
    assert "valid" in result.stdout


@pytest.mark.parametrize("family", FAMILIES, ids=lambda f: f.default_name())
def test_no_room_is_cut_off_even_when_every_blocked_cell_is_a_wall(family: Family) -> None:
    lay = layout(family)
    closed = lay.walls | {h.cell for h in lay.hidden if h.traversable is False}
    free = {(r, c) for r in range(lay.rows) for c in range(lay.cols)} - closed
    assert _component(free, lay.agents[0].start) == free


@st.composite
def families(draw: st.DrawFn) -> Family:
    counted = draw(st.booleans())
    uncertain = draw(st.integers(0, 4)) if counted else None
    return Family(
        rows=draw(st.integers(5, 21)),
        cols=draw(st.integers(5, 21)),
        rooms=(draw(st.integers(1, 3)), draw(st.integers(1, 3))),
        open=draw(st.booleans()) and not counted,
        gaps=draw(st.none() | st.integers(1, 3)),
        doors=draw(st.integers(0, 3)) if counted else None,
        uncertain=uncertain,
        blocked=draw(st.integers(0, uncertain)) if uncertain else None,
        interior_walls=draw(st.integers(0, 3)),
        fliers=draw(st.integers(0, 3)),
        walkers=draw(st.integers(0, 3)),
        objective=draw(st.sampled_from(["patrol", "visit"])),
        seed=draw(st.integers(0, 1000)),
    )


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(families())
def test_any_family_is_refused_saying_why_or_passes_check_with_every_room_reachable(
    family: Family,
) -> None:
    try:
        text = generate(family)
    except ValueError as e:
        assert str(e) and "does not pass check" not in str(e), str(e)
        return
    s = parse_scenario(text)
    assert len(s.agents) == family.fliers + family.walkers
    lay = layout(family)
    closed = lay.walls | {h.cell for h in lay.hidden if h.traversable is False}
    free = {(r, c) for r in range(lay.rows) for c in range(lay.cols)} - closed
    assert _component(free, lay.agents[0].start) == free


def test_the_same_seed_gives_the_same_bytes_another_seed_another_file() -> None:
    family = FAMILIES[3]
    assert generate(family) == generate(dataclasses.replace(family))
    assert generate(family) != generate(dataclasses.replace(family, seed=99))


def test_counted_doors_uncertain_and_blocked_cells_are_exactly_those_asked_for() -> None:
    family = Family(15, 15, rooms=(3, 3), doors=3, uncertain=5, blocked=2, seed=11)
    s = parse_scenario(generate(family))
    doors = [h for h in s.hidden if h.type == "door"]
    uncertain = [h for h in s.hidden if h.type == "uncertain"]
    assert (len(doors), len(uncertain)) == (3, 5)
    assert sum(h.traversable is False for h in uncertain) == 2
    assert {h.cell for h in s.hidden} <= {s.grid.cell(*g) for g in layout(family).gaps}


def test_the_team_has_the_fliers_and_walkers_asked_for_each_starting_in_its_room() -> None:
    family = Family(15, 15, rooms=(2, 3), fliers=2, walkers=4, seed=1)
    s = parse_scenario(generate(family))
    assert [a.name for a in s.agents] == [
        "quad1", "digit1", "quad2", "digit2", "digit3", "digit4"
    ]  # fmt: skip
    fliers = [a for a in s.agents if a.motion is Motion.OMNI]
    assert all(a.capabilities == {"fly", "sense"} for a in fliers)
    assert all(a.capabilities == {"push", "grab"} for a in s.agents if a not in fliers)
    rooms = rooms_of(15, 15, (2, 3))
    for k, a in enumerate(layout(family).agents):
        assert a.start in rooms[k % len(rooms)]
        assert a.patrol[1] not in rooms[k % len(rooms)], "patrols reach into another room"
    assert len({a.start for a in s.agents}) == len(s.agents)


def test_objective_and_teammate_model_are_written_for_every_agent() -> None:
    s = parse_scenario(generate(Family(9, 9, objective="visit", others="observe")))
    assert all(isinstance(a.objective, Visit) for a in s.agents)
    assert all(a.model_of(b.name).sight is Sight.OBSERVE for a in s.agents for b in s.agents
               if a is not b)  # fmt: skip
    plain = parse_scenario(generate(Family(9, 9)))
    assert all(isinstance(a.objective, Patrol) for a in plain.agents)


def test_an_open_grid_has_no_interior_walls_and_no_hidden_world() -> None:
    lay = layout(Family(13, 13, open=True))
    assert lay.hidden == () and lay.gaps == ()
    assert not lay.walls & {(r, c) for r in range(1, 12) for c in range(1, 12)}


def test_interior_walls_stand_inside_rooms_with_their_neighbours_free() -> None:
    plain = layout(Family(15, 15, rooms=(1, 1), seed=3))
    walled = layout(Family(15, 15, rooms=(1, 1), interior_walls=5, seed=3))
    extra = walled.walls - plain.walls
    assert len(extra) == 5
    for r, c in extra:
        ring = {(r + dr, c + dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1)} - {(r, c)}
        assert not ring & walled.walls


@pytest.mark.parametrize(
    ("family", "message"),
    [
        (Family(6, 6), "too small"),
        (Family(9, 9, rooms=(3, 3)), "too small for 3x3 rooms"),
        (Family(9, 9, fliers=0, walkers=0), "at least one agent"),
        (Family(9, 9, open=True, doors=1), "open grid has no gaps"),
        (Family(9, 9, uncertain=1, blocked=2), "blocked"),
        (Family(9, 9, doors=40), "need 40 gaps"),
        (Family(9, 9, rooms=(1, 2), uncertain=2, blocked=2), "can be blocked"),
        (Family(9, 9, interior_walls=50), "interior walls fit"),
    ],
)
def test_parameters_that_cannot_be_met_are_refused_saying_why(family: Family, message) -> None:
    with pytest.raises(ValueError, match=message):
        generate(family)


def test_the_command_writes_the_library_s_file(tmp_path: Path) -> None:
    out = tmp_path / "deep" / "s.yaml"
    result = run("generate", 9, "--rooms", "1x2", "--fliers", 1, "--walkers", 1, "--doors", 1,
                 "--seed", 4, "-o", out)  # fmt: skip
    assert result.exit_code == 0, result.output
    family = Family(9, 9, rooms=(1, 2), doors=1, fliers=1, walkers=1, seed=4)
    assert out.read_text() == generate(family)
    shown = run("generate", 9, "--rooms", "1x2", "--fliers", 1, "--walkers", 1, "--doors", 1,
                "--seed", 4, "--show")  # fmt: skip
    assert shown.stdout == layout(family).picture() + "\n"
    assert "D" in shown.stdout


@pytest.mark.parametrize(
    ("args", "pattern"),
    [
        (["6"], r"error: a 6x6 grid is too small for 2x2 rooms; .*"),
        (["9", "--rooms", "two"], r"error: --rooms must be DOWNxACROSS, e\.g\. 2x2, not 'two'"),
        (["9", "--open", "--doors", "2"], r"error: an open grid has no gaps .*"),
    ],
)
def test_bad_parameters_are_one_error_line(args: list[str], pattern: str) -> None:
    assert_one_error_line(run("generate", *args), pattern)


def _component(free: set, start: tuple[int, int]) -> set:
    seen, todo = {start}, deque([start])
    while todo:
        r, c = todo.popleft()
        for n in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if n in free and n not in seen:
                seen.add(n)
                todo.append(n)
    return seen
