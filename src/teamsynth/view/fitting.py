"""Text that stays inside a figure, however many agents: legends laid out in as many columns
as their widest entry allows, caption lines wrapped and, past their last line, shortened with
an ellipsis. Widths are measured by matplotlib's own renderer, in the font the figure is drawn
in, so what is laid out here is what is drawn.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, cast

from matplotlib.backend_bases import RendererBase
from matplotlib.font_manager import FontProperties

#: a legend entry's swatch, the gap after it and the gap between columns, in font sizes
#: (matplotlib's handlelength 2.0, handletextpad 0.8, and a column spacing of 1.5)
LEGEND_HANDLE_EM = 2.8
LEGEND_COLUMN_GAP_EM = 1.5
ELLIPSIS = "…"


def text_px(renderer: RendererBase, text: str, size: float, weight: str = "normal") -> float:
    """The width of `text` at `size` points, in the renderer's pixels."""
    width, _, _ = renderer.get_text_width_height_descent(
        text, FontProperties(size=size, weight=weight), ismath=False
    )
    return float(width)


@dataclass(frozen=True)
class LegendLayout:
    columns: int
    rows: int


def legend_layout(
    renderer: RendererBase,
    labels: Sequence[str],
    size: float,
    width_px: float,
    most: int | None = None,
) -> LegendLayout:
    """As many equal columns as fit in `width_px` with the widest label (at least one, at
    most `most`)."""
    em = cast(float, renderer.points_to_pixels(size))  # numpy-typed; a float for a float
    widest = max((text_px(renderer, s, size) for s in labels), default=0.0)
    entry = LEGEND_HANDLE_EM * em + widest
    columns = max(
        1, int((width_px + LEGEND_COLUMN_GAP_EM * em) // (entry + LEGEND_COLUMN_GAP_EM * em))
    )
    columns = min(columns, max(len(labels), 1), most or len(labels) or 1)
    return LegendLayout(columns, math.ceil(len(labels) / columns))


def legend_options(layout: LegendLayout, size: float, line_pt: float) -> dict[str, Any]:
    """`Figure.legend`'s keywords for `layout`: no frame, rows `line_pt` points apart, and
    the swatch and spacing `legend_layout` measured with."""
    return {
        "ncol": layout.columns,
        "fontsize": size,
        "frameon": False,
        "borderaxespad": 0,
        "handlelength": 2.0,
        "handletextpad": 0.8,
        "columnspacing": LEGEND_COLUMN_GAP_EM,
        "labelspacing": max(line_pt - size, 0) / size,
    }


def shorten(renderer: RendererBase, text: str, size: float, width_px: float) -> str:
    """`text`, or its longest beginning that fits in `width_px` followed by an ellipsis."""
    if text_px(renderer, text, size) <= width_px:
        return text
    lo, hi = 0, len(text)  # the longest fitting prefix is in [lo, hi)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if text_px(renderer, text[:mid].rstrip() + ELLIPSIS, size) <= width_px:
            lo = mid
        else:
            hi = mid
    return text[:lo].rstrip() + ELLIPSIS


def wrap(renderer: RendererBase, text: str, size: float, width_px: float, lines: int) -> list[str]:
    """`text` broken at spaces into at most `lines` lines of `width_px`; the last one
    shortened if the text goes on."""
    out: list[str] = []
    rest = text.split(" ")
    while rest and len(out) < lines:
        line = rest.pop(0)
        while rest and text_px(renderer, f"{line} {rest[0]}", size) <= width_px:
            line = f"{line} {rest.pop(0)}"
        out.append(line)
    if rest:
        out[-1] = out[-1] + " " + " ".join(rest)
    return [*out[:-1], shorten(renderer, out[-1], size, width_px)] if out else []
