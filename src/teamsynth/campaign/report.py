"""What a campaign's database says: a summary by grid size and team, the outcome counts, and
a picture of them (success rate by size and team, synthesis and resynthesis times,
outcomes). Plain data out; the command line renders the tables."""

from __future__ import annotations

import io
from dataclasses import dataclass
from typing import Any

from teamsynth.campaign.execute import FAILED
from teamsynth.campaign.store import Store


@dataclass(frozen=True)
class Group:
    """The runs of one grid size and team."""

    rows: int | None
    cols: int | None
    fliers: int | None
    walkers: int | None
    runs: int
    succeeded: int
    failed: int
    median_ticks: float | None
    median_synthesis_s: float | None
    median_resynthesis_s: float | None

    @property
    def size(self) -> str:
        return "?" if self.rows is None else f"{self.rows}x{self.cols}"

    @property
    def team(self) -> str:
        return "?" if self.fliers is None else f"{self.fliers}f {self.walkers}w"

    @property
    def success_rate(self) -> float:
        return self.succeeded / self.runs if self.runs else 0.0


@dataclass(frozen=True)
class Summary:
    groups: tuple[Group, ...]
    #: (outcome, runs), most frequent first
    outcomes: tuple[tuple[str, int], ...]
    #: every synthesis time: each agent's first, and the resyntheses after it
    first_synthesis_times: tuple[float, ...]
    resynthesis_times: tuple[float, ...]

    @property
    def runs(self) -> int:
        return sum(g.runs for g in self.groups)

    def to_json(self) -> dict[str, Any]:
        return {
            "runs": self.runs,
            "groups": [
                {
                    "size": g.size,
                    "team": g.team,
                    "runs": g.runs,
                    "succeeded": g.succeeded,
                    "failed": g.failed,
                    "success_rate": g.success_rate,
                    "median_ticks": g.median_ticks,
                    "median_synthesis_s": g.median_synthesis_s,
                    "median_resynthesis_s": g.median_resynthesis_s,
                }  # fmt: skip
                for g in self.groups
            ],
            "outcomes": dict(self.outcomes),
        }


def summary(store: Store) -> Summary:
    failed = ", ".join(f"'{o}'" for o in FAILED)
    groups = store.query(
        f"""SELECT rows, cols, fliers, walkers, count(*), count(*) FILTER (WHERE success),
                   count(*) FILTER (WHERE outcome IN ({failed})), median(ticks),
                   list_median(flatten(list(synthesis_times))),
                   list_median(flatten(list(resynthesis_times)))
            FROM runs GROUP BY rows, cols, fliers, walkers
            ORDER BY rows NULLS LAST, cols, fliers, walkers"""
    )
    outcomes = store.query(
        "SELECT outcome, count(*) AS n FROM runs GROUP BY outcome ORDER BY n DESC, outcome"
    )
    firsts = store.query("SELECT coalesce(flatten(list(first_synthesis_times)), []) FROM runs")[0][
        0
    ]
    resyntheses = store.query("SELECT coalesce(flatten(list(resynthesis_times)), []) FROM runs")[0][
        0
    ]
    return Summary(
        tuple(Group(*row) for row in groups),
        tuple((str(o), int(n)) for o, n in outcomes),
        tuple(firsts),
        tuple(resyntheses),
    )


def picture(s: Summary, title: str) -> bytes:
    """PNG: success rate by size and team, synthesis time distributions, outcome counts."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(15, 4.5), layout="constrained")
    FigureCanvasAgg(fig)
    success, times, outcomes = fig.subplots(1, 3)
    sizes = sorted({g.size for g in s.groups}, key=_size_key)
    teams = sorted({g.team for g in s.groups})
    width = 0.8 / max(len(teams), 1)
    for i, team in enumerate(teams):
        rates = {g.size: g.success_rate for g in s.groups if g.team == team}
        xs = [k + i * width for k, size in enumerate(sizes) if size in rates]
        success.bar(xs, [100 * rates[size] for size in sizes if size in rates], width,
                    label=team)  # fmt: skip
    success.set_xticks([k + 0.4 - width / 2 for k in range(len(sizes))], sizes)
    success.set_ylim(0, 130)  # room above the bars for the legend
    success.set_ylabel("runs that succeeded (%)")
    success.set_xlabel("grid")
    success.set_title("success rate by size and team")
    if teams:
        success.legend(title="team (fliers, walkers)", fontsize="small", loc="upper center",
                       ncols=min(len(teams), 4))  # fmt: skip
    series = [(list(s.first_synthesis_times), "first syntheses"),
              (list(s.resynthesis_times), "resyntheses")]  # fmt: skip
    shown = [(values, label) for values, label in series if values]
    if shown:
        times.boxplot(
            [v for v, _ in shown], orientation="horizontal", tick_labels=[lb for _, lb in shown]
        )
        times.set_xscale("log")
    times.set_xlabel("synthesis time (s)")
    times.set_title("synthesis and resynthesis times")
    names = [o for o, _ in s.outcomes][::-1]
    counts = [n for _, n in s.outcomes][::-1]
    colours = ["tab:red" if o in FAILED else "tab:blue" for o in names]
    outcomes.barh(names, counts, color=colours)
    outcomes.set_xlabel("runs")
    outcomes.set_title("outcomes (red: the run failed)")
    fig.suptitle(f"{title}: {s.runs} runs")
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=100)
    return out.getvalue()


def _size_key(size: str) -> tuple[int, int]:
    if "x" not in size:
        return (1 << 30, 0)
    rows, cols = size.split("x")
    return (int(rows), int(cols))
