"""What agents modelling a teammate through belief saw and believed, in every picture (issue 11,
point 3): plot's panels and animate's frames tint the visible region (`visible_cells` from the
agent's cell) in its colour and hatch the believed region in the teammate's; the replay page
carries both per tick and shows or hides each agent's. The expected cells come from the trace's
own records and header here, and the visibility rule, not from the view's code."""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest
from PIL import Image

from support.browser import chromium
from support.pictures import near
from support.scenario_cases import scenario_run
from teamsynth.runtime.replay import replay
from teamsynth.runtime.trace import Trace, read_trace
from teamsynth.scenario.visibility import visible_cells
from teamsynth.view import palette
from teamsynth.view.animate import Frames
from teamsynth.view.drawing import load_run
from teamsynth.view.html import embedded_data, replay_html
from teamsynth.view.plot import draw_plot, panel_spans, save_picture

DOOR_BELIEF, THREE_BELIEF, DOOR = (
    scenario_run(n).golden_path for n in ("door-belief", "three_belief", "door")
)
RADIUS = 4.0


# --- what the trace says, read here -------------------------------------------------------------


def believed_cells(trace: Trace, agent: str, teammate: str, tick: int) -> set[int] | None:
    """The cells of the region `agent` believes `teammate` in at `tick`, from the tick's record
    and the header's regions (none listed: every free cell); None while it sees it."""
    value = trace.ticks[tick].agents[agent].observed[teammate]
    if isinstance(value, int):
        return None
    world = trace.header["world"]
    model = next(a for a in world["agents"] if a["name"] == agent)["teammates"][teammate]
    if model["regions"]:
        return set(model["regions"][value])
    rows = world["grid"]["map"]
    return {
        r * len(rows[0]) + c for r, row in enumerate(rows) for c, ch in enumerate(row) if ch == "."
    }


def seen_ticks(trace: Trace, agent: str, teammate: str, seen: bool) -> list[int]:
    return [
        t.tick for t in trace.ticks if isinstance(t.agents[agent].observed[teammate], int) == seen
    ]


def without_observed(trace: Trace) -> Trace:
    """The same run as a trace without belief records would have it."""
    ticks = tuple(
        dataclasses.replace(
            t, agents={n: dataclasses.replace(s, observed=None) for n, s in t.agents.items()}
        )
        for t in trace.ticks
    )
    return dataclasses.replace(trace, ticks=ticks)


def cut(trace: Trace, last: int) -> Trace:
    ticks = tuple(t for t in trace.ticks if t.tick <= last)
    return dataclasses.replace(trace, ticks=ticks, end={"type": "end", "outcome": "step limit"})


def rgb255(rgba) -> tuple[int, int, int]:
    r, g, b = (round(v * 255) for v in rgba[:3])
    return r, g, b


def artist_cells(ax, gid: str, cols: int) -> set[int] | None:
    """The cells of the squares in the collection named `gid`, None when there is none."""
    found = [a for a in ax.get_children() if a.get_gid() == gid]
    if not found:
        return None
    (collection,) = found
    cells = set()
    for path in collection.get_paths():
        x, y = path.vertices.min(axis=0)
        cells.add(round(y) * cols + round(x))
    return cells


def tinted(colour: str) -> str:
    """`colour` at the palette's sight opacity over a free cell, as the pictures blend it."""
    r, g, b = (int(colour[i : i + 2], 16) for i in (1, 3, 5))
    fr, fg, fb = (int(palette.FREE[i : i + 2], 16) for i in (1, 3, 5))
    a = palette.SIGHT_ALPHA
    return "#" + "".join(
        f"{round(a * c + (1 - a) * f):02x}" for c, f in ((r, fr), (g, fg), (b, fb))
    )


def quiet_cells(run, last: int) -> list[int]:
    """Free cells no agent stood on up to `last`, no objective marks and no obstacle is at,
    so their centre shows only the cell's fill and what is drawn over it."""
    visited = {s.cell for t in run.trace.ticks[: last + 1] for s in t.agents.values()}
    marked = {c for a in run.scenario.agents for c in a.objective.cells}
    marked |= {c for _, e in run.trace.events() if (c := getattr(e, "cell", None)) is not None}
    marked |= set(run.world_after(-1).obstacles)
    return [c for c in run.scenario.grid.free_cells if c not in visited | marked]


# --- plot ------------------------------------------------------------------------------------


def test_each_panel_tints_what_digit_sees_at_its_last_tick_and_hatches_where_it_believes_the_quad():
    run = load_run(DOOR_BELIEF)
    picture = draw_plot(run, panels=True)
    grid = run.scenario.grid
    believed_somewhere = seen_somewhere = False
    for ax, span in zip(picture.grids, panel_spans(run), strict=True):
        here = run.snapshot("digit", span.last).cell
        assert artist_cells(ax, "visible:digit", grid.cols) == visible_cells(grid, here, RADIUS)
        expected = believed_cells(run.trace, "digit", "quad", span.last)
        assert artist_cells(ax, "believed:digit:quad", grid.cols) == expected
        believed_somewhere |= expected is not None
        seen_somewhere |= expected is None
    assert believed_somewhere and seen_somewhere  # the golden run shows both


def test_the_believed_region_is_hatched_and_outlined_in_the_teammates_colour():
    run = load_run(THREE_BELIEF)
    last = seen_ticks(run.trace, "pusher", "walker", seen=False)[-1]
    picture = draw_plot(replay(cut(run.trace, last)))
    (ax,) = picture.grids
    colours = palette.agent_colours(run.agents)
    cols = run.scenario.grid.cols
    region = believed_cells(run.trace, "pusher", "walker", last)
    assert region is not None and len(region) < len(run.scenario.grid.free_cells)
    assert artist_cells(ax, "believed:pusher:walker", cols) == region
    (hatch,) = [a for a in ax.get_children() if a.get_gid() == "believed:pusher:walker"]
    (edge,) = [a for a in ax.get_children() if a.get_gid() == "believed-edge:pusher:walker"]
    assert hatch.get_hatch() and near(rgb255(hatch.get_edgecolor()[0]), colours["walker"])
    assert near(rgb255(edge.get_color()[0]), colours["walker"])
    labels = [t.get_text() for t in picture.figure.legends[0].get_texts()]
    assert "pusher sees (radius 4)" in labels
    assert "pusher believes walker here (not seen)" in labels


def test_the_tinted_cells_of_the_saved_png_are_the_visible_ones(tmp_path):
    run = load_run(DOOR_BELIEF)
    last = seen_ticks(run.trace, "digit", "quad", seen=True)[-1]
    picture = draw_plot(replay(cut(run.trace, last)))
    save_picture(picture, tmp_path / "run.png")
    image = Image.open(tmp_path / "run.png").convert("RGB")
    visible = visible_cells(run.scenario.grid, run.snapshot("digit", last).cell, RADIUS)
    digit = palette.agent_colours(run.agents)["digit"]
    checked = quiet_cells(run, last)
    assert {c in visible for c in checked} == {True, False}  # both kinds are looked at
    for cell in checked:
        got = image.getpixel(picture.pixel(cell))
        expected = tinted(digit) if cell in visible else palette.FREE
        assert near(got, expected, tolerance=3), f"cell {cell}: {got}, expected {expected}"


def test_a_trace_without_observed_records_draws_as_before(tmp_path, door_trace):
    run = load_run(DOOR_BELIEF)
    plain = draw_plot(replay(without_observed(run.trace)), panels=True)
    for ax in plain.grids:
        assert not [
            a for a in ax.get_children() if str(a.get_gid()).startswith(("visible", "believed"))
        ]
    labels = [t.get_text() for t in plain.figure.legends[0].get_texts()]
    assert not [s for s in labels if "sees" in s or "believes" in s]
    # and the door's panels are the README's picture, byte for byte
    save_picture(draw_plot(load_run(DOOR), panels=True), tmp_path / "door.png")
    assert (tmp_path / "door.png").read_bytes() == (
        DOOR.parents[2] / "docs" / "door.png"
    ).read_bytes()


# --- animate ---------------------------------------------------------------------------------


def test_every_frame_tints_what_digit_sees_at_its_tick_and_hatches_only_while_it_believes():
    run = load_run(DOOR_BELIEF)
    frames = Frames(run)
    grid = run.scenario.grid
    colours = palette.agent_colours(run.agents)
    seen = set(seen_ticks(run.trace, "digit", "quad", seen=True))
    for tick, image in zip(run.trace.ticks, frames, strict=True):
        visible = visible_cells(grid, tick.agents["digit"].cell, RADIUS)
        for cell in quiet_cells(run, tick.tick):
            x, y = frames.pixel(cell)
            if tick.tick in seen:
                expected = tinted(colours["digit"]) if cell in visible else palette.FREE
                got = image.getpixel((x, y))
                assert near(got, expected, tolerance=3), f"tick {tick.tick}, cell {cell}: {got}"
            # the quadcopter's hatch lines cross a believed cell, never one while it is seen
            box = np.asarray(image.crop((x - 12, y - 12, x + 12, y + 12)), dtype=int)
            r, g, b = box[..., 0], box[..., 1], box[..., 2]
            hatched = bool(((b > r + 60) & (b > g + 20)).any())
            assert hatched == (tick.tick not in seen), f"tick {tick.tick}, cell {cell}"


# --- the replay page -------------------------------------------------------------------------


def page_of(path) -> tuple[Trace, str]:
    trace = read_trace(path)
    return trace, replay_html(trace, str(path))


def path_cells(d: str, cols: int, cell: int = 40) -> set[int]:
    """The cells of a sight path's squares ("M x y h…")."""
    return {int(y) // cell * cols + int(x) // cell for x, y in re.findall(r"M(\d+) (\d+)h", d)}


def test_the_page_carries_each_agents_sight_and_belief_at_every_tick():
    trace, page = page_of(THREE_BELIEF)
    data = embedded_data(page)
    run = load_run(THREE_BELIEF)
    grid = run.scenario.grid
    tracks = {t["agent"]: t for t in data["sight"]}
    assert list(tracks) == ["pusher", "walker"]
    for agent, teammate in (("pusher", "walker"), ("walker", "pusher")):
        track = tracks[agent]
        for t in trace.ticks:
            here = t.agents[agent].cell
            assert track["visible"][t.tick] == sorted(visible_cells(grid, here, RADIUS))
            region = believed_cells(trace, agent, teammate, t.tick)
            held = track["believed"][t.tick][teammate]
            assert (None if held is None else set(track["regions"][teammate][held])) == region


def test_the_page_opens_at_tick_0_with_its_sight_drawn_and_a_toggle_per_agent():
    trace, page = page_of(THREE_BELIEF)
    cols = trace.header["world"]["grid"]["cols"]
    grid = load_run(THREE_BELIEF).scenario.grid
    colours = palette.agent_colours(load_run(THREE_BELIEF).agents)
    for agent, teammate in (("pusher", "walker"), ("walker", "pusher")):
        d = re.search(rf'id="visible-{agent}"[^>]* d="([^"]*)"', page).group(1)
        here = trace.ticks[0].agents[agent].cell
        assert path_cells(d, cols) == visible_cells(grid, here, RADIUS)
        assert f'class="show-sight" data-agent="{agent}"' in page
        pattern = re.search(rf'<pattern id="hatch-{agent}-{teammate}".*?</pattern>', page).group(0)
        assert f'stroke="{colours[teammate]}"' in pattern


def test_a_page_without_belief_has_no_sight():
    _, page = page_of(DOOR)
    assert "sight" not in embedded_data(page)
    markup = page.split("<script")[0]  # the page's script knows sight; the grid and legend not
    assert 'id="sight"' not in markup and "show-sight" not in markup


@pytest.fixture(scope="module")
def browser():
    with chromium() as driver:
        yield driver


READ_SIGHT = """
const out = {};
for (const g of document.querySelectorAll('#sight .sight')) {
  const paths = {};
  for (const p of g.querySelectorAll('path')) { paths[p.id] = p.getAttribute('d'); }
  out[g.dataset.sight] = {shown: getComputedStyle(g).display !== 'none', paths};
}
return out;
"""


def test_stepping_the_page_redraws_the_sight_and_a_legend_box_hides_one_agents(browser, tmp_path):
    trace, page = page_of(THREE_BELIEF)
    (tmp_path / "run.html").write_text(page)
    browser.get((tmp_path / "run.html").as_uri())
    cols = trace.header["world"]["grid"]["cols"]
    grid = load_run(THREE_BELIEF).scenario.grid
    believing = seen_ticks(trace, "pusher", "walker", seen=False)
    forward = browser.find_element("id", "step-forward")
    for _ in range(believing[0]):
        forward.click()
    for t in (believing[0], believing[0] + 1):
        seen = browser.execute_script(READ_SIGHT)["pusher"]
        here = trace.ticks[t].agents["pusher"].cell
        assert path_cells(seen["paths"]["visible-pusher"], cols) == visible_cells(
            grid, here, RADIUS
        )
        region = believed_cells(trace, "pusher", "walker", t) or set()
        assert path_cells(seen["paths"]["believed-pusher-walker"], cols) == region
        forward.click()
    browser.find_element("css selector", '.show-sight[data-agent="pusher"]').click()
    shown = {name: s["shown"] for name, s in browser.execute_script(READ_SIGHT).items()}
    assert shown == {"pusher": False, "walker": True}
