"""`teamsynth plot`: pictures of the golden runs, checked by the colour under known cells."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest
from matplotlib.colors import to_rgb
from PIL import Image

from support.cli_run import run
from teamsynth.runtime.trace import Trace, read_trace, write_trace
from teamsynth.runtime.world import Status
from teamsynth.view import drawing
from teamsynth.view.drawing import PictureError, load_run
from teamsynth.view.plot import draw_plot, panel_spans, save_picture

GOLDEN = Path(__file__).parent / "golden"
DOOR, SCOUTING, CHAIN = (GOLDEN / f"{n}.jsonl" for n in ("door", "scouting", "chain"))
DOOR_CELL = 47




def colour_at(image: Image.Image, xy: tuple[int, int]) -> tuple[int, int, int]:
    return image.convert("RGB").getpixel(xy)


def assert_colour(image: Image.Image, xy: tuple[int, int], expected: str, what: str) -> None:
    got = colour_at(image, xy)
    want = tuple(round(v * 255) for v in to_rgb(expected))
    assert all(abs(g - w) <= 2 for g, w in zip(got, want, strict=True)), (
        f"{what}: pixel {xy} is {got}, expected {want} ({expected})")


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


def inner_wall(run) -> int:
    """A wall cell with free cells on both sides (inside the shown part of the grid)."""
    grid = run.scenario.grid
    return next(c for c in sorted(grid.walls)
                if grid.free(c - 1) and grid.free(c + 1) and c % grid.cols not in (0,))


@pytest.fixture(scope="module")
def door_run():
    return load_run(DOOR)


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
        door_run, door_png):
    picture, image = door_png
    assert image.size == (round(picture.figure.bbox.width), round(picture.figure.bbox.height))
    assert_colour(image, picture.pixel(inner_wall(door_run)), drawing.WALL, "wall")
    assert_colour(image, picture.pixel(untouched_free_cell(door_run)), drawing.FREE, "free")
    assert_colour(image, picture.pixel(DOOR_CELL), drawing.DOOR_OPEN, "door opened by digit")


def test_each_agent_path_is_drawn_in_its_own_colour_beside_the_cell_centre(door_run, door_png):
    picture, image = door_png
    grid = door_run.scenario.grid
    colours = drawing.agent_colours(door_run.agents)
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
        want = tuple(round(v * 255) for v in to_rgb(colours[name]))
        # the path is drawn a little transparent over white
        assert sum(abs(g - w) for g, w in zip(got, want, strict=True)) < 90, (name, got, want)
        assert offsets[name] != (0, 0)


def test_uncertain_regions_end_as_sensed_wall_and_sensed_free_in_scouting(tmp_path):
    scouting = load_run(SCOUTING)
    picture = draw_plot(scouting)
    image = saved(picture, tmp_path / "scouting.png")
    assert_colour(image, picture.pixel(34), drawing.SENSED_WALL, "34 is not traversable")
    assert_colour(image, picture.pixel(60), drawing.SENSED_FREE, "60 is traversable")


def test_a_hidden_obstacle_is_free_in_its_middle_until_it_is_discovered(door_run, tmp_path):
    early = dataclasses.replace(door_run.trace, ticks=door_run.trace.ticks[:10],
                                end={"type": "end", "outcome": "step limit", "ticks": 9})
    write_trace(tmp_path / "early.jsonl", early)
    run_early = load_run(tmp_path / "early.jsonl")
    assert run_early.world_after(9).obstacles[DOOR_CELL].status is Status.HIDDEN
    picture = draw_plot(run_early)
    image = saved(picture, tmp_path / "early.png")
    assert_colour(image, picture.pixel(DOOR_CELL), drawing.FREE, "undiscovered door")


def test_the_event_list_numbers_the_coordination_of_the_door(door_run):
    picture = draw_plot(door_run)
    texts = [t.get_text() for t in picture.figure.texts]
    listed = [t for t in texts if t.startswith("t1")]
    assert listed == [
        "t12 quad discovers door at 47 (from 46)",
        "t12–17 quad waits at 46: needs push on door at 47",
        "t12 digit assigned: push door at 47 from 47",
        "t18 digit resolves door at 47: opened",
    ]


# --- panels --------------------------------------------------------------------------------


def test_door_panels_split_at_the_discovery_and_the_last_return_to_depth_zero(door_run):
    spans = panel_spans(door_run)
    assert [(s.first, s.last) for s in spans] == [(0, 12), (12, 18), (18, 43)]
    assert [(s.notes_from, s.notes_to) for s in spans] == [(0, 11), (12, 18), (19, 43)]


def test_chain_panels_cover_both_nested_episodes_in_the_middle():
    spans = panel_spans(load_run(CHAIN))
    # digit finds the uncertain region at 5; the stack is back to depth 0 only at 18
    assert [(s.first, s.last) for s in spans] == [(0, 5), (5, 18), (18, 47)]


def test_panels_are_three_grids_side_by_side_showing_the_door_hidden_closed_then_open(
        door_panels, door_png):
    picture, image = door_panels
    assert len(picture.grids) == 3 and len(picture.figure.axes) == 3
    assert image.size[0] > 1.5 * door_png[1].size[0]
    xs = [ax.get_position().x0 for ax in picture.grids]
    assert xs == sorted(xs)
    assert_colour(image, picture.pixel(DOOR_CELL, 0), drawing.FREE, "panel 1: still hidden")
    assert_colour(image, picture.pixel(DOOR_CELL, 1), drawing.DOOR_CLOSED, "panel 2: closed")
    assert_colour(image, picture.pixel(DOOR_CELL, 2), drawing.DOOR_OPEN, "panel 3: open")
    assert [ax.get_title(loc="left").split(" (")[0] for ax in picture.grids] == [
        "1 · before the violation", "2 · while resolving", "3 · after resolution"]


def test_a_run_cut_before_the_resolution_has_a_last_panel_saying_so(door_run, tmp_path):
    cut = dataclasses.replace(door_run.trace, ticks=door_run.trace.ticks[:15],
                              end={"type": "end", "outcome": "step limit", "ticks": 14})
    write_trace(tmp_path / "cut.jsonl", cut)
    spans = panel_spans(load_run(tmp_path / "cut.jsonl"))
    assert [(s.first, s.last) for s in spans] == [(0, 12), (12, 14), (14, 14)]
    assert spans[2].title == "3 · never resolved: step limit"


def without_coordination(trace: Trace) -> Trace:
    ticks = tuple(dataclasses.replace(t, events=tuple(e for e in t.events
                                                      if e["event"] == "goal_reached"))
                  for t in trace.ticks)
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


@pytest.mark.parametrize("suffix, magic", [(".png", b"\x89PNG"), (".svg", b"<?xml"),
                                           (".pdf", b"%PDF")])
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
    text = DOOR.read_text().replace('"cell": 46,', '"cell": 460,', 1)
    path = tmp_path / "far.jsonl"
    path.write_text(text)
    return path


@pytest.mark.parametrize("make, output, message", [
    (lambda d: d / "missing.jsonl", "out.png", r".*missing\.jsonl: cannot read file: .*"),
    (lambda d: Path(__file__), "out.png", r".*test_plot\.py:1:\d+: not JSON: .*"),
    (not_a_world_header, "out.png", r".*old\.jsonl:1: the header has no usable world record.*"),
    (outside_the_grid, "out.png", r".*far\.jsonl: tick \d+: quad is at cell 460, outside .*"),
    (lambda d: DOOR, "out.jpg", r".*out\.jpg: cannot tell the picture format from '\.jpg'; "
     r"formats are: \.png, \.svg, \.pdf"),
    (lambda d: DOOR, "out", r".*out: cannot tell the picture format from no extension; .*"),
])
def test_bad_input_is_one_error_line_exit_2_and_no_file(tmp_path, make, output, message):
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    result = run("plot", make(tmp_path), "-o", out_dir / output)
    assert result.exit_code == 2, result.output
    assert result.stdout == ""
    assert len(result.stderr.splitlines()) == 1 and "Traceback" not in result.stderr
    assert re.fullmatch("error: " + message, result.stderr.strip()), result.stderr
    assert list(out_dir.iterdir()) == []


def test_a_failed_save_leaves_neither_the_target_nor_a_temporary_file(door_run, tmp_path,
                                                                      monkeypatch):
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
