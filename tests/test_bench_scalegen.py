"""The scale bench's scenario generator writes valid, seeded scenarios of the issue's shape."""

from __future__ import annotations

import hashlib
from collections import deque
from pathlib import Path

import pytest

from support.bench_modules import bench_module
from support.cli_run import run
from teamsynth.runtime.executor import Outcome, RunOptions, simulate
from teamsynth.scenario.generate import room_walls
from teamsynth.scenario.load import parse_scenario
from teamsynth.scenario.model import Motion, ResolveAt

scalegen = bench_module("scalegen")

SHAPES = [(7, 13, 4, 0), (15, 15, 4, 0), (15, 15, 4, 1), (25, 25, 4, 3), (40, 40, 5, 2)]


@pytest.mark.parametrize(("rows", "cols", "agents", "seed"), SHAPES)
def test_every_generated_scenario_passes_teamsynth_check(
    tmp_path: Path, rows: int, cols: int, agents: int, seed: int
) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(scalegen.scenario(rows, cols, agents, seed))
    result = run("check", path)
    assert result.exit_code == 0, result.output
    assert "valid" in result.stdout


def test_the_open_variant_passes_check_and_has_no_interior_walls(tmp_path: Path) -> None:
    path = tmp_path / "open.yaml"
    path.write_text(scalegen.scenario(31, agents=2, open_=True))
    assert run("check", path).exit_code == 0
    s = parse_scenario(path.read_text())
    assert s.hidden == ()
    lay = scalegen.layout(31, agents=2, open_=True)
    interior = {(r, c) for r in range(1, 30) for c in range(1, 30)}
    assert not lay.walls & interior


def test_same_seed_same_bytes_other_seed_other_scenario() -> None:
    assert scalegen.scenario(25, seed=4) == scalegen.scenario(25, seed=4)
    assert scalegen.scenario(25, seed=4) != scalegen.scenario(25, seed=5)


@pytest.mark.parametrize(("rows", "cols", "agents", "seed"), SHAPES)
def test_team_and_hidden_world_have_the_issue_shape(
    rows: int, cols: int, agents: int, seed: int
) -> None:
    s = parse_scenario(scalegen.scenario(rows, cols, agents, seed))
    fliers = [a for a in s.agents if a.motion is Motion.OMNI]
    walkers = [a for a in s.agents if a.motion is Motion.HEADING]
    assert len(fliers) == (agents + 1) // 2 and len(walkers) == agents // 2
    assert all(set(a.capabilities) == {"fly", "sense"} for a in fliers)
    assert all(set(a.capabilities) == {"push", "grab"} for a in walkers)
    for a in walkers:  # the cell ahead of a walker's start is free: it can start moving
        assert s.grid.neighbour(a.start, a.heading) is not None
    lay = scalegen.layout(rows, cols, agents, seed)
    for a in lay.agents:
        assert _room(lay, a.patrol[0]) != _room(lay, a.patrol[1])
    assert {h.cell for h in lay.hidden} <= set(lay.gaps)
    types = {t.name: (t.action, t.resolve_at) for t in s.obstacle_types}
    assert types == {"door": ("push", ResolveAt.SELF), "uncertain": ("sense", ResolveAt.NEIGHBOURS)}
    assert {h.type for h in s.hidden} == {"door", "uncertain"}
    assert any(h.traversable is False for h in s.hidden) or rows < 15


@pytest.mark.parametrize("seed", range(6))
def test_no_room_is_cut_off_even_when_every_uncertain_cell_is_a_wall(seed: int) -> None:
    """Every arm keeps a gap that ends up passable, and the rooms form a ring."""
    lay = scalegen.layout(25, seed=seed)
    closed = lay.walls | {h.cell for h in lay.hidden if h.traversable is False}
    free = {(r, c) for r in range(25) for c in range(25)} - closed
    assert _component(free, lay.agents[0].start) == free
    for arm in room_walls(25, 25, (2, 2)):
        gaps = [g for g in lay.gaps if g in arm]
        assert len(gaps) >= 2, "several gaps per wall"
        assert any(g not in closed for g in gaps)


def test_a_small_generated_scenario_runs_to_completion() -> None:
    s = parse_scenario(scalegen.scenario(7, 13, agents=4, seed=0), "s713.yaml")
    result = simulate(s, RunOptions(cycles=1))
    assert result.outcome is Outcome.COMPLETED, result.message
    assert len(result.trace.events("resolved")) >= 1, "the run meets the hidden world"


#: sha256 (first 16 hex digits) of the bench's files as bench/scalegen.py wrote them before its
#: generator moved into the library (teamsynth.scenario.generate): the move kept every byte
BYTES_BEFORE_THE_MOVE = {
    (7, 13, 4, 0, False): "b5b606b48b793adf",
    (15, 15, 4, 1, False): "e03f0141e2cc1dd0",
    (25, 25, 4, 3, False): "29923d6e54fad756",
    (40, 40, 5, 2, False): "6b503a679726a43b",
    (31, 31, 2, 0, True): "93df9cccea7b3d71",
    (25, 25, 1, 7, False): "42d14c1d00853f30",
    (15, 15, 6, 5, False): "763de782c3051602",
}


@pytest.mark.parametrize("args", sorted(BYTES_BEFORE_THE_MOVE))
def test_the_bench_writes_the_same_bytes_as_before_its_generator_moved(args: tuple) -> None:
    digest = hashlib.sha256(scalegen.scenario(*args).encode()).hexdigest()[:16]
    assert digest == BYTES_BEFORE_THE_MOVE[args]


def test_too_small_a_grid_is_refused() -> None:
    with pytest.raises(ValueError, match="too small"):
        scalegen.layout(6)


def _room(lay, cell: tuple[int, int]) -> int:
    r, c = cell
    return 2 * (r > lay.rows // 2) + (c > lay.cols // 2)


def _component(free: set, start: tuple[int, int]) -> set:
    seen, todo = {start}, deque([start])
    while todo:
        r, c = todo.popleft()
        for n in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if n in free and n not in seen:
                seen.add(n)
                todo.append(n)
    return seen
