"""What a campaign's database says: a summary by grid size and team, the outcome counts, and
a picture of them (success rate by size and team, synthesis and resynthesis times,
outcomes). Plain data out; the command line renders the tables."""

from __future__ import annotations

import dataclasses
import io
from dataclasses import dataclass
from typing import Any

from teamsynth.campaign.execute import FAILED
from teamsynth.campaign.store import Store
from teamsynth.errors import TeamsynthError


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
    #: the values of the report's further grouping columns (`by`), in their order
    by: tuple[Any, ...] = ()

    @property
    def size(self) -> str:
        return "?" if self.rows is None else f"{self.rows}x{self.cols}"

    @property
    def team(self) -> str:
        return "?" if self.fliers is None else f"{self.fliers}f {self.walkers}w"

    @property
    def success_rate(self) -> float:
        return self.succeeded / self.runs if self.runs else 0.0

    @property
    def series(self) -> str:
        """The team, and the `by` values: one bar series of the success picture."""
        return " ".join([self.team, *(str(v) for v in self.by)])


@dataclass(frozen=True)
class Summary:
    groups: tuple[Group, ...]
    #: the further grouping columns, after size and team
    by: tuple[str, ...]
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
                    **dict(zip(self.by, g.by, strict=True)),
                }  # fmt: skip
                for g in self.groups
            ],
            "outcomes": dict(self.outcomes),
        }


def summary(store: Store, by: tuple[str, ...] = ()) -> Summary:
    """The runs by grid size and team, and by the columns `by` too (e.g. set_coordination)."""
    from teamsynth.campaign.store import NAMES

    for column in by:
        if column not in NAMES:
            raise TeamsynthError(
                f"--by: unknown column '{column}'; columns are: {', '.join(NAMES)}"
            )
    failed = ", ".join(f"'{o}'" for o in FAILED)
    keys = ", ".join(["rows", "cols", "fliers", "walkers", *by])
    groups = store.query(
        f"""SELECT rows, cols, fliers, walkers, count(*), count(*) FILTER (WHERE success),
                   count(*) FILTER (WHERE outcome IN ({failed})), median(ticks),
                   list_median(flatten(list(synthesis_times))),
                   list_median(flatten(list(resynthesis_times))) {"".join(f", {c}" for c in by)}
            FROM runs GROUP BY {keys}
            ORDER BY rows NULLS LAST, {keys.split(", ", 1)[1]}"""
    )
    outcomes = store.query(
        "SELECT outcome, count(*) AS n FROM runs GROUP BY outcome ORDER BY n DESC, outcome"
    )
    measured = [f.name for f in dataclasses.fields(Group) if f.name != "by"]
    return Summary(
        tuple(
            Group(**dict(zip(measured, row, strict=False)), by=tuple(row[10:])) for row in groups
        ),
        by,
        tuple((str(o), int(n)) for o, n in outcomes),
        _every(store, "first_synthesis_times"),
        _every(store, "resynthesis_times"),
    )


def _every(store: Store, column: str) -> tuple[float, ...]:
    """Every value of a list column, over all runs."""
    return tuple(store.query(f"SELECT coalesce(flatten(list({column})), []) FROM runs")[0][0])


def picture(s: Summary, title: str) -> bytes:
    """PNG: success rate by size and team, synthesis time distributions, outcome counts."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(15, 4.5), layout="constrained")
    FigureCanvasAgg(fig)
    success, times, outcomes = fig.subplots(1, 3)
    sizes = sorted({g.size for g in s.groups}, key=_size_key)
    teams = sorted({g.series for g in s.groups})
    width = 0.8 / max(len(teams), 1)
    for i, team in enumerate(teams):
        rates = {g.size: g.success_rate for g in s.groups if g.series == team}
        xs = [k + i * width for k, size in enumerate(sizes) if size in rates]
        success.bar(xs, [100 * rates[size] for size in sizes if size in rates], width,
                    label=team)  # fmt: skip
    success.set_xticks([k + 0.4 - width / 2 for k in range(len(sizes))], sizes)
    success.set_ylim(0, 130)  # room above the bars for the legend
    success.set_ylabel("runs that succeeded (%)")
    success.set_xlabel("grid")
    success.set_title("success rate by size and team")
    if teams:
        success.legend(title=" ".join(["team", *s.by]), fontsize="small", loc="upper center",
                       ncols=min(len(teams), 2))  # fmt: skip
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
    colours = [_OUTCOME_COLOURS.get(o, "tab:orange" if o not in FAILED else "tab:red")
               for o in names]  # fmt: skip
    outcomes.barh(names, counts, color=colours)
    outcomes.set_xlabel("runs")
    outcomes.set_title("outcomes (green: success, red: the run failed)")
    fig.suptitle(f"{title}: {s.runs} runs")
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=100)
    return out.getvalue()


#: a success is green; another answer about the scenario orange; a failed run red
_OUTCOME_COLOURS = {"completed": "tab:green", "step limit": "tab:green"}


def _size_key(size: str) -> tuple[int, int]:
    if "x" not in size:
        return (1 << 30, 0)
    rows, cols = size.split("x")
    return (int(rows), int(cols))
