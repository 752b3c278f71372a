"""`teamsynth animate`: one frame per tick, obstacles as the team knew them at each tick."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from click.testing import Result
from PIL import Image

from support.cli_run import run
from support.pictures import inner_wall
from support.pictures import near as close_to
from support.scenario_cases import scenario_run
from support.scripts import shell_script
from support.trace_checks import episode, events
from teamsynth.view import drawing, palette
from teamsynth.view.animate import CAPTION_LINES, Frames, caption
from teamsynth.view.drawing import load_run
from teamsynth.view.terminal import LOG_QUIET

DOOR, SCOUTING = (scenario_run(n).golden_path for n in ("door", "scouting"))


@pytest.fixture(scope="module")
def door_gif(tmp_path_factory):
    path = tmp_path_factory.mktemp("animate") / "door.gif"
    result = run("animate", DOOR, "-o", path)
    return result, path


def cells_at(tick) -> set[int]:
    return {snap.cell for snap in tick.agents.values()}


def gif_frame(path: Path, index: int) -> Image.Image:
    with Image.open(path) as gif:
        gif.seek(index)
        return gif.convert("RGB")


def test_the_door_gif_has_one_frame_per_tick(door_gif, door_trace):
    result, path = door_gif
    ticks = len(door_trace.ticks)
    assert result.exit_code == 0, result.output
    assert result.stdout == f"{path}: {ticks} frames at 4 per second\n"
    with Image.open(path) as gif:
        assert gif.format == "GIF"
        assert gif.n_frames == ticks == door_trace.ticks[-1].tick + 1
        assert gif.info["duration"] == 250


def test_the_door_changes_from_hidden_to_closed_to_open_as_the_team_learns(door_gif, door_run):
    """Up to the tick before its discovery nobody knows the door (free in its middle); from
    the discovery it is closed, until the tick it is opened; it stays open to the end."""
    _, path = door_gif
    door = episode(door_run.trace)
    frames = Frames(door_run)
    xy = frames.pixel(door.cell)
    # the door's own colour shows where no agent's marker covers it (Digit opens it from inside)
    vacant = [t.tick for t in door_run.trace.ticks if door.cell not in cells_at(t)]
    opened = next(t for t in vacant if t >= door.resolved)
    checks = (
        (door.found - 1, palette.FREE),
        (door.found, palette.DOOR_CLOSED),
        (door.resolved - 1, palette.DOOR_CLOSED),
        (opened, palette.DOOR_OPEN),
        (door_run.last, palette.DOOR_OPEN),
    )
    for tick, colour in checks:
        assert tick in vacant, f"tick {tick}: an agent stands in the door at {door.cell}"
        got = gif_frame(path, tick).getpixel(xy)
        assert close_to(got, colour), (tick, got, colour)
    wall = gif_frame(path, 0).getpixel(frames.pixel(inner_wall(door_run.scenario.grid)))
    assert close_to(wall, palette.WALL), wall


def test_frames_show_each_agent_at_its_cell_of_the_tick(door_run):
    door = door_run
    frames = Frames(door)
    images = list(frames)
    assert len(images) == len(frames) == len(door.trace.ticks)
    assert len({im.size for im in images}) == 1
    colours = palette.agent_colours(door.agents)
    found = episode(door.trace).found
    for index in (0, found, door.last):
        tick = door.trace.ticks[index]
        for name, snap in tick.agents.items():
            x, y = drawing.centre(door.scenario.grid, snap.cell)
            dx, dy = frames.offsets[name]
            px, py = frames.ax.transData.transform((x + dx, y + dy))
            px, py = int(px), int(frames.figure.bbox.height - py)
            # the marker (circle or heading triangle) with a white letter on it
            window = [
                images[index].getpixel((px + i, py + j)) for i in range(-5, 6) for j in range(-5, 6)
            ]
            share = sum(close_to(p, colours[name], 10) for p in window) / len(window)
            assert share > 0.3, (index, name, share)


def test_the_caption_is_the_ticks_events_else_the_last_one_in_grey(door_run):
    door = episode(door_run.trace)
    ticks = {t.tick: t for t in door_run.trace.ticks}
    found = door.discovered
    shown = [text for text, _ in caption(door_run, ticks[door.found])]
    assert shown[0] == f"{found['agent']}: discovered door at {door.cell} from {found['from']}"
    told = [e for e in ticks[door.found].events if type(e) not in LOG_QUIET]
    assert len(told) > CAPTION_LINES
    assert shown[CAPTION_LINES - 1].endswith(f"(+{len(told) - CAPTION_LINES} more)")
    assert shown[CAPTION_LINES].startswith(f"{found['agent']}: wait at {found['from']} [stack 1]")
    quiet = next(
        t
        for t in door_run.trace.ticks[door.found + 1 :]
        if not any(type(e) not in LOG_QUIET for e in t.events)
    )
    latest = max(
        t for t, e in door_run.trace.events() if t < quiet.tick and type(e) not in LOG_QUIET
    )
    text, colour = caption(door_run, quiet)[0]
    assert text.startswith(f"(tick {latest}) ") and colour != "black"
    assert all(text == "" for text, _ in caption(door_run, ticks[0])[:CAPTION_LINES])


def test_scouting_shows_the_uncertain_regions_sensed_wall_and_sensed_free_at_the_end(tmp_path):
    path = tmp_path / "scouting.gif"
    assert run("animate", SCOUTING, "-o", path, "--fps", "10", "-q").exit_code == 0
    scouting = load_run(SCOUTING)
    frames = Frames(scouting)
    last = len(frames) - 1
    sensed = {"not traversable": palette.SENSED_WALL, "traversable": palette.SENSED_FREE}
    regions = [episode(scouting.trace, e["cell"]) for _, e in events(scouting.trace, "discovered")]
    assert {r.resolution["outcome"] for r in regions} == set(sensed)
    for region in regions:
        xy = frames.pixel(region.cell)
        assert close_to(gif_frame(path, region.found - 1).getpixel(xy), palette.FREE)
        assert close_to(gif_frame(path, region.found).getpixel(xy), palette.UNKNOWN)
        assert close_to(gif_frame(path, region.resolved - 1).getpixel(xy), palette.UNKNOWN)
        colour = sensed[region.resolution["outcome"]]
        assert close_to(gif_frame(path, last).getpixel(xy), colour), region.cell


def test_reruns_give_the_same_gif(tmp_path, door_gif):
    again = tmp_path / "again.gif"
    assert run("animate", DOOR, "-o", again, "-q").exit_code == 0
    assert again.read_bytes() == door_gif[1].read_bytes()


# --- mp4 and ffmpeg ------------------------------------------------------------------------


def door_mp4_with(tmp_path: Path, ffmpeg: str) -> Result:
    """`animate` of the door into tmp_path/door.mp4, with a fake ffmpeg first on PATH: a
    shell script (in tmp_path/bin) running the commands `ffmpeg`."""
    bin_dir = shell_script(tmp_path / "bin" / "ffmpeg", ffmpeg).parent
    path = f"{bin_dir}{os.pathsep}{os.environ['PATH']}"
    return run("animate", DOOR, "-o", tmp_path / "door.mp4", env={"PATH": path})


def test_mp4_without_ffmpeg_on_path_is_an_error_and_no_file(tmp_path):
    empty = tmp_path / "bin"
    empty.mkdir()
    result = run("animate", DOOR, "-o", tmp_path / "door.mp4", env={"PATH": str(empty)})
    assert result.exit_code == 2
    assert re.fullmatch(
        r"error: .*door\.mp4: writing \.mp4 needs ffmpeg on PATH .*\n", result.stderr
    )
    assert not (tmp_path / "door.mp4").exists()


def test_mp4_is_made_by_ffmpeg_from_one_png_per_tick(tmp_path, door_trace):
    # the fake counts the frames it is given and writes that as the "video"
    result = door_mp4_with(tmp_path, 'for last; do :; done\nls "$(dirname "$7")" | wc -l > "$last"')
    assert result.exit_code == 0, result.output
    assert (tmp_path / "door.mp4").read_text().strip() == str(len(door_trace.ticks))


@pytest.mark.skipif(
    not (shutil.which("ffmpeg") and shutil.which("ffprobe")),
    reason="ffmpeg and ffprobe are not on PATH",
)
def test_a_real_ffmpeg_makes_an_h264_video_with_one_frame_per_tick(tmp_path, door_trace):
    path = tmp_path / "door.mp4"
    assert run("animate", DOOR, "-o", path, "-q").exit_code == 0
    probe = subprocess.run(
        [
            "ffprobe",
            "-v",
            "error",
            "-count_frames",
            "-select_streams",
            "v:0",
            "-show_entries",
            "stream=codec_name,nb_read_frames",
            "-of",
            "csv=p=0",
            str(path),
        ],
        capture_output=True,
        text=True,
        timeout=60,
        check=True,
    )
    assert probe.stdout.strip() == f"h264,{len(door_trace.ticks)}"


def test_a_failing_ffmpeg_is_one_error_line_with_what_it_said_and_no_file(tmp_path):
    result = door_mp4_with(tmp_path, 'echo "Unknown encoder libx264" >&2; exit 1')
    assert result.exit_code == 2
    assert result.stderr == "error: ffmpeg failed (exit 1): Unknown encoder libx264\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bin"]


# --- bad input -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "source, output, message",
    [
        ("missing.jsonl", "out.gif", r".*missing\.jsonl: cannot read file: .*"),
        ("not-a-trace.jsonl", "out.gif", r".*not-a-trace\.jsonl:1: a trace starts with a header.*"),
        ("no-world.jsonl", "out.gif", r".*no-world\.jsonl:1: the header has no usable world.*"),
        (
            DOOR,
            "out.avi",
            r".*out\.avi: cannot tell the picture format from '\.avi'; formats "
            r"are: \.gif, \.mp4",
        ),
    ],
)
def test_bad_input_is_one_error_line_exit_2_and_no_file(tmp_path, source, output, message):
    (tmp_path / "not-a-trace.jsonl").write_text('{"type": "tick", "tick": 0}\n')
    (tmp_path / "no-world.jsonl").write_text('{"type": "header", "scenario": "x"}\n')
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    result = run("animate", tmp_path / source, "-o", out_dir / output)
    assert result.exit_code == 2, result.output
    assert result.stdout == "" and len(result.stderr.splitlines()) == 1
    assert re.fullmatch("error: " + message, result.stderr.strip()), result.stderr
    assert list(out_dir.iterdir()) == []
