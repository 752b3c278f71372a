"""The bench's picture: SLUGS/teamsynth per corpus spec, and the scale part's synthesis times,
each against its targets, so that a regression shows at a glance.

Drawn from the figures bench/run.py writes (build/bench/bench.json), with matplotlib's Agg
renderer (no display needed); redraw a saved run with

    .venv/bin/python bench/plot.py build/bench/bench.json -o build/bench/bench.png
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

#: the issue's targets for SLUGS/teamsynth (bench/run.py TARGET_BANDS): 10x above 10 s, 3x
#: from 1 s to 10 s
BANDS = ((10.0, 10.0, "tab:red"), (1.0, 3.0, "tab:orange"))
#: the scale part's series: metric, legend label, marker, colour
SERIES = (
    ("resynthesis_median_s", "median resynthesis", "o", "tab:blue"),
    ("resynthesis_max_s", "max resynthesis", "s", "tab:purple"),
    ("first_max_s", "first synthesis (slowest agent)", "^", "tab:green"),
    ("synthesis_max_s", "slowest synthesis (where a target is on it)", "v", "tab:olive"),
)
#: series drawn only for the cases that have a target on them
TARGET_ONLY = {"synthesis_max_s"}


def _number(text: str) -> tuple[float | None, str]:
    """A CSV figure like '2.5', '>=3.1' or '<=0.4' as (value, relation)."""
    if not text:
        return None, ""
    for rel in (">=", "<=", ">"):
        if text.startswith(rel):
            return float(text[len(rel) :]), rel
    return float(text), "="


def _short(name: str) -> str:
    stem = name.rsplit(".", 1)[0]
    return ("…" + stem.rsplit("__", 1)[1]) if "__" in stem else stem


def corpus_panel(ax, specs: list[dict]) -> None:
    """One bar per corpus spec with a ratio, coloured by the target band SLUGS's time puts it
    in; bars that are only bounds (SLUGS or we did not finish) are hatched."""
    rows = []
    for s in specs:
        r, rel = _number(s.get("check_ratio", ""))
        slugs_s, _ = _number(s.get("slugs_check_cpu_s", ""))
        if s.get("suite") == "corpus" and r is not None and r > 0:
            rows.append((slugs_s or 0.0, _short(s["spec"]), r, rel))
    rows.sort()
    if not rows:
        ax.text(0.5, 0.5, "no corpus ratios in this run", ha="center", transform=ax.transAxes)
        ax.set_axis_off()
        return
    xs = range(len(rows))
    colours = []
    for slugs_s, *_ in rows:
        band = next((c for above, _, c in BANDS if slugs_s > above), "tab:gray")
        colours.append(band)
    bars = ax.bar(xs, [r for _, _, r, _ in rows], color=colours)
    for bar, (_, _, _, rel) in zip(bars, rows, strict=True):
        if rel != "=":
            bar.set_hatch("//")
    ax.set_yscale("log")
    ax.axhline(1.0, color="black", linewidth=0.8, linestyle=":")
    for _, need, colour in BANDS:
        ax.axhline(need, color=colour, linewidth=1.2, linestyle="--",
                   label=f"target {need:g}× (SLUGS > {'10' if need == 10 else '1'} s)")  # fmt: skip
    ax.set_xticks(list(xs), [name for _, name, _, _ in rows], rotation=60, ha="right", fontsize=7)
    ax.set_ylabel("SLUGS CPU / teamsynth CPU (log)")
    ax.set_title("realizability, corpus specs by SLUGS's time (grey: no target, hatched: bound)")
    ax.legend(fontsize=7, loc="upper left")


def scale_panel(ax, scale: list[dict]) -> None:
    """Per scale case, the median and max resynthesis and the slowest first synthesis, with
    each target as a dashed bar at its limit in its series' colour, a red cross on a figure
    that misses it; a run killed at its limit is marked 'timeout'."""
    if not scale:
        ax.text(0.5, 0.5, "no scale part in this run", ha="center", transform=ax.transAxes)
        ax.set_axis_off()
        return
    xs = range(len(scale))
    for metric, label, marker, colour in SERIES:
        points = [
            (x, r.get(metric))
            for x, r in zip(xs, scale, strict=True)
            if metric not in TARGET_ONLY or any(t["metric"] == metric for t in r.get("targets", []))
        ]
        points = [(x, v) for x, v in points if v]
        if points:
            ax.plot(*zip(*points, strict=True), marker, color=colour, label=label, markersize=7)
    colour_of = {metric: colour for metric, _, _, colour in SERIES}
    labelled = False
    for x, r in zip(xs, scale, strict=True):
        for t in r.get("targets", []):
            if t["metric"] not in colour_of:
                continue
            ax.plot([x - 0.3, x + 0.3], [t["limit"], t["limit"]], color=colour_of[t["metric"]],
                    linewidth=2, linestyle="--",
                    label=None if labelled else "target (its series' colour)")  # fmt: skip
            labelled = True
            if t["verdict"] == "MISSED" and r.get(t["metric"]):
                ax.plot([x], [r[t["metric"]]], "x", color="tab:red", markersize=12,
                        markeredgewidth=2)  # fmt: skip
        if r.get("status") != "ok":
            ax.annotate(r.get("status", ""), (x, 0.9), xycoords=("data", "axes fraction"),
                        ha="center", color="tab:red", fontsize=8)  # fmt: skip
    ax.set_yscale("log")
    ax.set_xticks(list(xs), [r["case"] for r in scale], rotation=30, ha="right", fontsize=8)
    ax.set_ylabel("seconds (log)")
    ax.set_title("scale: synthesis times in whole runs (medians of runs)")
    ax.legend(fontsize=7, loc="upper left")


def draw(path: Path, specs: list[dict], scale: list[dict], title: str = "teamsynth bench") -> None:
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(12, 10))
    corpus_panel(top, specs)
    scale_panel(bottom, scale)
    fig.suptitle(title)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("figures", type=Path, help="a bench.json written by bench/run.py")
    p.add_argument("-o", "--output", type=Path, help="the PNG (default: beside the JSON)")
    args = p.parse_args(argv)
    data = json.loads(args.figures.read_text())
    out = args.output or args.figures.with_suffix(".png")
    draw(out, data.get("specs", []), data.get("scale", []), data.get("title", "teamsynth bench"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
