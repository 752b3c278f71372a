"""`teamsynth plot`: pictures of the golden runs, checked by the colour under known cells."""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path

import pytest
from PIL import Image

from support.cli_run import run
from support.pictures import inner_wall, near, rgb
from support.scenario_cases import scenario_run
from support.trace_checks import back_at_depth_zero, episode, events
from teamsynth.runtime.trace import Trace, read_trace, write_trace
from teamsynth.runtime.world import Status
from teamsynth.view import drawing, palette
from teamsynth.view.drawing import PictureError, load_run
from teamsynth.view.plot import draw_plot, panel_spans, save_picture

DOOR, SCOUTING, CHAIN = (scenario_run(n).golden_path for n in ("door", "scouting", "chain"))


def colour_at(image: Image.Image, xy: tuple[int, int]) -> tuple[int, int, int]:
    return image.convert("RGB").getpixel(xy)


def assert_colour(image: Image.Image, xy: tuple[int, int], expected: str, what: str) -> None:
    got = colour_at(image, xy)
    assert near(got, expected, tolerance=2), (
        f"{what}: pixel {xy} is {got}, expected {rgb(expected)} ({expected})"
    )


def saved(picture, path: Path) -> Image.Image:
    save_picture(picture, path)
    with Image.open(path) as image:
        return image.convert("RGB")


def untouched_free_cell(run) -> int:
    """A free cell no agent ever stands in and no objective or event marks."""
    visited = {s.cell for t in run.trace.ticks for s in t.agents.values()}
    marked = {c for a in run.scenario.agents for c in a.objective.cells}
    marked |= {e.get("cell") for _, e in run.trace.events()} | set(run.world_after(-1).obstacles)
    return next(c for c in run.scenario.grid.free_cells if c not in visited | marked)


def cut(run, last: int, outcome: str = "step limit") -> Trace:
    """The run's trace ending after tick `last`, as a run stopped there would have written it."""
    ticks = tuple(t for t in run.trace.ticks if t.tick <= last)
    return dataclasses.replace(
        run.trace, ticks=ticks, end={"type": "end", "outcome": outcome, "ticks": last}
    )


@pytest.fixture(scope="module")
def door_png(door_run, tmp_path_factory):
    picture = draw_plot(door_run)
    return picture, saved(picture, tmp_path_factory.mktemp("plot") / "door.png")


@pytest.fixture(scope="module")
def door_panels(door_run, tmp_path_factory):
    picture = draw_plot(door_run, panels=True)
    return picture, saved(picture, tmp_path_factory.mktemp("plot") / "door-panels.png")


# --- the whole run -------------------------------------------------------------------------


def test_wall_free_and_opened_door_cells_have_their_colours_at_the_end_of_the_door_run(
    door_run, door_png
):
    picture, image = door_png
    assert image.size == (round(picture.figure.bbox.width), round(picture.figure.bbox.height))
    door = episode(door_run.trace)
    assert door.resolution["outcome"] == "opened"
    assert_colour(image, picture.pixel(inner_wall(door_run.scenario.grid)), palette.WALL, "wall")
    assert_colour(image, picture.pixel(untouched_free_cell(door_run)), palette.FREE, "free")
    assert_colour(image, picture.pixel(door.cell), palette.DOOR_OPEN, "door opened by digit")


def test_each_agent_path_is_drawn_in_its_own_colour_beside_the_cell_centre(door_run, door_png):
    picture, image = door_png
    grid = door_run.scenario.grid
    colours = palette.agent_colours(door_run.agents)
    offsets = drawing.agent_offsets(door_run.agents)
    for name in ("quad", "digit"):
        # halfway along the agent's first step, at its own offset from the centres
        cells = door_run.cells(name, 0, door_run.last)
        a, b = cells[0], next(c for c in cells if c != cells[0])
        (xa, ya), (xb, yb) = drawing.centre(grid, a), drawing.centre(grid, b)
        x = xa + 0.45 * (xb - xa) + offsets[name][0]
        y = ya + 0.45 * (yb - ya) + offsets[name][1]
        px, py = picture.grids[0].transData.transform((x, y))
        got = colour_at(image, (int(px), int(picture.figure.bbox.height - py)))
        want = rgb(colours[name])
        # the path is drawn a little transparent over white
        assert sum(abs(g - w) for g, w in zip(got, want, strict=True)) < 90, (name, got, want)
        assert offsets[name] != (0, 0)


def test_uncertain_regions_end_as_sensed_wall_and_sensed_free_in_scouting(tmp_path):
    scouting = load_run(SCOUTING)
    picture = draw_plot(scouting)
    image = saved(picture, tmp_path / "scouting.png")
    expected = {"not traversable": palette.SENSED_WALL, "traversable": palette.SENSED_FREE}
    sensed = events(scouting.trace, "resolved")
    assert {e["outcome"] for _, e in sensed} == set(expected)
    for _, e in sensed:
        assert_colour(
            image,
            picture.pixel(e["cell"]),
            expected[e["outcome"]],
            f"{e['cell']} is {e['outcome']}",
        )


def test_a_hidden_obstacle_is_free_in_its_middle_until_it_is_discovered(door_run, tmp_path):
    door = episode(door_run.trace)
    write_trace(tmp_path / "early.jsonl", cut(door_run, door.found - 1))
    run_early = load_run(tmp_path / "early.jsonl")
    assert run_early.world_after(door.found - 1).obstacles[door.cell].status is Status.HIDDEN
    picture = draw_plot(run_early)
    image = saved(picture, tmp_path / "early.png")
    assert_colour(image, picture.pixel(door.cell), palette.FREE, "undiscovered door")


def test_the_event_list_numbers_the_coordination_of_the_door(door_run):
    picture = draw_plot(door_run)
    texts = [t.get_text() for t in picture.figure.texts]
    listed = [t for t in texts if re.match(r"t\d", t)]
    door = episode(door_run.trace)
    found, cell, at = door.discovered, door.cell, door.discovered["from"]
    ((asked_at, asked),) = events(door_run.trace, "help_requested")
    ((assigned_at, helper),) = events(door_run.trace, "helper_assigned")
    (state,) = helper["resolution_states"]
    assert listed == [
        f"t{door.found} {found['agent']} discovers door at {cell} (from {at})",
        f"t{asked_at}–{door.resolved - 1} {asked['agent']} waits at {at}: "
        f"needs {asked['action']} on door at {cell}",
        f"t{assigned_at} {helper['agent']} assigned: {asked['action']} door at {cell} from {state}",
        f"t{door.resolved} {door.resolution['agent']} resolves door at {cell}: opened",
    ]


# --- panels --------------------------------------------------------------------------------


def test_door_panels_split_at_the_discovery_and_the_last_return_to_depth_zero(door_run):
    spans = panel_spans(door_run)
    found, back, last = (
        episode(door_run.trace).found,
        back_at_depth_zero(door_run.trace),
        door_run.last,
    )
    assert [(s.first, s.last) for s in spans] == [(0, found), (found, back), (back, last)]
    assert [(s.notes_from, s.notes_to) for s in spans] == [
        (0, found - 1),
        (found, back),
        (back + 1, last),
    ]


def test_chain_panels_cover_both_nested_episodes_in_the_middle():
    chain = load_run(CHAIN)
    spans = panel_spans(chain)
    # the first discovery opens the middle panel; the stack is back to depth 0 only at its end
    found = [t for t, _ in events(chain.trace, "discovered")]
    back = back_at_depth_zero(chain.trace)
    assert len(found) == 2 and back > max(found)
    assert [(s.first, s.last) for s in spans] == [
        (0, found[0]),
        (found[0], back),
        (back, chain.last),
    ]


def test_panels_are_three_grids_side_by_side_showing_the_door_hidden_closed_then_open(
    door_run, door_panels, door_png
):
    picture, image = door_panels
    assert len(picture.grids) == 3 and len(picture.figure.axes) == 3
    assert image.size[0] > 1.5 * door_png[1].size[0]
    xs = [ax.get_position().x0 for ax in picture.grids]
    assert xs == sorted(xs)
    cell = episode(door_run.trace).cell
    assert_colour(image, picture.pixel(cell, 0), palette.FREE, "panel 1: still hidden")
    assert_colour(image, picture.pixel(cell, 1), palette.DOOR_CLOSED, "panel 2: closed")
    assert_colour(image, picture.pixel(cell, 2), palette.DOOR_OPEN, "panel 3: open")
    assert [ax.get_title(loc="left").split(" (")[0] for ax in picture.grids] == [
        "1 · before the violation",
        "2 · while resolving",
        "3 · after resolution",
    ]


def test_a_run_cut_before_the_resolution_has_a_last_panel_saying_so(door_run, tmp_path):
    door = episode(door_run.trace)
    stop = (door.found + door.resolved) // 2
    assert door.found < stop < door.resolved
    write_trace(tmp_path / "cut.jsonl", cut(door_run, stop))
    spans = panel_spans(load_run(tmp_path / "cut.jsonl"))
    assert [(s.first, s.last) for s in spans] == [(0, door.found), (door.found, stop), (stop, stop)]
    assert spans[2].title == "3 · never resolved: step limit"


def without_coordination(trace: Trace) -> Trace:
    ticks = tuple(
        dataclasses.replace(t, events=tuple(e for e in t.events if e["event"] == "goal_reached"))
        for t in trace.ticks
    )
    return dataclasses.replace(trace, ticks=ticks)


def test_panels_of_a_run_without_coordination_is_an_error_naming_the_way_out(tmp_path):
    path = tmp_path / "calm.jsonl"
    write_trace(path, without_coordination(read_trace(DOOR)))
    with pytest.raises(PictureError, match="without --panels"):
        panel_spans(load_run(path))
    result = run("plot", path, "--panels", "-o", tmp_path / "calm.png")
    assert result.exit_code == 2
    assert re.fullmatch(r"error: --panels .* plot it without --panels\n", result.stderr)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["calm.jsonl"]
    assert run("plot", path, "-o", tmp_path / "calm.png").exit_code == 0


# --- formats and files ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "suffix, magic", [(".png", b"\x89PNG"), (".svg", b"<?xml"), (".pdf", b"%PDF")]
)
def test_the_extension_picks_the_format_and_reruns_give_the_same_bytes(tmp_path, suffix, magic):
    a, b = tmp_path / f"a{suffix}", tmp_path / f"b{suffix}"
    for target in (a, b):
        result = run("plot", SCOUTING, "--panels", "-o", target)
        assert result.exit_code == 0, result.output
        assert result.stdout == f"{target}: 3 panels\n"
    assert a.read_bytes().startswith(magic)
    if suffix == ".svg":
        assert "<svg" in a.read_text()
    assert a.read_bytes() == b.read_bytes()


def test_without_o_the_picture_goes_beside_the_trace(tmp_path):
    trace = tmp_path / "door.jsonl"
    trace.write_text(DOOR.read_text())
    result = run("plot", trace, "-q")
    assert result.exit_code == 0 and result.stdout == ""
    with Image.open(tmp_path / "door.png") as image:
        assert image.format == "PNG"


def not_a_world_header(tmp_path: Path) -> Path:
    lines = DOOR.read_text().splitlines(keepends=True)
    path = tmp_path / "old.jsonl"
    path.write_text('{"type": "header", "scenario": "door"}\n' + "".join(lines[1:]))
    return path


def outside_the_grid(tmp_path: Path) -> Path:
    """The door trace with quad one cell past the grid's last at tick 0."""
    lines = [json.loads(line) for line in DOOR.read_text().splitlines()]
    grid = lines[0]["world"]["grid"]
    lines[1]["agents"]["quad"]["cell"] = grid["rows"] * grid["cols"]
    path = tmp_path / "far.jsonl"
    path.write_text("".join(json.dumps(line) + "\n" for line in lines))
    return path


@pytest.mark.parametrize(
    "make, output, message",
    [
        (lambda d: d / "missing.jsonl", "out.png", r".*missing\.jsonl: cannot read file: .*"),
        (lambda d: Path(__file__), "out.png", r".*test_plot\.py:1:\d+: not JSON: .*"),
        (not_a_world_header, "out.png", r".*old\.jsonl:1: the header has no usable world record.*"),
        (outside_the_grid, "out.png", r".*far\.jsonl: tick 0: quad is at cell \d+, outside .*"),
        (
            lambda d: DOOR,
            "out.jpg",
            r".*out\.jpg: cannot tell the picture format from '\.jpg'; "
            r"formats are: \.png, \.svg, \.pdf",
        ),
        (lambda d: DOOR, "out", r".*out: cannot tell the picture format from no extension; .*"),
    ],
)
def test_bad_input_is_one_error_line_exit_2_and_no_file(tmp_path, make, output, message):
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    result = run("plot", make(tmp_path), "-o", out_dir / output)
    assert result.exit_code == 2, result.output
    assert result.stdout == ""
    assert len(result.stderr.splitlines()) == 1 and "Traceback" not in result.stderr
    assert re.fullmatch("error: " + message, result.stderr.strip()), result.stderr
    assert list(out_dir.iterdir()) == []


def test_a_failed_save_leaves_neither_the_target_nor_a_temporary_file(
    door_run, tmp_path, monkeypatch
):
    picture = draw_plot(door_run)

    def broken(*args, **kwargs):
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(picture.figure, "savefig", broken)
    with pytest.raises(RuntimeError):
        save_picture(picture, tmp_path / "x.png")
    assert list(tmp_path.iterdir()) == []


def test_the_readme_shows_each_case_study_from_docs():
    root = Path(__file__).parents[1]
    readme = (root / "README.md").read_text()
    for case in ("door", "scouting", "chain"):
        assert f"](docs/{case}.png)" in readme
        with Image.open(root / "docs" / f"{case}.png") as image:
            assert image.format == "PNG" and image.size[0] > 1000
