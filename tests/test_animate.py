"""`teamsynth animate`: one frame per tick, obstacles as the team knew them at each tick."""

from __future__ import annotations

import os
import re
import shutil
import stat
import subprocess
from pathlib import Path

import pytest
from matplotlib.colors import to_rgb
from PIL import Image

from support.cli_run import run
from teamsynth.view import drawing
from teamsynth.view.animate import Frames, caption
from teamsynth.view.drawing import load_run

GOLDEN = Path(__file__).parent / "golden"
DOOR, SCOUTING = GOLDEN / "door.jsonl", GOLDEN / "scouting.jsonl"
DOOR_CELL = 47




def close_to(got, colour: str, tolerance: int = 3) -> bool:
    want = tuple(round(v * 255) for v in to_rgb(colour))
    return all(abs(g - w) <= tolerance for g, w in zip(got[:3], want, strict=True))


@pytest.fixture(scope="module")
def door_gif(tmp_path_factory):
    path = tmp_path_factory.mktemp("animate") / "door.gif"
    result = run("animate", DOOR, "-o", path)
    return result, path


def gif_frame(path: Path, index: int) -> Image.Image:
    with Image.open(path) as gif:
        gif.seek(index)
        return gif.convert("RGB")


def test_the_door_gif_has_one_frame_per_tick(door_gif):
    result, path = door_gif
    ticks = len(load_run(DOOR).trace.ticks)
    assert result.exit_code == 0, result.output
    assert result.stdout == f"{path}: {ticks} frames at 4 per second\n"
    with Image.open(path) as gif:
        assert gif.format == "GIF"
        assert gif.n_frames == ticks == 44
        assert gif.info["duration"] == 250


def test_the_door_changes_from_hidden_to_closed_to_open_as_the_team_learns(door_gif):
    """Tick 11: nobody knows the door (free in its middle); 12: quad discovers it closed;
    18: digit opens it; it stays open to the end."""
    _, path = door_gif
    frames = Frames(load_run(DOOR))
    xy = frames.pixel(DOOR_CELL)
    for tick, colour in ((11, drawing.FREE), (12, drawing.DOOR_CLOSED),
                         (17, drawing.DOOR_CLOSED), (43, drawing.DOOR_OPEN)):
        got = gif_frame(path, tick).getpixel(xy)
        assert close_to(got, colour), (tick, got, colour)
    wall = gif_frame(path, 0).getpixel(frames.pixel(43))
    assert close_to(wall, drawing.WALL), wall


def test_frames_show_each_agent_at_its_cell_of_the_tick():
    door = load_run(DOOR)
    frames = Frames(door)
    images = list(frames)
    assert len(images) == len(frames) == len(door.trace.ticks)
    assert len({im.size for im in images}) == 1
    colours = drawing.agent_colours(door.agents)
    for index in (0, 12, 30):
        tick = door.trace.ticks[index]
        for name, snap in tick.agents.items():
            x, y = drawing.centre(door.scenario.grid, snap.cell)
            dx, dy = frames.offsets[name]
            px, py = frames.ax.transData.transform((x + dx, y + dy))
            px, py = int(px), int(frames.figure.bbox.height - py)
            # the marker (circle or heading triangle) with a white letter on it
            window = [images[index].getpixel((px + i, py + j))
                      for i in range(-5, 6) for j in range(-5, 6)]
            share = sum(close_to(p, colours[name], 10) for p in window) / len(window)
            assert share > 0.3, (index, name, share)


def test_the_caption_is_the_ticks_events_else_the_last_one_in_grey():
    door = load_run(DOOR)
    ticks = {t.tick: t for t in door.trace.ticks}
    at_12 = [text for text, _ in caption(door, ticks[12])]
    assert at_12[0] == "quad: discovered door at 47 from 46"
    assert "(+2 more)" in at_12[2]
    assert at_12[3].startswith("quad: wait at 46 [stack 1]")
    text, colour = caption(door, ticks[13])[0]
    assert text.startswith("(tick 12) ") and colour != "black"
    assert all(text == "" for text, _ in caption(door, ticks[0])[:3])


def test_scouting_shows_the_uncertain_regions_sensed_wall_and_sensed_free_at_the_end(
        tmp_path):
    path = tmp_path / "scouting.gif"
    assert run("animate", SCOUTING, "-o", path, "--fps", "10", "-q").exit_code == 0
    frames = Frames(load_run(SCOUTING))
    last = len(frames) - 1
    assert close_to(gif_frame(path, last).getpixel(frames.pixel(34)), drawing.SENSED_WALL)
    assert close_to(gif_frame(path, last).getpixel(frames.pixel(60)), drawing.SENSED_FREE)
    assert close_to(gif_frame(path, 20).getpixel(frames.pixel(60)), drawing.FREE)
    assert close_to(gif_frame(path, 24).getpixel(frames.pixel(60)), drawing.UNKNOWN)


def test_reruns_give_the_same_gif(tmp_path, door_gif):
    again = tmp_path / "again.gif"
    assert run("animate", DOOR, "-o", again, "-q").exit_code == 0
    assert again.read_bytes() == door_gif[1].read_bytes()


# --- mp4 and ffmpeg ------------------------------------------------------------------------


def fake_ffmpeg(folder: Path, body: str) -> Path:
    folder.mkdir()
    tool = folder / "ffmpeg"
    tool.write_text(f"#!/bin/sh\n{body}\n")
    tool.chmod(tool.stat().st_mode | stat.S_IXUSR)
    return folder


def test_mp4_without_ffmpeg_on_path_is_an_error_and_no_file(tmp_path):
    empty = tmp_path / "bin"
    empty.mkdir()
    result = run("animate", DOOR, "-o", tmp_path / "door.mp4", env={"PATH": str(empty)})
    assert result.exit_code == 2
    assert re.fullmatch(r"error: .*door\.mp4: writing \.mp4 needs ffmpeg on PATH .*\n",
                        result.stderr)
    assert not (tmp_path / "door.mp4").exists()


def test_mp4_is_made_by_ffmpeg_from_one_png_per_tick(tmp_path):
    # the fake counts the frames it is given and writes that as the "video"
    bin_dir = fake_ffmpeg(tmp_path / "bin", 'for last; do :; done\n'
                          'ls "$(dirname "$7")" | wc -l > "$last"')
    result = run("animate", DOOR, "-o", tmp_path / "door.mp4",
                 env={"PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}"})
    assert result.exit_code == 0, result.output
    assert (tmp_path / "door.mp4").read_text().strip() == "44"


@pytest.mark.skipif(not (shutil.which("ffmpeg") and shutil.which("ffprobe")),
                    reason="ffmpeg and ffprobe are not on PATH")
def test_a_real_ffmpeg_makes_an_h264_video_with_one_frame_per_tick(tmp_path):
    path = tmp_path / "door.mp4"
    assert run("animate", DOOR, "-o", path, "-q").exit_code == 0
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                            "-show_entries", "stream=codec_name,nb_read_frames", "-of", "csv=p=0",
                            str(path)], capture_output=True, text=True, timeout=60, check=True)
    assert probe.stdout.strip() == "h264,44"


def test_a_failing_ffmpeg_is_one_error_line_with_what_it_said_and_no_file(tmp_path):
    bin_dir = fake_ffmpeg(tmp_path / "bin", 'echo "Unknown encoder libx264" >&2; exit 1')
    result = run("animate", DOOR, "-o", tmp_path / "door.mp4",
                 env={"PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}"})
    assert result.exit_code == 2
    assert result.stderr == "error: ffmpeg failed (exit 1): Unknown encoder libx264\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bin"]


# --- bad input -----------------------------------------------------------------------------


@pytest.mark.parametrize("source, output, message", [
    ("missing.jsonl", "out.gif", r".*missing\.jsonl: cannot read file: .*"),
    ("not-a-trace.jsonl", "out.gif", r".*not-a-trace\.jsonl:1: a trace starts with a header.*"),
    ("no-world.jsonl", "out.gif", r".*no-world\.jsonl:1: the header has no usable world.*"),
    (DOOR, "out.avi", r".*out\.avi: cannot tell the picture format from '\.avi'; formats "
     r"are: \.gif, \.mp4"),
])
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
