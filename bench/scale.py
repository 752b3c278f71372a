"""The "scale" part of `make bench`: whole runs of generated scenarios (bench/scalegen.py) and
of the case studies, each in a fresh process, against the issue's targets.

Every run is `python bench/scale_worker.py SCENARIO` (the library's `simulate`, as `teamsynth
simulate` runs it); the synthesis times are the trace's `synthesis` events. Per run: the
process's wall time and peak RSS (os.wait4), the number of syntheses, each agent's first
synthesis, the median and max of the resyntheses (every synthesis after an agent's first),
and the outcome. A case is run 3 times (`repeat`) and each figure is the median of the runs;
a run past its wall-time limit is killed and recorded as `timeout`, keeping the syntheses it
had reported.

    .venv/bin/python bench/scale.py                    # every case
    .venv/bin/python bench/scale.py --quick            # 25x25 and the case studies
    .venv/bin/python bench/scale.py --only 15x15 --repeat 1
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import re
import statistics
import sys
from collections.abc import Iterable
from dataclasses import asdict, dataclass, field
from pathlib import Path

from rich.console import Console
from rich.table import Table

from teamsynth.io import write_atomically

BENCH = Path(__file__).resolve().parent
ROOT = BENCH.parent
WORKER = BENCH / "scale_worker.py"

sys.path.insert(0, str(BENCH))
import pace  # noqa: E402  (bench/ is not a package)
import scalegen  # noqa: E402
from child import run_child  # noqa: E402

GIB = 1024.0  # MiB


@dataclass(frozen=True)
class Target:
    """`metric` must stay below `limit` (seconds, or MiB for peak memory)."""

    metric: str
    limit: float
    label: str


@dataclass(frozen=True)
class ScaleCase:
    name: str
    #: a generated scenario: (rows, cols, agents, seed, open); or a scenario file
    generate: tuple[int, int, int, int, bool] | None = None
    path: Path | None = None
    coordination: str = "resynthesis"
    #: a step limit: only the first syntheses matter (the 200x200 case)
    steps: int | None = None
    limit_s: float = 300.0
    targets: tuple[Target, ...] = ()
    #: grid side, for the picture (None: a case study)
    size: int | None = None
    quick: bool = False
    #: every pair of agents can collide (scale_worker.py --collide)
    collide: bool = False
    #: the strategy layers (`--layers`; None: the runtime's own choice)
    layers: str | None = None


def _generated(rows: int, agents: int, seed: int = 0, open_: bool = False) -> tuple:
    return (rows, rows, agents, seed, open_)


def _study(name: str) -> Path:
    return ROOT / "scenarios" / f"{name}.yaml"


RESYNTH_25 = (
    Target("resynthesis_median_s", 0.05, "median resynthesis < 50 ms"),
    Target("resynthesis_max_s", 0.3, "max resynthesis < 300 ms"),
    Target("wall_s", 5.0, "whole run < 5 s"),
)
RESYNTH_64 = (
    Target("resynthesis_median_s", 0.3, "median resynthesis < 300 ms"),
    Target("resynthesis_max_s", 2.0, "max resynthesis < 2 s"),
    Target("wall_s", 60.0, "whole run < 60 s"),
    Target("maxrss_mib", GIB, "peak memory < 1 GiB"),
)
STUDY = (Target("resynthesis_median_s", 0.02, "median resynthesis < 20 ms"),)
STUDY_ASSIGNABLE = (Target("synthesis_max_s", 1.0, "synthesis < 1 s"),)
#: issue 11, point 6: with belief (and collision avoidance where agents can collide)
STUDY_BELIEF = (
    Target("first_max_s", 2.0, "synthesis < 2 s per agent"),
    Target("resynthesis_median_s", 0.5, "median resynthesis < 0.5 s"),
)

CASES: tuple[ScaleCase, ...] = (
    *(
        ScaleCase(f"{s} case study", path=_study(s), limit_s=120, targets=STUDY, quick=True)
        for s in ("door", "scouting", "chain")
    ),
    *(
        ScaleCase(
            f"{s} assignable",
            path=_study(s),
            coordination="assignable",
            limit_s=180,
            targets=STUDY_ASSIGNABLE,
            quick=s == "door",
        )  # fmt: skip
        for s in ("door", "scouting", "chain")
    ),
    *(
        ScaleCase(
            f"{s} through belief", path=_study(f"{s}-belief"), limit_s=300, targets=STUDY_BELIEF
        )
        for s in ("door", "scouting", "chain")
    ),
    # the door with collision avoidance forced on between Digit and the quadcopter: SLUGS's
    # route takes 904 CPre steps there, the attractor route 337 (the run ends in a deadlock
    # at the door, where the waiting quadcopter stands in Digit's only way). The run's own
    # layers are the attractor route's, and carry the targets; SLUGS's, which a run steps
    # only when asked (`--layers slugs`), are timed beside them for comparison
    *(
        ScaleCase(
            f"door through belief, collisions on{note}",
            path=_study("door-belief"),
            limit_s=300,
            targets=STUDY_BELIEF if layers is None else (),
            collide=True,
            layers=layers,
        )
        for layers, note in ((None, ""), ("slugs", ", --layers slugs"))
    ),
    ScaleCase("15x15 4 agents", _generated(15, 4), limit_s=180, size=15),
    ScaleCase(
        "25x25 4 agents", _generated(25, 4), limit_s=150, targets=RESYNTH_25, size=25, quick=True
    ),  # fmt: skip
    ScaleCase("40x40 4 agents", _generated(40, 4), limit_s=400, size=40),
    ScaleCase("64x64 4 agents", _generated(64, 4), limit_s=600, targets=RESYNTH_64, size=64),
    ScaleCase(
        "200x200 open 2 agents",
        _generated(200, 2, open_=True),
        steps=1,
        limit_s=300,
        targets=(Target("first_max_s", 5.0, "first synthesis < 5 s per agent"),),
        size=200,
    ),
    ScaleCase(
        "25x25 assignable",
        _generated(25, 4),
        coordination="assignable",
        # a whole run takes ~30 s wall since the explicit search (before: over 300 s for a
        # Digit's synthesis alone)
        limit_s=120,
        targets=(Target("first_max_s", 10.0, "synthesis < 10 s per agent"),),
        size=25,
    ),
)


# --- one run ---------------------------------------------------------------------------------


@dataclass
class ScaleRun:
    status: str  # ok, timeout, error
    outcome: str
    wall_s: float
    maxrss_mib: float
    run_s: float | None
    ticks: int | None
    syntheses: list[dict]
    message: str = ""

    def figures(self) -> dict[str, float | int | None]:
        """This run's figures: counts, first syntheses, resyntheses (seconds)."""
        first: dict[str, float] = {}
        resyntheses: list[float] = []
        for s in self.syntheses:
            if s["agent"] in first:
                resyntheses.append(s["time_s"])
            else:
                first[s["agent"]] = s["time_s"]
        times = [s["time_s"] for s in self.syntheses]
        return {
            "wall_s": self.wall_s,
            "run_s": self.run_s,
            "maxrss_mib": self.maxrss_mib,
            "ticks": self.ticks,
            "syntheses": len(self.syntheses),
            "resyntheses": len(resyntheses),
            "first_median_s": statistics.median(first.values()) if first else None,
            "first_max_s": max(first.values()) if first else None,
            "resynthesis_median_s": statistics.median(resyntheses) if resyntheses else None,
            "resynthesis_max_s": max(resyntheses) if resyntheses else None,
            "synthesis_max_s": max(times) if times else None,
        }


def scenario_file(case: ScaleCase, directory: Path) -> Path:
    """The case's scenario: its file, or the generated one written into `directory`."""
    if case.path is not None:
        return case.path
    assert case.generate is not None
    rows, cols, agents, seed, open_ = case.generate
    path = directory / f"{scalegen.scenario_name(rows, cols, agents, seed, open_)}.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(scalegen.scenario(rows, cols, agents, seed, open_))
    return path


def parse_worker_output(stdout: str) -> tuple[list[dict], dict | None]:
    """The streamed synthesis lines and the end line (None when the run was cut short)."""
    syntheses, end = [], None
    for line in stdout.splitlines():
        if not line.startswith("{"):
            continue
        record = json.loads(line)
        if record.get("type") == "synthesis":
            syntheses.append(record)
        elif record.get("type") == "end":
            end = record
    return syntheses, end


def run_once(case: ScaleCase, scenario: Path, limit_s: float) -> ScaleRun:
    cmd = [sys.executable, str(WORKER), str(scenario), "--coordination", case.coordination]
    if case.steps is not None:
        cmd += ["--steps", str(case.steps)]
    cmd += ["--collide"] * case.collide + ([] if case.layers is None else ["--layers", case.layers])
    child = run_child(cmd, limit_s, cwd=ROOT)
    syntheses, end = parse_worker_output(child.stdout)
    if child.killed:
        return ScaleRun("timeout", "timeout", child.wall_s, child.maxrss_mib, None, None,
                        syntheses, f"killed after {child.wall_s:.0f} s")  # fmt: skip
    if child.exit_code != 0 or end is None or end["outcome"] == "error":
        message = end["message"] if end else child.tail()
        return ScaleRun("error", "error", child.wall_s, child.maxrss_mib, None, None,
                        syntheses, message)  # fmt: skip
    return ScaleRun("ok", end["outcome"], child.wall_s, child.maxrss_mib, end["run_s"],
                    end.get("ticks"), syntheses, end["message"])  # fmt: skip


# --- a case: repeated runs, medians, targets -------------------------------------------------


@dataclass
class ScaleResult:
    case: ScaleCase
    status: str
    outcome: str
    runs: int
    figures: dict[str, float | int | None]
    #: target label -> (verdict met | MISSED | undecided, the figure)
    verdicts: dict[str, tuple[str, float | None]] = field(default_factory=dict)
    message: str = ""

    def to_json(self) -> dict:
        return {
            "case": self.case.name,
            "size": self.case.size,
            "coordination": self.case.coordination,
            "status": self.status,
            "outcome": self.outcome,
            "runs": self.runs,
            **self.figures,
            "targets": [
                {**asdict(t), "verdict": self.verdicts[t.label][0]} for t in self.case.targets
            ],
            "message": self.message,
        }


def _median(values: list) -> float | None:
    present = [v for v in values if v is not None]
    return statistics.median(present) if present else None


def judge(target: Target, value: float | None, complete: bool) -> str:
    """met or MISSED by the figure; a figure from a run cut short is only a lower bound, so
    below the limit it decides nothing, and no figure decides nothing either (the table says
    why: the run's status and message)."""
    if value is None:
        return "undecided"
    if value >= target.limit:
        return "MISSED"
    return "met" if complete else "undecided"


def measure_case(
    case: ScaleCase, directory: Path, repeat: int, scale: float, say, fast_s: float | None = None
) -> ScaleResult:
    """`repeat` runs, or one when `fast_s` is given and the first run took longer."""
    scenario = scenario_file(case, directory)
    runs: list[ScaleRun] = []
    while len(runs) < repeat:
        run = run_once(case, scenario, case.limit_s * scale)
        runs.append(run)
        f = run.figures()
        say(
            f"    run {len(runs)}: {run.outcome}  {run.wall_s:.2f} s wall, "
            f"{run.maxrss_mib:.0f} MiB, {f['syntheses']} syntheses"
            + ("" if f["resynthesis_max_s"] is None else
               f", resynthesis median {f['resynthesis_median_s']:.3f} / max "
               f"{f['resynthesis_max_s']:.3f} s")
            + (f"  ({run.message})" if run.status != "ok" else "")
        )  # fmt: skip
        if run.status != "ok" or (fast_s is not None and run.wall_s > fast_s):
            break
    ok = [r for r in runs if r.status == "ok"]
    chosen = ok or runs[-1:]
    per_run = [r.figures() for r in chosen]
    figures = {k: _median([f[k] for f in per_run]) for k in per_run[0]}
    for k in ("ticks", "syntheses", "resyntheses"):
        if figures[k] is not None:
            figures[k] = int(figures[k])
    complete = bool(ok) and len(ok) == len(runs)
    outcomes = {r.outcome for r in chosen}
    result = ScaleResult(
        case,
        "ok" if complete else runs[-1].status,
        outcomes.pop() if len(outcomes) == 1 else "inconsistent",
        len(runs),
        figures,
        message=runs[-1].message if not complete else "",
    )
    for t in case.targets:
        value = figures.get(t.metric)
        result.verdicts[t.label] = (judge(t, value, complete), value)
    return result


def select(quick: bool, only: str | None) -> list[ScaleCase]:
    cases = [c for c in CASES if c.quick or not quick]
    if only:
        pattern = re.compile(only)
        cases = [c for c in cases if pattern.search(c.name)]
    return cases


def run_cases(
    cases: list[ScaleCase],
    directory: Path,
    repeat: int,
    scale: float,
    say,
    fast_s: float | None = None,
) -> list[ScaleResult]:
    results = []
    for i, case in enumerate(cases, 1):
        say(f"[bold][{i}/{len(cases)}][/] scale {case.name} (limit {case.limit_s * scale:g} s)")
        results.append(measure_case(case, directory, repeat, scale, say, fast_s))
    return results


# --- output ----------------------------------------------------------------------------------

CSV_FIELDS = [
    "case", "size", "coordination", "status", "outcome", "runs", "wall_s", "run_s",
    "maxrss_mib", "ticks", "syntheses", "resyntheses", "first_median_s", "first_max_s",
    "resynthesis_median_s", "resynthesis_max_s", "synthesis_max_s", "targets", "message",
]  # fmt: skip


def csv_row(r: ScaleResult) -> dict[str, str]:
    out = {}
    for key, value in r.to_json().items():
        if key not in CSV_FIELDS:
            continue
        if key == "targets":
            value = "; ".join(f"{t['label']}: {t['verdict']}" for t in value)
        elif isinstance(value, float):
            value = f"{value:.4f}"
        out[key] = "" if value is None else str(value)
    return out


def csv_text(fields: list[str], rows: Iterable[dict[str, str]]) -> str:
    """A CSV file's text: the header, then the rows."""
    out = io.StringIO()
    w = csv.DictWriter(out, fieldnames=fields)
    w.writeheader()
    w.writerows(rows)
    return out.getvalue()


def write_csv(path: Path, results: list[ScaleResult]) -> None:
    """All rows, written whole or not at all (an interrupted run keeps the last file)."""
    write_atomically(path, csv_text(CSV_FIELDS, (csv_row(r) for r in results)))


def _fmt(v: float | int | None, unit: str = "s") -> str:
    if v is None:
        return ""
    if unit == "MiB":
        return f"{v:.0f}"
    if isinstance(v, int):
        return str(v)
    return f"{v * 1000:.1f} ms" if v < 1 else f"{v:.2f} s"


def table(results: list[ScaleResult], title: str) -> Table:
    t = Table(title=title, header_style="bold", pad_edge=False)
    t.add_column("case", no_wrap=True)
    for name in ("outcome", "wall", "MiB", "synth.", "first max", "resynth. median",
                 "resynth. max", "targets"):  # fmt: skip
        t.add_column(name, justify="left" if name in ("outcome", "targets") else "right")
    for r in results:
        f = r.figures
        outcome = r.outcome if r.status == "ok" else f"[yellow]{r.status}[/]"
        wall = _fmt(f["wall_s"]) if r.status == "ok" else f">{_fmt(f['wall_s'])}"
        marks = []
        for target in r.case.targets:
            verdict, value = r.verdicts[target.label]
            colour = {"met": "green", "MISSED": "bold red"}.get(verdict, "yellow")
            unit = "MiB" if target.metric == "maxrss_mib" else "s"
            figure = _fmt(value, unit) + (" MiB" if unit == "MiB" and value is not None else "")
            marks.append(f"[{colour}]{verdict}[/] {target.label} ({figure or 'no figure'})")
        t.add_row(
            r.case.name, outcome, wall, _fmt(f["maxrss_mib"], "MiB"),
            _fmt(f["syntheses"]), _fmt(f["first_max_s"]), _fmt(f["resynthesis_median_s"]),
            _fmt(f["resynthesis_max_s"]), "\n".join(marks),
        )  # fmt: skip
    return t


def summary_lines(results: list[ScaleResult]) -> list[str]:
    """One line per target: met / MISSED / undecided, with the figure."""
    lines = []
    for r in results:
        for t in r.case.targets:
            verdict, value = r.verdicts[t.label]
            unit = "MiB" if t.metric == "maxrss_mib" else "s"
            figure = _fmt(value, unit) + (" MiB" if unit == "MiB" and value is not None else "")
            why = f", {r.status}: {r.message}" if r.status != "ok" else ""
            lines.append(f"{verdict:9s} {r.case.name}: {t.label} ({figure or 'no figure'}{why})")
    return lines


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        description=__doc__.splitlines()[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="\n".join(__doc__.splitlines()[1:]),
    )
    p.add_argument("--quick", action="store_true", help="25x25 and the case studies only")
    p.add_argument("--only", metavar="REGEX", help="only cases whose name matches")
    p.add_argument("--repeat", type=int, default=3, help="runs per case (default 3)")
    p.add_argument("--limit-scale", type=float, default=1.0,
                   help="multiply every case's wall-time limit by this")  # fmt: skip
    p.add_argument("--out-dir", type=Path, default=ROOT / "build" / "bench")
    args = p.parse_args(argv)
    err = Console(stderr=True, highlight=False)
    pace_start = pace.pace_s()
    results = run_cases(select(args.quick, args.only), args.out_dir / "scenarios", args.repeat,
                        args.limit_scale, err.print)  # fmt: skip
    write_csv(args.out_dir / "scale.csv", results)
    console = Console(width=None if sys.stdout.isatty() else 180)
    console.print(table(results, "scale: whole runs, medians of runs"))
    for line in summary_lines(results):
        console.print(line, highlight=False, markup=False)
    console.print(pace.line(pace_start, pace.pace_s()), highlight=False, markup=False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
