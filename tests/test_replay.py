"""The HTML replay (`teamsynth replay`, `simulate --html`): the page's markup and data, the
command's errors, and the page itself in a real headless Chromium, checked against the trace."""

from __future__ import annotations

import dataclasses
import io
import json
import re
import struct
import time
import tomllib
from html.parser import HTMLParser
from pathlib import Path

import pytest
from PIL import Image

from support.browser import chromium
from support.cli_run import run
from support.scenario_cases import scenario_run
from support.trace_checks import episode
from teamsynth.runtime.trace import Trace, parse_trace, read_trace, scenario_from_header
from teamsynth.view import palette, scale
from teamsynth.view.html import CELL, PAGE_MOST_PX, embedded_data, replay_html

ROOT = Path(__file__).parents[1]
GOLDEN = ROOT / "tests" / "golden"
DOOR, SCOUTING = (scenario_run(n).golden_path for n in ("door", "scouting"))


def first_tick(trace: Trace, kind: str, cell: int | None = None) -> int:
    return next(t for t, e in trace.events(kind) if cell in (None, e.get("cell")))


def sensed_regions(trace: Trace) -> dict[int, str]:
    """Each sensed region's cell and what the page should end up showing it as."""
    looks = {"not traversable": "wall", "traversable": "free"}
    return {e["cell"]: looks[e["outcome"]] for _, e in trace.events("resolved")}


class Elements(HTMLParser):
    """Every start tag of a page, as (tag, attributes), in document order."""

    def __init__(self, page: str):
        super().__init__()
        self.tags: list[tuple[str, dict[str, str | None]]] = []
        self.feed(page)

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))

    def having(self, **attrs: str) -> list[dict[str, str | None]]:
        want = {k.rstrip("_").replace("_", "-"): v for k, v in attrs.items()}
        return [a for _, a in self.tags if all(a.get(k) == v for k, v in want.items())]

    def with_attribute(self, name: str) -> list[dict[str, str | None]]:
        return [a for _, a in self.tags if name in a]


@pytest.fixture(scope="module")
def door_page(door_trace) -> str:
    return replay_html(door_trace, str(DOOR))


# --- the page as text ---------------------------------------------------------------------------


@pytest.mark.parametrize("path", sorted(GOLDEN.glob("*.jsonl")), ids=lambda p: p.stem)
def test_the_page_carries_the_trace_it_was_made_from(path):
    trace = read_trace(path)
    data = embedded_data(replay_html(trace, str(path)))
    assert data["trace"] == trace.lines()
    assert parse_trace("".join(json.dumps(line) + "\n" for line in data["trace"])) == trace


def test_the_page_needs_no_network_no_server_and_no_external_file(door_page):
    assert not re.search(r"https?://|//[a-z0-9.-]+\.[a-z]{2,}/", door_page, re.I)
    elements = Elements(door_page)
    assert not elements.with_attribute("src"), "a script, image or frame loaded from elsewhere"
    assert not elements.with_attribute("href"), "a stylesheet, icon or link to elsewhere"
    assert [t for t, _ in elements.tags if t == "link"] == []
    assert "@import" not in door_page and "url(" not in door_page
    assert "fetch(" not in door_page and "XMLHttpRequest" not in door_page


def test_the_page_has_the_controls_and_one_marker_row_and_trail_per_agent(door_trace, door_page):
    e = Elements(door_page)
    for id_ in (
        "grid",
        "tick-slider",
        "play",
        "step-back",
        "step-forward",
        "tick-label",
        "events",
        "agents",
        "caption",
        "speed",
        "trace-data",
    ):
        assert len(e.having(id=id_)) == 1, f"#{id_}"
    slider = e.having(id="tick-slider")[0]
    last = str(door_trace.ticks[-1].tick)
    assert (slider["type"], slider["min"], slider["max"]) == ("range", "0", last)
    for name, snap in door_trace.ticks[0].agents.items():
        markers = e.having(class_="agent", data_agent=name)
        assert len(markers) == 1 and markers[0]["data-cell"] == str(snap.cell)
        assert len(e.having(data_trail=name)) == 1
        assert [a for t, a in e.tags if t == "tr" and a.get("data-agent") == name]
    grid = door_trace.header["world"]["grid"]
    assert len(e.having(class_="cell wall")) == "".join(grid["map"]).count("#")
    assert len(e.with_attribute("data-cell")) >= grid["rows"] * grid["cols"]


def test_the_event_list_has_every_event_at_its_tick_in_order(door_trace, door_page):
    items = [
        (a["data-tick"], a["data-kind"])
        for t, a in Elements(door_page).tags
        if t == "li" and "data-kind" in a
    ]
    assert items == [(str(t), e["event"]) for t, e in door_trace.events()]


def test_the_door_is_hidden_until_discovered_closed_until_resolved_then_open(door_trace, door_page):
    door = episode(door_trace)
    found, opened = door.found, door.resolved
    (track,) = embedded_data(door_page)["obstacles"]
    assert track["cell"] == door.cell and len(track["looks"]) == len(door_trace.ticks)
    assert track["looks"] == (
        ["hidden"] * found
        + ["closed"] * (opened - found)
        + ["open"] * (len(door_trace.ticks) - opened)
    )
    (element,) = Elements(door_page).having(data_obstacle=str(door.cell))
    assert element["data-state"] == "hidden" and element["data-type"] == "door"


def test_uncertain_regions_go_from_hidden_to_unknown_to_a_wall_or_free_as_sensed():
    trace = read_trace(SCOUTING)
    tracks = {o["cell"]: o["looks"] for o in embedded_data(replay_html(trace))["obstacles"]}
    regions = sensed_regions(trace)
    assert set(regions.values()) == {"wall", "free"} and set(tracks) == set(regions)
    for cell, truth in regions.items():
        found, sensed = first_tick(trace, "discovered", cell), first_tick(trace, "resolved", cell)
        assert tracks[cell][found - 1 : found + 1] == ["hidden", "unknown"]
        assert tracks[cell][sensed - 1 :] == ["unknown"] + [truth] * (len(trace.ticks) - sensed)


def shown_numbers(page: str) -> dict[int, tuple[float, float]]:
    """The cell numbers the page's grid shows, each with its place in SVG units."""
    group = re.search(r'<g id="numbers"[^>]*>(.*?)</g>', page, re.S)
    assert group is not None, "no numbers group"
    found = re.findall(r'<text x="([\d.]+)" y="([\d.]+)">(\d+)</text>', group.group(1))
    return {int(n): (float(x), float(y)) for x, y, n in found}


@pytest.mark.parametrize("name", ["door", "scouting", "chain"])
def test_every_free_cell_shows_its_number_in_its_top_left_corner(name):
    trace = read_trace(GOLDEN / f"{name}.jsonl")
    scenario = scenario_from_header(trace.header)
    grid = scenario.grid
    numbers = shown_numbers(replay_html(trace))
    assert set(numbers) == set(grid.free_cells)
    for cell, (x, y) in numbers.items():
        row, col = grid.row_col(cell)
        assert col * CELL < x < (col + 0.25) * CELL and row * CELL < y < (row + 0.25) * CELL


def test_the_rulers_number_every_row_and_column_of_a_small_map(door_trace, door_page):
    grid = door_trace.header["world"]["grid"]
    rulers = re.search(r'<g id="rulers">(.*?)</g>', door_page, re.S).group(1)
    cols = [int(n) for n in re.findall(r'<text class="col"[^>]*>(\d+)</text>', rulers)]
    rows = [int(n) for n in re.findall(r'<text class="row"[^>]*>(\d+)</text>', rulers)]
    assert (cols, rows) == (list(range(grid["cols"])), list(range(grid["rows"])))


def test_a_map_too_big_for_readable_numbers_has_rulers_and_no_numbers(door_trace):
    """Door's run with walls added to the east of its map, until the page's cells are too
    small for readable numbers: the same run, on a grid ten columns wider than that."""
    world = door_trace.header["world"]
    cols = world["grid"]["cols"]
    smallest_readable = scale.MIN_NUMBER_PX / scale.NUMBER_SHARE  # a cell's side, px
    extra = int(PAGE_MOST_PX[0] / smallest_readable) + 10 - cols
    rows = ["".join(r) + "#" * extra for r in world["grid"]["map"]]
    moved = lambda c: c // cols * (cols + extra) + c % cols  # noqa: E731
    trace = parse_trace(widened_trace(door_trace, rows, moved))
    page = replay_html(trace)
    assert shown_numbers(page) == {}
    rulers = [int(n) for n in re.findall(r'<text class="col"[^>]*>(\d+)</text>', page)]
    step = rulers[1] - rulers[0]
    assert rulers == list(range(0, cols + extra, step))


def widened_trace(trace: Trace, rows: list[str], moved) -> str:
    """`trace`'s text with its map's rows replaced and every cell number moved."""
    lines = [json.loads(line) for line in trace_text(trace).splitlines()]
    cellular = {"cell", "from", "from_cell", "start", "cells", "resolution_states"}

    def move(value, key=None):
        if isinstance(value, dict):
            return {k: move(v, k) for k, v in value.items()}
        if isinstance(value, list):
            return [move(v, key) for v in value]
        if key in cellular and isinstance(value, int) and not isinstance(value, bool):
            return moved(value)
        return value

    out = [move(line) for line in lines]
    out[0]["world"]["grid"]["map"] = rows
    out[0]["world"]["grid"]["cols"] = len(rows[0])
    return "\n".join(json.dumps(line) for line in out) + "\n"


def trace_text(trace: Trace) -> str:
    return "\n".join(json.dumps(line) for line in trace.lines()) + "\n"


def test_the_page_takes_its_colours_from_the_pictures_palette(door_trace, door_page):
    root = re.search(r":root \{([^}]*)\}", door_page).group(1)
    declared = dict(re.findall(r"--([\w-]+): (#[0-9a-f]{6});", root))
    assert {k: declared[k] for k in palette.NAMED} == palette.NAMED
    colours = palette.agent_colours(list(door_trace.ticks[0].agents))
    for name, colour in colours.items():
        (marker,) = Elements(door_page).having(data_trail=name)
        assert marker["stroke"] == colour


def test_text_from_the_trace_cannot_break_out_of_the_page(door_trace):
    evil = "</script><script>alert(1)</script><!--"
    tick = door_trace.ticks[3]
    agents = {n: dataclasses.replace(a, goal=evil) for n, a in tick.agents.items()}
    ticks = (*door_trace.ticks[:3], dataclasses.replace(tick, agents=agents), *door_trace.ticks[4:])
    trace = dataclasses.replace(door_trace, ticks=ticks)
    page = replay_html(trace)
    assert page.count("</script>") == 2 and "<script>alert" not in page
    assert embedded_data(page)["trace"] == trace.lines()


def test_the_template_ships_with_the_package():
    pyproject = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "view/replay.html" in pyproject["tool"]["setuptools"]["package-data"]["teamsynth"]


# --- the command line ---------------------------------------------------------------------------


def test_replay_writes_the_page_and_says_where(tmp_path, door_trace):
    out = tmp_path / "door.html"
    result = run("replay", DOOR, "-o", out)
    assert result.exit_code == 0, result.output
    assert result.stdout == f"{out}: replay of door, ticks 0-{len(door_trace.ticks) - 1}\n"
    assert embedded_data(out.read_text())["trace"] == door_trace.lines()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["door.html"]


def test_replay_without_o_writes_beside_the_trace_and_q_prints_nothing(tmp_path):
    trace = tmp_path / "run.jsonl"
    trace.write_text(DOOR.read_text())
    result = run("replay", trace, "-q")
    assert (result.exit_code, result.stdout) == (0, "")
    assert (tmp_path / "run.html").exists()


BAD_INPUT = {
    "missing": (None, r"error: .*missing\.jsonl: cannot read file: No such file or directory"),
    "not JSON": ("hello\n", r"error: .*:1:1: not JSON: .*"),
    "no header": (
        '{"type": "tick", "tick": 0, "agents": {}}\n',
        r"error: .*:1: a trace starts with a header line",
    ),
    "no world record": (
        '{"type": "header", "scenario": "door"}\n',
        r"error: .*:1: the header has no usable world record .*",
    ),
    "no ticks": ("HEADER\n", r"error: .*: the trace has no tick lines to replay"),
}


@pytest.mark.parametrize("case", BAD_INPUT, ids=str)
def test_bad_input_is_one_error_line_exit_2_and_no_file(tmp_path, case):
    text, pattern = BAD_INPUT[case]
    trace = tmp_path / ("missing.jsonl" if text is None else "in.jsonl")
    if text is not None:
        trace.write_text(text.replace("HEADER", DOOR.read_text().splitlines()[0]))
    out = tmp_path / "out" / "run.html"
    result = run("replay", trace, "-o", out)
    assert result.exit_code == 2, result.output
    assert result.stdout == ""
    assert re.fullmatch(pattern, result.stderr.strip()), result.stderr
    assert len(result.stderr.splitlines()) == 1 and "Traceback" not in result.stderr
    assert not out.parent.exists() or list(out.parent.iterdir()) == []


def test_bad_input_leaves_an_existing_page_as_it_was(tmp_path):
    out = tmp_path / "run.html"
    out.write_text("the page from before")
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"type": "header"}\n')
    assert run("replay", bad, "-o", out).exit_code == 2
    assert out.read_text() == "the page from before"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.jsonl", "run.html"]


def test_replay_refuses_to_write_over_its_own_trace(tmp_path):
    trace = tmp_path / "run.html"
    trace.write_text(DOOR.read_text())
    result = run("replay", trace)
    assert result.exit_code == 2
    assert f"-o would overwrite the input {trace}" in result.stderr  # checked before reading
    assert trace.read_text() == DOOR.read_text()


def test_simulate_html_writes_the_replay_of_the_run_it_traced(tmp_path):
    trace, page = tmp_path / "door.jsonl", tmp_path / "door.html"
    result = run(
        "simulate",
        ROOT / "scenarios" / "door.yaml",
        "-q",
        "--steps",
        "14",
        "--trace",
        trace,
        "--html",
        page,
    )
    assert result.exit_code == 0, result.output
    assert embedded_data(page.read_text())["trace"] == read_trace(trace).lines()


def test_simulate_with_bad_input_writes_no_page(tmp_path):
    page = tmp_path / "run.html"
    result = run("simulate", tmp_path / "nope.yaml", "--html", page)
    assert result.exit_code == 2
    assert not page.exists()


# --- the page in a real browser -----------------------------------------------------------------

#: what the page shows at the current tick, read in one round trip: the tick label, the slider,
#: each marker's cell attribute and on-screen centre, the cell rectangle under it, the agents
#: table and every obstacle's state and fill colour
READ_PAGE = """
const box = el => { const r = el.getBoundingClientRect();
                    return {left: r.left, right: r.right, top: r.top, bottom: r.bottom}; };
const agents = {};
for (const g of document.querySelectorAll('#grid .agent')) {
  const c = box(g.querySelector('circle'));
  const cell = g.dataset.cell;
  agents[g.dataset.agent] = {cell: Number(cell), x: (c.left + c.right) / 2,
                             y: (c.top + c.bottom) / 2,
                             under: box(document.getElementById('cell-' + cell))};
}
const rows = {};
for (const tr of document.querySelectorAll('#agents tbody tr')) {
  const f = n => tr.querySelector(`[data-field="${n}"]`).textContent;
  rows[tr.dataset.agent] = {cell: f('cell'), goal: f('goal'), stack: f('stack'),
                            heading: f('heading')};
}
const obstacles = {};
for (const g of document.querySelectorAll('#grid .obstacle')) {
  obstacles[g.dataset.obstacle] = {state: g.dataset.state,
                                   fill: getComputedStyle(g.querySelector('.body')).fill};
}
return {label: document.getElementById('tick-label').textContent,
        slider: document.getElementById('tick-slider').value,
        caption: document.getElementById('caption').textContent,
        agents, rows, obstacles};
"""


@pytest.fixture(scope="module")
def browser():
    with chromium() as driver:
        yield driver


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    """The replay pages of the door and scouting golden traces, made by the command."""
    out = tmp_path_factory.mktemp("replay")
    made = {}
    for trace in (DOOR, SCOUTING):
        page = out / f"{trace.stem}.html"
        assert run("replay", trace, "-o", page).exit_code == 0
        made[trace.stem] = page
    return made


def open_page(browser, page: Path) -> None:
    browser.get(page.as_uri())
    assert browser.execute_script("return document.readyState") == "complete"


def shows_tick(browser, trace: Trace, t: int) -> dict:
    """Check everything the page shows at tick `t` against the trace; the page's reading."""
    seen = browser.execute_script(READ_PAGE)
    last = trace.ticks[-1].tick
    assert (seen["label"], seen["slider"]) == (f"tick {t} / {last}", str(t))
    cols = trace.header["world"]["grid"]["cols"]
    for name, snap in trace.ticks[t].agents.items():
        marker, row = seen["agents"][name], seen["rows"][name]
        assert marker["cell"] == snap.cell, f"tick {t}: {name}'s marker"
        under = marker["under"]
        assert under["left"] < marker["x"] < under["right"], f"tick {t}: {name} drawn off its cell"
        assert under["top"] < marker["y"] < under["bottom"], f"tick {t}: {name} drawn off its cell"
        assert row["cell"] == f"{snap.cell} [{snap.cell // cols}, {snap.cell % cols}]"
        assert (row["goal"], row["stack"]) == (snap.goal, str(snap.stack))
        assert row["heading"] == (snap.heading or "–")
    return seen


def test_stepping_forward_shows_every_tick_of_the_door_run_as_the_trace_has_it(
    browser, pages, door_trace, tmp_path
):
    open_page(browser, pages["door"])
    shows_tick(browser, door_trace, 0)
    step = browser.find_element("id", "step-forward")
    door = episode(door_trace)
    found, opened = door.found, door.resolved
    for t in range(1, len(door_trace.ticks)):
        step.click()
        seen = shows_tick(browser, door_trace, t)
        door_state = seen["obstacles"][str(door.cell)]["state"]
        assert door_state == ("hidden" if t < found else "closed" if t < opened else "open")
        if t == found:
            assert max(a.stack for a in door_trace.ticks[t].agents.values()) == 1
            assert f"discovered door at {door.cell}" in seen["caption"]
            closed = seen["obstacles"][str(door.cell)]["fill"]
            assert same_colour(painted(browser, door.cell), closed), "the screen shows no door"
            browser.save_screenshot(str(tmp_path / f"door-tick-{t}.png"))
    assert not step.is_enabled(), "step forward stays enabled on the last tick"
    assert png_size(tmp_path / f"door-tick-{found}.png")[0] >= 800


def test_the_slider_shows_the_door_closed_before_its_resolved_tick_and_open_at_it(
    browser, pages, door_trace
):
    from selenium.webdriver.common.keys import Keys

    open_page(browser, pages["door"])
    door = episode(door_trace)
    slider = browser.find_element("id", "tick-slider")
    slider.send_keys(Keys.HOME, *[Keys.ARROW_RIGHT] * (door.resolved - 1))
    before = shows_tick(browser, door_trace, door.resolved - 1)["obstacles"][str(door.cell)]
    closed = painted(browser, door.cell)
    slider.send_keys(Keys.ARROW_RIGHT)
    after = shows_tick(browser, door_trace, door.resolved)["obstacles"][str(door.cell)]
    opened = painted(browser, door.cell)
    assert (before["state"], after["state"]) == ("closed", "open")
    assert before["fill"] != after["fill"], "the open door is drawn like the closed one"
    # and the screen shows it: the door's pixels change from the one colour to the other
    assert same_colour(closed, before["fill"]) and same_colour(opened, after["fill"]), (
        closed,
        opened,
        before["fill"],
        after["fill"],
    )
    assert f"resolved the door at {door.cell}" in browser.find_element("id", "caption").text


def test_clicking_an_event_jumps_to_its_tick(browser, pages, door_trace):
    open_page(browser, pages["door"])
    for kind in ("resolved", "discovered", "objectives_popped"):
        t = first_tick(door_trace, kind)
        item = browser.find_element("css selector", f'#events li[data-kind="{kind}"]')
        assert item.get_attribute("data-tick") == str(t)
        item.click()
        shows_tick(browser, door_trace, t)
        assert "current" in item.get_attribute("class")


def test_play_runs_through_the_ticks_and_pause_stops_there(browser, pages, door_trace):
    from selenium.webdriver.support.ui import Select, WebDriverWait

    open_page(browser, pages["door"])
    Select(browser.find_element("id", "speed")).select_by_visible_text("5×")
    play = browser.find_element("id", "play")
    play.click()
    WebDriverWait(browser, 10).until(
        lambda d: int(d.execute_script("return document.body.dataset.tick")) >= 3
    )
    play.click()
    assert play.get_attribute("data-playing") == "false"
    stopped = int(browser.execute_script("return document.body.dataset.tick"))
    time.sleep(0.5)
    shows_tick(browser, door_trace, stopped)


def test_the_scouting_run_shows_uncertain_regions_as_sensed(browser, pages, tmp_path):
    trace = read_trace(SCOUTING)
    open_page(browser, pages["scouting"])
    last = len(trace.ticks) - 1
    from selenium.webdriver.common.keys import Keys

    browser.find_element("id", "tick-slider").send_keys(Keys.END)
    seen = shows_tick(browser, trace, last)
    truths = {str(cell): truth for cell, truth in sensed_regions(trace).items()}
    assert {c: o["state"] for c, o in seen["obstacles"].items()} == truths
    browser.save_screenshot(str(tmp_path / "scouting-end.png"))
    assert png_size(tmp_path / "scouting-end.png")[0] >= 800


def test_the_page_loads_nothing_and_logs_no_error(browser, pages):
    open_page(browser, pages["door"])
    browser.find_element("id", "step-forward").click()
    assert browser.execute_script("return performance.getEntriesByType('resource').length") == 0
    errors = [m for m in browser.get_log("browser") if m["level"] == "SEVERE"]
    assert errors == []


def test_a_tick_in_the_address_opens_the_page_at_that_tick(browser, pages, door_trace):
    door = episode(door_trace)
    browser.get(pages["door"].as_uri() + f"#tick={door.resolved}")
    seen = shows_tick(browser, door_trace, door.resolved)
    assert seen["obstacles"][str(door.cell)]["state"] == "open"


#: the fill each kind of cell has on the page: a wall, a free cell, every obstacle, every agent
FILLS = """
const fill = el => getComputedStyle(el).fill;
const out = {wall: fill(document.querySelector('#cells .cell.wall')),
             free: fill(document.querySelector('#cells .cell.free')), obstacles: {}, agents: {}};
for (const g of document.querySelectorAll('#grid .obstacle')) {
  out.obstacles[g.dataset.obstacle] = [g.dataset.state, fill(g.querySelector('.body'))];
}
for (const g of document.querySelectorAll('#grid .agent')) {
  out.agents[g.dataset.agent] = fill(g.querySelector('circle'));
}
return out;
"""


def test_the_page_paints_walls_free_cells_obstacles_and_agents_as_the_plot_does(
    browser, pages, tmp_path
):
    """At the end of scouting (one region sensed free, one a wall) each colour on the page is
    the palette's, and the same pixel colour as the plot's PNG shows in that cell."""
    from teamsynth.view.drawing import load_run  # matplotlib: only for the tests that draw
    from teamsynth.view.plot import draw_plot, save_picture

    run_ = load_run(SCOUTING)
    picture = draw_plot(run_)
    save_picture(picture, tmp_path / "scouting.png")
    with Image.open(tmp_path / "scouting.png") as image:
        png = image.convert("RGB")
    browser.get(pages["scouting"].as_uri() + f"#tick={run_.last}")
    seen = browser.execute_script(FILLS)
    assert same_colour(rgb(palette.WALL), seen["wall"])
    assert same_colour(rgb(palette.FREE), seen["free"])
    assert {s for s, _ in seen["obstacles"].values()} == {"free", "wall"}
    for cell, (state, fill) in seen["obstacles"].items():
        assert same_colour(rgb(palette.LOOK_FILL[state]), fill), (cell, state, fill)
        assert same_colour(png.getpixel(picture.pixel(int(cell))), fill), (cell, state)
    colours = palette.agent_colours(run_.agents)
    assert {n: f for n, f in seen["agents"].items()} and all(
        same_colour(rgb(colours[n]), f) for n, f in seen["agents"].items()
    )


def test_pointing_at_a_cell_says_its_number_row_and_column(browser, pages, door_trace):
    from selenium.webdriver.common.action_chains import ActionChains

    open_page(browser, pages["door"])
    cols = door_trace.header["world"]["grid"]["cols"]
    cell = door_trace.ticks[0].agents["quad"].cell + 1
    ActionChains(browser).move_to_element(browser.find_element("id", f"cell-{cell}")).perform()
    said = browser.find_element("id", "hover").text
    assert said == f"cell {cell} [{cell // cols}, {cell % cols}]"


#: an obstacle's body on screen: its box in CSS pixels and the screen's pixels per CSS pixel
OBSTACLE_BOX = """
const r = document.querySelector(`#grid .obstacle[data-obstacle="${arguments[0]}"] .body`)
                  .getBoundingClientRect();
return [r.left, r.top, window.devicePixelRatio];
"""


def painted(browser, cell: int) -> tuple[int, int, int]:
    """The colour a screenshot shows just inside the top left corner of the obstacle at `cell`
    (clear of the agents' markers, which sit near the cell's centre)."""
    left, top, ratio = browser.execute_script(OBSTACLE_BOX, cell)
    with Image.open(io.BytesIO(browser.get_screenshot_as_png())) as shot:
        return shot.convert("RGB").getpixel((int((left + 3) * ratio), int((top + 3) * ratio)))


def same_colour(pixel: tuple[int, int, int], css: str, tolerance: int = 2) -> bool:
    """Whether a screen pixel is the CSS colour `rgb(r, g, b)` a computed style gives."""
    want = tuple(int(v) for v in re.fullmatch(r"rgb\((\d+), (\d+), (\d+)\)", css).groups())
    return all(abs(p - w) <= tolerance for p, w in zip(pixel, want, strict=True))


def rgb(colour: str) -> tuple[int, int, int]:
    return tuple(int(colour[i : i + 2], 16) for i in (1, 3, 5))  # type: ignore[return-value]


def png_size(path: Path) -> tuple[int, int]:
    """(width, height) from a PNG's IHDR chunk; fails on anything that is not a PNG."""
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", head[16:24])
