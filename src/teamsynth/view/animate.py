"""A run as an animation: one frame per tick, the agents moving with a fading trail, the
obstacles changing as the team learns of them (hidden ones dashed until discovered, then
closed or unknown, then open, sensed free or sensed wall), and the tick's events as a caption.

The grid and legend are drawn once; each frame only moves the agents, recolours the
obstacles, draws what agents modelling a teammate through belief see and believe at the tick
(view/sight.py) and rewrites the caption, then the canvas is read back as an image. GIF frames go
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
    agent_offsets,
    belief_hatches,
    centre,
    draw_grid,
    draw_sightings,
    draw_targets,
    legend_handles,
    load_run,
    numbered,
    output_format,
    paint_obstacles,
    view_limits,
)
from teamsynth.view.fitting import legend_layout, legend_options, wrap
from teamsynth.view.live import agent_letters
from teamsynth.view.palette import agent_colours
from teamsynth.view.scale import cell_px
from teamsynth.view.sight import sightings
from teamsynth.view.terminal import LOG_QUIET, event_words

FORMATS = ("gif", "mp4")
DPI = 80
#: the tick's events get this many lines of the caption, then each agent one line
CAPTION_LINES = 3
#: a cell's side in a frame, unless the grid would then be larger than MOST_GRID_PX
CELL_PX = 40.0
MOST_GRID_PX = (1280.0, 1024.0)
#: a frame is never narrower than this, so that the caption and legend have room
MIN_WIDTH_PX = 640.0
#: the layout, top to bottom, in pixels: title strip, (rulers), grid, caption, legend
TITLE_PX = 48.0
RULER_STRIP_PX = 24.0
GAP_PX = 8.0
LINE_PX = 16.0
MARGIN_PX = 24.0
CAPTION_PT = 9.0
LEGEND_PT = 8.0
MARKERS = {"N": "^", "E": ">", "S": "v", "W": "<"}
FFMPEG_TIMEOUT_S = 300


def caption(run: Replay, tick: Tick) -> list[tuple[str, str]]:
    """(text, colour) lines under the grid: the tick's events, else the latest earlier one
    in grey (CAPTION_LINES of them); then a line per agent, in its colour, with its goal and
    stack depth."""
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
    colours = agent_colours(run.agents)
    goals = [(f"{n}: {s.goal} [stack {s.stack}]", colours[n]) for n, s in tick.agents.items()]
    return [*lines, *goals]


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
        cell = cell_px(x1 - x0, y1 - y0, CELL_PX, MOST_GRID_PX)
        gw, gh = (x1 - x0) * cell, (y1 - y0) * cell
        ruler = 0.0 if numbered(grid, cell) else RULER_STRIP_PX
        names = run.agents
        colours = agent_colours(names)
        handles = legend_handles(run, colours, paths=False)
        w = max(gw + 2 * (MARGIN_PX + ruler), MIN_WIDTH_PX)
        self.figure = fig = Figure(figsize=(w / DPI, 1), dpi=DPI)
        self.canvas = FigureCanvasAgg(fig)
        self.renderer = self.canvas.get_renderer()
        self._wraps: dict[tuple[str, int], list[str]] = {}
        self.text_width = w - 2 * MARGIN_PX
        legend = legend_layout(
            self.renderer, [h.get_label() for h in handles], LEGEND_PT, self.text_width
        )
        top = TITLE_PX + ruler  # the grid's top edge
        below = top + gh + GAP_PX  # the caption's
        lines = CAPTION_LINES + len(names)
        h = below + lines * LINE_PX + GAP_PX + legend.rows * LINE_PX + MARGIN_PX
        fig.set_size_inches(w / DPI, h / DPI)
        self.title = fig.text(
            0.5,
            1 - TITLE_PX * 0.6 / h,
            "",
            ha="center",
            va="center",
            fontsize=12,
            fontweight="bold",
        )
        left = (w - gw) / 2 + ruler / 2  # the ruler strip on the left, the grid centred beside
        self.ax = ax = fig.add_axes((left / w, 1 - (top + gh) / h, gw / w, gh / h))
        self.patches = draw_grid(
            ax, run.scenario, run.world_after(run.first - 1), cell * 72 / DPI, DPI
        )
        draw_targets(ax, run.scenario, colours, cell * 72 / DPI)
        self.texts = [
            fig.text(
                MARGIN_PX / w,
                1 - (below + (i + 0.5) * LINE_PX) / h,
                "",
                fontsize=CAPTION_PT,
                va="center",
            )
            for i in range(lines)
        ]
        fig.legend(
            handles=handles,
            loc="upper left",
            bbox_to_anchor=(MARGIN_PX / w, 1 - (below + lines * LINE_PX + GAP_PX) / h),
            **legend_options(legend, LEGEND_PT, LINE_PX * 72 / DPI),
        )
        c = cell / DPI  # inches per cell, for the marks' sizes below
        self.colours, self.hatches = colours, belief_hatches(names)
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

    def fitted(self, lines: list[tuple[str, str]]) -> list[tuple[str, str]]:
        """The caption's lines as drawn, none wider than the frame: the events wrapped into
        the free event lines (one left for each later event), the last shortened; each
        agent's line shortened."""
        events = [line for line in lines[:CAPTION_LINES] if line[0]]
        out: list[tuple[str, str]] = []
        for i, (words, colour) in enumerate(events):
            room = CAPTION_LINES - len(out) - (len(events) - i - 1)
            out += [(piece, colour) for piece in self._wrapped(words, room)]
        out += [("", "black")] * (CAPTION_LINES - len(out))
        agents = [(self._wrapped(words, 1)[0], colour) for words, colour in lines[CAPTION_LINES:]]
        return [*out, *agents]

    def _wrapped(self, words: str, lines: int) -> list[str]:
        # remembered: most ticks repeat the agents' lines, and each measurement takes ~1 ms
        key = (words, lines)
        if key not in self._wraps:
            self._wraps[key] = wrap(self.renderer, words, CAPTION_PT, self.text_width, lines)
        return self._wraps[key]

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
            # drawn under the moving marks, made anew each tick (they change most ticks)
            sight = draw_sightings(
                self.ax, grid, sightings(run, tick.tick), self.colours, self.hatches, True
            )
            for artist in sight:
                self.figure.draw_artist(artist)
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
            for text, (words, colour) in zip(
                self.texts, self.fitted(caption(run, tick)), strict=True
            ):
                text.set_text(words)
                text.set_color(colour)
            for artist in self.moving:
                self.figure.draw_artist(artist)
            for artist in sight:
                artist.remove()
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
