"""A run as an animation: one frame per tick, the agents moving with a fading trail, the
obstacles changing as the team learns of them (hidden ones dashed until discovered, then
closed or unknown, then open, sensed free or sensed wall), and the tick's events as a caption.

The grid and legend are drawn once; each frame only moves the agents, recolours the
obstacles and rewrites the caption, then the canvas is read back as an image. GIF frames go
to Pillow; MP4 needs ffmpeg on PATH, fed the frames as PNG files from a temporary folder.
Either way the file is written whole or not at all, by teamsynth.io.write_atomically.
"""

from __future__ import annotations

import io
import shutil
import subprocess
import tempfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np
from matplotlib import rc_context
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image

from teamsynth.errors import Location, check
from teamsynth.io import write_atomically
from teamsynth.runtime.events import Event
from teamsynth.runtime.replay import Replay
from teamsynth.runtime.trace import Tick
from teamsynth.view.drawing import (
    STYLE,
    PictureError,
    agent_colours,
    agent_offsets,
    centre,
    draw_grid,
    draw_targets,
    legend_handles,
    load_run,
    output_format,
    paint_obstacles,
    view_limits,
)
from teamsynth.view.live import agent_letters
from teamsynth.view.terminal import LOG_QUIET, event_words

FORMATS = ("gif", "mp4")
DPI = 80
CAPTION_LINES = 3
MARKERS = {"N": "^", "E": ">", "S": "v", "W": "<"}
FFMPEG_TIMEOUT_S = 300


def caption(run: Replay, tick: Tick) -> list[tuple[str, str]]:
    """(text, colour) lines under the grid: the tick's events, else the latest earlier one
    in grey; then each agent's goal and stack depth."""
    events = [e for e in tick.events if type(e) not in LOG_QUIET]
    lines: list[tuple[str, str]] = []
    if events:
        shown = events[:CAPTION_LINES]
        lines = [(_event_line(e), "black") for e in shown]
        if len(events) > len(shown):
            lines[-1] = (lines[-1][0] + f"  (+{len(events) - len(shown)} more)", "black")
    else:
        earlier = [
            (t, e) for t, e in run.trace.events() if t < tick.tick and type(e) not in LOG_QUIET
        ]
        if earlier:
            t, e = earlier[-1]
            lines = [(f"(tick {t}) {_event_line(e)}", "#888888")]
    lines += [("", "black")] * (CAPTION_LINES - len(lines))
    goals = "   ".join(f"{n}: {s.goal} [stack {s.stack}]" for n, s in tick.agents.items())
    return [*lines, (goals, "#333333")]


def _event_line(e: Event) -> str:
    who, what = event_words(e)
    return f"{who}: {what}"


class Frames:
    """The animation's figure, built once: iterate for one RGB image per tick (all the same
    size); `pixel` says where a cell's centre is in them."""

    def __init__(self, run: Replay):
        self.run = run
        with rc_context(STYLE):
            self._build()

    def _build(self) -> None:
        run, grid = self.run, self.run.scenario.grid
        (x0, x1), (y0, y1) = view_limits(grid)
        c = min(0.5, 7.4 / (x1 - x0), 6 / (y1 - y0))
        gw, gh = (x1 - x0) * c, (y1 - y0) * c
        names = run.agents
        colours = agent_colours(names)
        handles = legend_handles(run, colours, paths=False)
        line = 0.2
        w = max(gw + 0.5, 8.0)
        h = 0.6 + gh + 0.1 + (CAPTION_LINES + 1) * line + 0.1 + -(-len(handles) // 4) * line + 0.2
        self.figure = fig = Figure(figsize=(w, h), dpi=DPI)
        self.canvas = FigureCanvasAgg(fig)
        self.title = fig.text(
            0.5, 1 - 0.4 / h, "", ha="center", va="center", fontsize=12, fontweight="bold"
        )
        self.ax = ax = fig.add_axes(((w - gw) / 2 / w, 1 - (0.6 + gh) / h, gw / w, gh / h))
        self.patches = draw_grid(ax, run.scenario, run.world_after(run.first - 1), c * 72)
        draw_targets(ax, run.scenario, colours, c * 72)
        top = 0.6 + gh + 0.1
        self.texts = [
            fig.text(0.3 / w, 1 - (top + (i + 0.5) * line) / h, "", fontsize=9, va="center")
            for i in range(CAPTION_LINES + 1)
        ]
        fig.legend(
            handles=handles,
            loc="upper left",
            bbox_to_anchor=(0.3 / w, 1 - (top + (CAPTION_LINES + 1) * line + 0.1) / h),
            ncol=4,
            fontsize=8,
            frameon=False,
            borderaxespad=0,
        )
        self.offsets = agent_offsets(names, radius=0.17)
        self.letters = letters = agent_letters(names)
        self.trails, self.bodies, self.labels = {}, {}, {}
        for n in names:
            self.trails[n] = ax.plot(
                [],
                [],
                color=colours[n],
                linewidth=c * 72 * 0.05,
                alpha=0.35,
                solid_capstyle="round",
                zorder=4,
            )[0]
            self.bodies[n] = ax.plot(
                [],
                [],
                marker="o",
                markersize=c * 72 * 0.5,
                color=colours[n],
                markeredgecolor="white",
                markeredgewidth=1.2,
                linestyle="none",
                zorder=7,
            )[0]
            self.labels[n] = ax.text(
                0,
                0,
                letters[n],
                color="white",
                fontsize=c * 72 * 0.22,
                fontweight="bold",
                ha="center",
                va="center",
                zorder=8,
            )
        self.moving = [
            *self.trails.values(),
            *self.bodies.values(),
            *self.labels.values(),
            self.title,
            *self.texts,
        ]
        for artist in self.moving:
            artist.set_animated(True)  # left out of canvas.draw(), drawn per frame on top

    def __len__(self) -> int:
        return len(self.run.trace.ticks)

    def pixel(self, cell: int) -> tuple[int, int]:
        """(x, y) of `cell`'s centre in a frame, origin top-left (array index [y, x])."""
        x, y = self.ax.transData.transform(centre(self.run.scenario.grid, cell))
        return int(x), int(self.figure.bbox.height - y)

    def __iter__(self) -> Iterator[Image.Image]:
        with rc_context(STYLE):
            yield from self._frames()

    def _frames(self) -> Iterator[Image.Image]:
        run, grid, canvas = self.run, self.run.scenario.grid, self.canvas
        end = run.trace.end.get("ticks", run.last)
        path: dict[str, list[tuple[float, float]]] = {n: [] for n in run.agents}
        world, background = None, None
        for tick in run.trace.ticks:
            if run.world_after(tick.tick) is not world:
                # the obstacles changed (a few times a run): redraw the still part once
                world = run.world_after(tick.tick)
                paint_obstacles(self.patches, world)
                canvas.draw()
                background = canvas.copy_from_bbox(self.figure.bbox)
            canvas.restore_region(background)
            self.title.set_text(f"{run.scenario.name} · tick {tick.tick} / {end}")
            for n in run.agents:
                snap = tick.agents[n]  # the replay checked every agent is in every tick
                cx, cy = centre(grid, snap.cell)
                point = (cx + self.offsets[n][0], cy + self.offsets[n][1])
                path[n].append(point)
                self.trails[n].set_data(*zip(*path[n], strict=True))
                self.bodies[n].set_data([point[0]], [point[1]])
                self.bodies[n].set_marker(MARKERS.get(snap.heading or "", "o"))
                self.labels[n].set_position(point)
                self.labels[n].set_text(self.letters[n])
            for text, (words, colour) in zip(self.texts, caption(run, tick), strict=True):
                text.set_text(words)
                text.set_color(colour)
            for artist in self.moving:
                self.figure.draw_artist(artist)
            yield Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3].copy())


def write_animation(trace: str | Path, path: Path, fps: float = 4.0) -> int:
    """Read `trace` and write its animation to `path` (.gif, or .mp4 with ffmpeg on PATH),
    whole or not at all; returns the number of frames."""
    fmt = output_format(path, FORMATS)
    ffmpeg = shutil.which("ffmpeg") if fmt == "mp4" else None
    if fmt == "mp4" and ffmpeg is None:
        raise PictureError(
            "writing .mp4 needs ffmpeg on PATH and there is none; install ffmpeg or write a .gif",
            Location(str(path)),
        )
    run = load_run(trace)
    video, count = _gif(run, fps) if fmt == "gif" else _mp4(run, fps, ffmpeg)
    write_atomically(path, video)
    return count


def _gif(run: Replay, fps: float) -> tuple[bytes, int]:
    """The GIF's bytes and its number of frames."""
    # Pillow's default (median cut) quantizer takes seconds a run; octree takes a tenth
    images = [im.quantize(colors=128, method=Image.Quantize.FASTOCTREE) for im in Frames(run)]
    durations = [round(1000 / fps)] * len(images)
    durations[-1] = max(durations[-1], 2000)  # hold the last frame
    out = io.BytesIO()
    images[0].save(
        out, format="GIF", save_all=True, append_images=images[1:], duration=durations, loop=0
    )
    return out.getvalue(), len(images)


def _mp4(run: Replay, fps: float, ffmpeg: str | None) -> tuple[bytes, int]:
    """The MP4's bytes, made by ffmpeg from one PNG per frame, and the number of frames."""
    check(ffmpeg is not None, "write_animation found ffmpeg before drawing")
    with tempfile.TemporaryDirectory(prefix="teamsynth-frames-") as folder:
        frames, video = Path(folder) / "frames", Path(folder) / "video.mp4"
        frames.mkdir()
        count = 0
        for count, image in enumerate(Frames(run), 1):
            image.save(frames / f"{count:05d}.png")
        command = [
            str(ffmpeg),
            "-y",
            "-loglevel",
            "error",
            "-framerate",
            f"{fps:g}",
            "-i",
            str(frames / "%05d.png"),
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-c:v",
            "libx264",
            "-pix_fmt",
            "yuv420p",
            "-f",
            "mp4",
            str(video),
        ]
        try:
            done = subprocess.run(command, capture_output=True, text=True, timeout=FFMPEG_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            raise PictureError(f"ffmpeg did not finish within {FFMPEG_TIMEOUT_S} s") from None
        if done.returncode != 0:
            said = (done.stderr.strip().splitlines() or ["no message"])[-1]
            raise PictureError(f"ffmpeg failed (exit {done.returncode}): {said}")
        return video.read_bytes(), count
