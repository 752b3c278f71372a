"""Pictures of bigger maps and teams stay legible: the animation's size follows the map, cell
numbers are drawn where they can be read and rulers where they cannot, and no legend entry,
caption or event line runs off the figure, for teams of 3, 4 and 6 on the scale bench's maps."""

from __future__ import annotations

from pathlib import Path

import pytest

from support.bench_modules import bench_module
from support.cli_run import run
from teamsynth.runtime.replay import Replay
from teamsynth.view import scale
from teamsynth.view.animate import (
    CELL_PX,
    MARGIN_PX,
    MIN_WIDTH_PX,
    MOST_GRID_PX,
    RULER_STRIP_PX,
    Frames,
    caption,
)
from teamsynth.view.animate import DPI as ANIMATE_DPI
from teamsynth.view.drawing import load_run, view_limits
from teamsynth.view.plot import draw_plot

scalegen = bench_module("scalegen")


def scale_run(folder: Path, side: int, agents: int, open_: bool = False) -> Replay:
    """A run of the scale bench's scenario of this shape, as the pictures read it."""
    scenario, trace = folder / f"s{side}_{agents}.yaml", folder / f"s{side}_{agents}.jsonl"
    scenario.write_text(scalegen.scenario(side, agents=agents, seed=0, open_=open_))
    done = run("simulate", scenario, "--trace", trace, "-q")
    assert done.exit_code == 0, done.output
    return load_run(trace)


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, Replay]:
    folder = tmp_path_factory.mktemp("scale")
    made = {f"25x25, {n} agents": scale_run(folder, 25, n) for n in (3, 4, 6)}
    made["64x64 open"] = scale_run(folder, 64, 2, open_=True)
    return made


TEAMS = ("25x25, 3 agents", "25x25, 4 agents", "25x25, 6 agents")


def extent(run: Replay) -> tuple[float, float]:
    (x0, x1), (y0, y1) = view_limits(run.scenario.grid)
    return x1 - x0, y1 - y0


def side_px(frames: Frames, a: int, b: int) -> float:
    """The distance in a frame's pixels between the centres of the cells `a` and `b`."""
    (xa, ya), (xb, yb) = frames.pixel(a), frames.pixel(b)
    return max(abs(xb - xa), abs(yb - ya))


# --- the animation's size ------------------------------------------------------------------


def test_a_cell_keeps_its_side_in_frames_of_small_and_25x25_maps(door_run, runs):
    for run_ in (door_run, runs["25x25, 4 agents"]):
        frames = Frames(run_)
        cols, rows = extent(run_)
        assert CELL_PX * cols <= MOST_GRID_PX[0] and CELL_PX * rows <= MOST_GRID_PX[1]
        free = run_.scenario.grid.free_cells
        a = next(c for c in free if c + 1 in free)
        assert abs(side_px(frames, a, a + 1) - CELL_PX) <= 1
        want = max(cols * CELL_PX + 2 * MARGIN_PX, MIN_WIDTH_PX)
        assert abs(frames.figure.bbox.width - want) <= 1, run_.scenario.name


def test_a_frame_grows_with_the_map_up_to_its_cap(door_run, runs):
    widths = [Frames(r).figure.bbox.width for r in (door_run, runs["25x25, 4 agents"])]
    assert widths[0] < widths[1]
    big = runs["64x64 open"]
    frames = Frames(big)
    cols, rows = extent(big)
    side = min(MOST_GRID_PX[0] / cols, MOST_GRID_PX[1] / rows)
    assert side < CELL_PX
    free = big.scenario.grid.free_cells
    a = next(c for c in free if c + 1 in free)
    assert abs(side_px(frames, a, a + 1) - side) <= 1
    assert frames.figure.bbox.width <= MOST_GRID_PX[0] + 2 * (MARGIN_PX + RULER_STRIP_PX) + 1


# --- cell numbers and rulers ---------------------------------------------------------------


def numbers(ax) -> dict[str, float]:
    """The cell numbers an axes shows, with their font size in points."""
    return {t.get_text(): t.get_fontsize() for t in ax.texts if t.get_text().isdigit()}


def test_every_free_cell_of_a_25x25_map_has_a_readable_number_in_the_animation_and_the_plot(
    runs,
):
    run_ = runs["25x25, 4 agents"]
    free = {str(c) for c in run_.scenario.grid.free_cells}
    frames = Frames(run_)
    for ax, dpi in ((frames.ax, ANIMATE_DPI), (draw_plot(run_).grids[0], None)):
        shown = numbers(ax)
        assert set(shown) >= free
        px = min(shown[c] for c in free) * (dpi or ax.figure.dpi) / 72
        assert px >= scale.MIN_NUMBER_PX, px
        assert ax.get_xticks().size == 0 and ax.get_yticks().size == 0


def test_a_64x64_map_has_rulers_instead_of_unreadable_numbers(runs):
    big = runs["64x64 open"]
    grid = big.scenario.grid
    for ax in (Frames(big).ax, draw_plot(big).grids[0]):
        assert not set(numbers(ax)) & {str(c) for c in grid.free_cells}
        cols = [int(t.get_text()) for t in ax.get_xticklabels()]
        rows = [int(t.get_text()) for t in ax.get_yticklabels()]
        step = cols[1] - cols[0]
        assert step > 1 and all(c % step == 0 for c in cols) and all(r % step == 0 for r in rows)
        # labels at their column's and row's centre
        assert list(ax.get_xticks()) == [c + 0.5 for c in cols]
        assert list(ax.get_yticks()) == [r + 0.5 for r in rows]
        assert cols[-1] >= grid.cols - 1 - step and rows[-1] >= grid.rows - 1 - step


def test_the_number_rule_picks_rulers_below_the_readable_size():
    assert scale.numbers_readable(40, 624)
    assert not scale.numbers_readable(16, 4095)
    # long numbers get a narrower font, so they keep inside their cell
    assert scale.number_px(40, 99999) < scale.number_px(40, 99)
    assert scale.ruler_step(40) == 1 and scale.ruler_step(16) == 2 and scale.ruler_step(3) == 10


# --- nothing off the figure ----------------------------------------------------------------


def inside(figure, artist, renderer) -> bool:
    box, page = artist.get_window_extent(renderer), figure.bbox
    within = page.x0 - 0.5 <= box.x0 and box.x1 <= page.x1 + 0.5
    return within and page.y0 - 0.5 <= box.y0 and box.y1 <= page.y1 + 0.5


def assert_inside(figure, artists, what: str) -> None:
    renderer = figure.canvas.get_renderer()
    for artist in artists:
        label = artist.get_text() if hasattr(artist, "get_text") else type(artist).__name__
        assert inside(figure, artist, renderer), f"{what}: {label!r} runs off the figure"


def legend_parts(figure) -> list:
    (legend,) = figure.legends
    return [*legend.get_texts(), *legend.legend_handles]


@pytest.mark.parametrize("team", TEAMS)
def test_every_legend_entry_and_event_line_of_the_plot_lies_inside_the_figure(runs, team):
    for panels in (False, True):
        figure = draw_plot(runs[team], panels=panels).figure
        figure.canvas.draw()
        assert len(figure.legends[0].get_texts()) >= 10 + int(team.split(", ")[1][0])
        assert_inside(figure, legend_parts(figure), f"{team}, panels={panels}, legend")
        assert_inside(figure, figure.texts, f"{team}, panels={panels}, text")


@pytest.mark.parametrize("team", TEAMS)
def test_every_legend_entry_and_caption_line_of_the_animation_lies_inside_the_frame(runs, team):
    run_ = runs[team]
    frames = Frames(run_)
    frames.canvas.draw()
    assert_inside(frames.figure, legend_parts(frames.figure), f"{team}, legend")
    busiest = sorted(run_.trace.ticks, key=lambda t: -len(t.events))[:5]
    for tick in busiest:
        lines = frames.fitted(caption(run_, tick))
        for text, (words, _) in zip(frames.texts, lines, strict=True):
            text.set_text(words)
        assert_inside(frames.figure, frames.texts, f"{team}, tick {tick.tick}")
        # one line per agent, every agent named
        agents = [words.split(":")[0] for words, _ in lines[-len(run_.agents) :]]
        assert agents == list(run_.agents)
