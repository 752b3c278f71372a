"""`make bench`: realizability time, explicit-extraction time and peak memory of the built-in
engine, on the shared corpus (against SLUGS's CPU times) and on a grid family generated here
(bench/gridgen.py) at growing sizes; then the "scale" part (bench/scale.py): whole runtime
runs of generated team scenarios and of the case studies, against the issue's targets.

Every measurement runs in a fresh process (`bench/worker.py`, `bench/scale_worker.py`, or the
slugs binary); its CPU time and peak RSS come from that child's rusage (os.wait4). Each
measurement is repeated (`--repeat`; by default 3 times when the first run took under 5 s,
once otherwise) and the median is reported. SLUGS's figures are measured in the same run when
TEAMSYNTH_SLUGS names a slugs binary, else taken from the corpus's verdicts.tsv. Tables go to
the terminal; the figures to build/bench/bench[-quick].{csv,json}, scale[-quick].csv and a
picture bench[-quick].png, written after every spec so an interrupted run keeps them.

    .venv/bin/python bench/run.py --quick          # under three minutes
    .venv/bin/python bench/run.py                  # everything; long
    .venv/bin/python bench/run.py --only 24x24 --repeat 1 --no-grid --no-scale
"""

from __future__ import annotations

import argparse
import csv
import datetime as dt
import json
import math
import os
import re
import statistics
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

from rich.console import Console
from rich.table import Table

from teamsynth.io import write_atomically

BENCH = Path(__file__).resolve().parent
ROOT = BENCH.parent
CORPUS = Path(__file__).resolve().parents[2] / "shared" / "corpus"
OUT = ROOT / "build" / "bench"
WORKER = BENCH / "worker.py"

sys.path.insert(0, str(BENCH))
import gridgen  # noqa: E402  (bench/ is not a package)
import pace  # noqa: E402
import scale  # noqa: E402
import slugs_side  # noqa: E402
from child import run_child  # noqa: E402

#: a first run shorter than this (wall seconds) is repeated 3 times by default
FAST_S = 5.0
#: the issue's targets, (SLUGS needs more than this many CPU seconds, ratio SLUGS/teamsynth
#: at least this), the first band that applies: 10x above 10 s, 3x from 1 s to 10 s
TARGET_BANDS = ((10.0, 10.0), (1.0, 3.0))
TARGET_S = TARGET_BANDS[-1][0]
#: --quick: a representative few corpus specs (small ones, and the 1-10 s band)
QUICK_CORPUS = (
    "firefighting.slugsin",
    "networks.slugsin",
    "two_customer_waiter.txt",
    "fastslow__fastslow_ICRA.slugsin",
    "cinderella_stepmother_n5c2_6_by_4.slugsin",
    "specification_debugging_examples__multi_robot_scenario.structuredslugs",
    "moving_obstacle_8x8_0glitches.slugsin",
    "moving_obstacle_16x16_4glitches.slugsin",
    "moving_obstacle_24x24_7glitches.slugsin",
    "moving_obstacle_24x24_8glitches.slugsin",
)
#: --quick: explicit extraction only where SLUGS's own extraction took at most this
QUICK_EXPLICIT_MAX_S = 2.0
GRID_SIZES = {"static": [4, 8, 16, 32, 64, 128, 256], "moving": [4, 8, 16, 32, 64]}
QUICK_GRID_SIZES = {"static": [4, 8, 16, 32], "moving": [4, 8, 16]}
#: grids whose explicit strategy is extracted: all sizes (until one times out), or in --quick:
QUICK_GRID_EXPLICIT_MAX = 8
STRUCTURED_SUFFIXES = (".structuredslugs", ".structureslugs")  # sic: one SLUGS example
SLUGSIN_SUFFIXES = (".slugsin", ".txt")


# --- what is measured ----------------------------------------------------------------------


@dataclass(frozen=True)
class Slugs:
    """SLUGS's row of verdicts.tsv. `check_s` may be a lower bound ('>108': did not finish)."""

    verdict: str
    check_s: float | None
    check_lower_bound: bool
    explicit_s: float | None


@dataclass(frozen=True)
class Case:
    suite: str  # "corpus" or "grid"
    name: str
    path: Path
    kind: str  # "slugsin" or "structured"
    slugs: Slugs | None = None
    family: str = ""
    size: int | None = None


@dataclass
class Run:
    """One child process: its report (the worker's JSON) and its rusage."""

    status: str  # ok, timeout, error
    report: dict
    wall_s: float
    child_cpu_s: float
    maxrss_mib: float
    message: str = ""

    @property
    def cpu_s(self) -> float | None:
        """Parse + solve CPU seconds, as the worker measured them (no interpreter start-up)."""
        if "solve_cpu_s" not in self.report:
            return None
        return self.report.get("parse_cpu_s", 0.0) + self.report["solve_cpu_s"]


@dataclass
class Measure:
    """The median of a case's repeated runs in one mode."""

    status: str
    verdict: str
    runs: int
    wall_s: float | None = None
    cpu_s: float | None = None
    child_cpu_s: float | None = None
    maxrss_mib: float | None = None
    realizability_s: float | None = None
    extraction_s: float | None = None
    parse_cpu_s: float | None = None
    compile_cpu_s: float | None = None
    strategy_nodes: int | None = None
    winning_bdd_nodes: int | None = None
    message: str = ""


@dataclass
class Row:
    case: Case
    check: Measure | None = None
    explicit: Measure | None = None
    explicit_skipped: str = ""  # why extraction was not run (CSV)
    explicit_skip_code: str = ""  # the same, in a word (table)
    notes: list[str] = field(default_factory=list)
    #: SLUGS run side by side in this bench run (TEAMSYNTH_SLUGS), else None
    slugs_measured: Slugs | None = None

    @property
    def slugs(self) -> Slugs | None:
        """SLUGS's figures: measured in this run when they were, else verdicts.tsv's."""
        return self.slugs_measured or self.case.slugs

    @property
    def slugs_source(self) -> str:
        if self.slugs_measured is not None:
            return "measured"
        return "verdicts.tsv" if self.case.slugs is not None else ""


# --- the corpus ------------------------------------------------------------------------------


def _seconds(text: str) -> tuple[float | None, bool]:
    text = text.strip()
    if not text:
        return None, False
    if text.startswith(">"):
        return float(text[1:]), True
    return float(text), False


def slugs_table(semantics: str, corpus: Path = CORPUS) -> dict[str, Slugs]:
    """verdicts.tsv rows for `semantics`, by file name (empty when the corpus is absent)."""
    table = corpus / "verdicts.tsv"
    if not table.exists():
        return {}
    out = {}
    with table.open(newline="") as f:
        for row in csv.DictReader(f, delimiter="\t"):
            if row["semantics"] != semantics:
                continue
            check, bound = _seconds(row.get("slugs_check_cpu_s") or "")
            explicit, _ = _seconds(row.get("slugs_explicit_cpu_s") or "")
            out[row["file"]] = Slugs(row["verdict"], check, bound, explicit)
    return out


def structured_compiler_available() -> bool:
    try:
        from teamsynth.slugs import structured
    except ImportError:
        return False
    return callable(getattr(structured, "compile_structured", None))


def corpus_cases(
    semantics: str, structured_twins: bool, notes: list[str], corpus: Path = CORPUS
) -> list[Case]:
    """Every corpus spec. Structured files with a .slugsin twin (the same spec, compiled by
    SLUGS's own compiler) are left out unless `structured_twins`; they then borrow the twin's
    SLUGS row when they have none of their own."""
    if not corpus.is_dir():
        notes.append(f"corpus not found at {corpus}: corpus part skipped")
        return []
    rows = slugs_table(semantics, corpus)
    structured = structured_compiler_available()
    if not structured:
        notes.append(
            "teamsynth.slugs.structured.compile_structured missing: structured specs skipped"
        )
    cases = []
    for path in sorted(corpus.glob("*/*")):
        if path.suffix in SLUGSIN_SUFFIXES:
            kind = "slugsin"
        elif path.suffix in STRUCTURED_SUFFIXES and structured:
            kind = "structured"
            twin = path.with_suffix(".slugsin")
            if twin.exists() and not structured_twins:
                continue
        else:
            continue
        slugs = rows.get(path.name)
        if slugs is None and kind == "structured":
            slugs = rows.get(path.with_suffix(".slugsin").name)
        cases.append(Case("corpus", path.name, path, kind, slugs))
    return cases


def grid_cases(directory: Path, families: dict[str, list[int]]) -> list[Case]:
    cases = []
    for family, sizes in families.items():
        for path, n in zip(
            gridgen.write_family(directory, sizes, moving=family == "moving"), sizes, strict=True
        ):
            cases.append(Case("grid", path.stem, path, "slugsin", None, family, n))
    return cases


# --- running one measurement -----------------------------------------------------------------


def run_worker(mode: str, case: Case, semantics: str, timeout: float | None) -> Run:
    """One fresh child; CPU time and peak RSS from its own rusage (os.wait4)."""
    cmd = [sys.executable, str(WORKER), mode, case.kind, str(case.path), "--semantics", semantics]
    if timeout is not None:
        cmd += ["--timeout", f"{timeout:g}"]
    # the engine stops itself at `timeout`; the kill is for a single BDD operation that runs on
    hard = None if timeout is None else timeout + max(30.0, 0.25 * timeout)
    child = run_child(cmd, hard, cwd=ROOT)
    cpu, rss = child.cpu_s, child.maxrss_mib
    if child.killed:
        return Run("timeout", {}, child.wall_s, cpu, rss, f"killed after {child.wall_s:.0f} s")
    lines = [line for line in child.stdout.splitlines() if line.startswith("{")]
    if child.exit_code != 0 or not lines:
        return Run("error", {}, child.wall_s, cpu, rss, child.tail())
    report = json.loads(lines[-1])
    verdict = report.get("verdict", "error")
    status = {"timeout": "timeout", "error": "error", "backend error": "error"}.get(verdict, "ok")
    return Run(status, report, child.wall_s, cpu, rss, report.get("message", ""))


def _median(values: list[float | int | None]) -> float | None:
    present = [v for v in values if v is not None]
    return statistics.median(present) if present else None


def measure(case: Case, mode: str, args: argparse.Namespace, say) -> Measure:
    runs: list[Run] = []
    planned = args.repeat or 1
    while len(runs) < planned:
        run = run_worker(mode, case, args.semantics, args.timeout)
        runs.append(run)
        cpu = "—" if run.cpu_s is None else f"{run.cpu_s:.2f}"
        say(
            f"    {mode} #{len(runs)}: {run.report.get('verdict', run.status)}  "
            f"{run.wall_s:.2f} s wall, {cpu} s CPU, {run.maxrss_mib:.0f} MiB"
            + (f"  ({run.message})" if run.message and run.status != "ok" else "")
        )
        if run.status != "ok":
            break
        took = run.report.get("realizability_s", 0.0) + run.report.get("extraction_s", 0.0)
        if args.repeat is None and len(runs) == 1 and took < FAST_S:
            planned = 3
    ok = [r for r in runs if r.status == "ok"]
    if not ok:
        last = runs[-1]
        return Measure(
            last.status,
            last.report.get("verdict", last.status),
            len(runs),
            wall_s=last.wall_s,
            cpu_s=last.cpu_s,
            child_cpu_s=last.child_cpu_s,
            maxrss_mib=last.maxrss_mib,
            message=last.message,
        )
    verdicts = {r.report["verdict"] for r in ok}
    field_of = lambda key: _median([r.report.get(key) for r in ok])  # noqa: E731
    nodes = field_of("strategy_nodes")
    win = field_of("winning_bdd_nodes")
    return Measure(
        "ok" if len(ok) == len(runs) else runs[-1].status,
        verdicts.pop() if len(verdicts) == 1 else "inconsistent",
        len(ok),
        wall_s=_median([r.wall_s for r in ok]),
        cpu_s=_median([r.cpu_s for r in ok]),
        child_cpu_s=_median([r.child_cpu_s for r in ok]),
        maxrss_mib=_median([r.maxrss_mib for r in ok]),
        realizability_s=field_of("realizability_s"),
        extraction_s=field_of("extraction_s"),
        parse_cpu_s=field_of("parse_cpu_s"),
        compile_cpu_s=field_of("compile_cpu_s"),
        strategy_nodes=None if nodes is None else int(nodes),
        winning_bdd_nodes=None if win is None else int(win),
        message=runs[-1].message if len(ok) != len(runs) else "",
    )


# --- comparing with SLUGS --------------------------------------------------------------------


def ratio(slugs_s: float | None, lower: bool, ours: Measure | None) -> tuple[float | None, str]:
    """slugs/teamsynth (> 1: teamsynth faster) and a relation: '=', '>=' or '<='."""
    if slugs_s is None or ours is None:
        return None, ""
    if ours.status == "ok" and ours.cpu_s:
        return slugs_s / ours.cpu_s, ">=" if lower else "="
    spent = ours.cpu_s or ours.child_cpu_s
    if ours.status == "timeout" and spent and not lower:
        return slugs_s / spent, "<="  # we had not finished by then
    return None, ""


def verdict_check(row: Row) -> str:
    """match, MISMATCH, new (SLUGS unknown) or '' (nothing to compare)."""
    s, m = row.slugs, row.check
    if m is None or m.verdict not in ("realizable", "unrealizable"):
        return ""
    if s is None:
        return ""
    if s.verdict not in ("realizable", "unrealizable"):
        return "new"
    return "match" if s.verdict == m.verdict else "MISMATCH"


def required_ratio(slugs_s: float) -> float | None:
    """The ratio SLUGS/teamsynth the issue asks for on a spec SLUGS needs `slugs_s` for."""
    for above, need in TARGET_BANDS:
        if slugs_s > above:
            return need
    return None


def target(row: Row) -> str:
    """The goal: 3x SLUGS's CPU time on corpus specs it needs 1-10 s for, 10x above."""
    s = row.slugs
    if row.case.suite != "corpus" or s is None or s.check_s is None:
        return ""
    need = required_ratio(s.check_s)
    if need is None:
        return ""
    r, rel = ratio(s.check_s, s.check_lower_bound, row.check)
    if r is None:
        return "missed"
    if rel == ">=":  # SLUGS did not finish: r is only a lower bound
        return "met" if r >= need else "undecided"
    return "met" if rel == "=" and r >= need else "missed"


# --- output ----------------------------------------------------------------------------------

CSV_FIELDS = [
    "suite", "spec", "family", "size", "semantics", "kind",
    "slugs_verdict", "verdict", "verdict_check",
    "check_runs", "check_status", "compile_cpu_s", "parse_cpu_s", "realizability_s", "check_cpu_s",
    "check_child_cpu_s", "check_maxrss_mib", "winning_bdd_nodes",
    "slugs_check_cpu_s", "check_ratio", "target",
    "explicit_runs", "explicit_status", "extraction_s", "explicit_cpu_s",
    "explicit_child_cpu_s", "explicit_maxrss_mib", "strategy_nodes",
    "slugs_explicit_cpu_s", "explicit_ratio", "message", "slugs_source",
]  # fmt: skip


def _num(v: float | int | None, digits: int = 3) -> str:
    if v is None:
        return ""
    return str(v) if isinstance(v, int) else f"{v:.{digits}f}"


def csv_row(row: Row, semantics: str) -> dict[str, str]:
    c, s, m, e = row.case, row.slugs, row.check, row.explicit
    slugs_check = (
        ""
        if s is None or s.check_s is None
        else ((">" if s.check_lower_bound else "") + f"{s.check_s:g}")
    )
    cr, crel = ratio(s and s.check_s, bool(s and s.check_lower_bound), m)
    er, erel = ratio(s and s.explicit_s, False, e)
    messages = [x.message for x in (m, e) if x is not None and x.message] + row.notes
    if row.explicit_skipped:
        messages.append(f"explicit skipped: {row.explicit_skipped}")
    return {
        "suite": c.suite, "spec": c.name, "family": c.family, "size": _num(c.size),
        "semantics": semantics, "kind": c.kind,
        "slugs_verdict": s.verdict if s else "", "verdict": m.verdict if m else "",
        "verdict_check": verdict_check(row),
        "check_runs": _num(m and m.runs), "check_status": m.status if m else "",
        "compile_cpu_s": _num(m and m.compile_cpu_s), "parse_cpu_s": _num(m and m.parse_cpu_s),
        "realizability_s": _num(m and m.realizability_s),
        "check_cpu_s": _num(m and m.cpu_s), "check_child_cpu_s": _num(m and m.child_cpu_s),
        "check_maxrss_mib": _num(m and m.maxrss_mib, 1),
        "winning_bdd_nodes": _num(m and m.winning_bdd_nodes),
        "slugs_check_cpu_s": slugs_check,
        "check_ratio": "" if cr is None else f"{'' if crel == '=' else crel}{cr:.3f}",
        "target": target(row),
        "explicit_runs": _num(e and e.runs), "explicit_status": e.status if e else "",
        "extraction_s": _num(e and e.extraction_s), "explicit_cpu_s": _num(e and e.cpu_s),
        "explicit_child_cpu_s": _num(e and e.child_cpu_s),
        "explicit_maxrss_mib": _num(e and e.maxrss_mib, 1),
        "strategy_nodes": _num(e and e.strategy_nodes),
        "slugs_explicit_cpu_s": _num(s and s.explicit_s, 2),
        "explicit_ratio": "" if er is None else f"{'' if erel == '=' else erel}{er:.3f}",
        "message": "; ".join(messages),
        "slugs_source": row.slugs_source,
    }  # fmt: skip


def write_csv(path: Path, rows: list[Row], semantics: str) -> None:
    write_atomically(path, scale.csv_text(CSV_FIELDS, (csv_row(r, semantics) for r in rows)))


def _secs(v: float | None) -> str:
    if v is None:
        return ""
    return f"{v:.3f}" if v < 10 else f"{v:.1f}"


def _ratio_cell(r: float | None, rel: str) -> str:
    if r is None:
        return ""
    text = f"{'' if rel == '=' else rel}{r:.2f}"
    return f"[green]{text}[/]" if r >= 1 and rel != "<=" else f"[red]{text}[/]"


def _status_cell(m: Measure | None, skipped: str = "") -> str:
    if m is None:
        return f"[dim]{skipped}[/]" if skipped else ""
    if m.status == "timeout":
        return "[yellow]timeout[/]"
    if m.status == "error" or m.verdict == "error":
        return "[red]error[/]"
    return ""


def short_name(c: Case) -> str:
    """The table's name: SLUGS's examples' folder prefixes (`a__b`) cut to the last part."""
    name = c.path.stem if c.path.suffix in (".slugsin", *STRUCTURED_SUFFIXES) else c.name
    if "__" in name:
        name = "…" + name.rsplit("__", 1)[1]
    return name + (" (structured)" if c.kind == "structured" else "")


def skip_code(why: str) -> str:
    if why.endswith("(--quick)"):
        return "quick"
    return {"not realizable": "—", "SLUGS time unknown": "n/a"}.get(why, "skip")


def table(rows: list[Row], title: str) -> Table:
    t = Table(title=title, show_lines=False, header_style="bold", pad_edge=False)
    t.add_column("spec", no_wrap=True, max_width=42, overflow="ellipsis")
    for name, justify in [
        ("verdict", "left"), ("vs SLUGS", "left"),
        ("real. s", "right"), ("CPU s", "right"), ("SLUGS s", "right"), ("×", "right"),
        ("MiB", "right"), ("extr. s", "right"), ("CPU s", "right"), ("SLUGS s", "right"),
        ("×", "right"), ("MiB", "right"), ("nodes", "right"), ("target", "left"),
    ]:  # fmt: skip
        t.add_column(name, justify=justify)  # type: ignore[arg-type]
    last_suite = None
    for row in rows:
        c, s, m, e = row.case, row.slugs, row.check, row.explicit
        if last_suite is not None and c.suite != last_suite:
            t.add_section()
        last_suite = c.suite
        vc = verdict_check(row)
        vc_cell = {"match": "[green]match[/]", "MISMATCH": "[bold red]MISMATCH[/]"}.get(vc, vc)
        verdict = m.verdict if m else ""
        if m is not None and m.status != "ok":
            verdict = _status_cell(m)
        slugs_check = (
            ""
            if s is None or s.check_s is None
            else ((">" if s.check_lower_bound else "") + _secs(s.check_s))
        )
        if s is not None and s.verdict == "unknown" and not slugs_check:
            slugs_check = "[dim]unknown[/]"
        cr, crel = ratio(s and s.check_s, bool(s and s.check_lower_bound), m)
        er, erel = ratio(s and s.explicit_s, False, e)
        tgt = {"met": "[green]✓ met[/]", "missed": "[bold red]✗ missed[/]"}.get(target(row), "")
        extr = _status_cell(e, row.explicit_skip_code) or _secs(e and e.extraction_s)
        t.add_row(
            short_name(c),
            verdict, vc_cell,
            _secs(m and m.realizability_s), _secs(m and m.cpu_s), slugs_check,
            _ratio_cell(cr, crel), _num(m and m.maxrss_mib, 0),
            extr, _secs(e and e.cpu_s), _secs(s and s.explicit_s), _ratio_cell(er, erel),
            _num(e and e.maxrss_mib, 0), _num(e and e.strategy_nodes),
            tgt,
        )  # fmt: skip
    return t


# --- main ------------------------------------------------------------------------------------


def explicit_plan(row: Row, args: argparse.Namespace, stopped: set[str]) -> str:
    """'' to extract, else why not."""
    c, s, m = row.case, row.case.slugs, row.check
    if args.no_explicit:
        return "--no-explicit"
    if m is None or m.status != "ok" or m.verdict != "realizable":
        return "not realizable" if m and m.verdict == "unrealizable" else "no verdict"
    if c.suite == "corpus":
        if s is None or s.explicit_s is None:
            return "SLUGS time unknown"
        if args.quick and s.explicit_s > QUICK_EXPLICIT_MAX_S:
            return f"SLUGS {s.explicit_s:g} s > {QUICK_EXPLICIT_MAX_S:g} s (--quick)"
        return ""
    if c.family in stopped:
        return "a smaller size timed out"
    if args.quick and (c.size or 0) > QUICK_GRID_EXPLICIT_MAX:
        return f"size > {QUICK_GRID_EXPLICIT_MAX} (--quick)"
    return ""


def parse_args(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        description=__doc__.splitlines()[0].strip("`: "),
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="\n".join(__doc__.splitlines()[1:]),
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help=f"a representative subset: {len(QUICK_CORPUS)} corpus specs, grids up to "
        f"{max(QUICK_GRID_SIZES['static'])}, the scale part's 25x25 and case studies, "
        "extraction only where it is fast, timeout 60 s (under 3 min)",
    )
    p.add_argument(
        "--timeout",
        type=float,
        default=None,
        help="per-measurement budget in wall seconds (default 300; 60 with --quick)",
    )
    p.add_argument(
        "--repeat",
        type=int,
        default=None,
        help=f"runs per measurement (default: 3 if the first took < {FAST_S:g} s, else 1; "
        "scale cases: 3)",
    )
    p.add_argument("--semantics", choices=("standard", "robotics"), default="standard")
    p.add_argument("--only", metavar="REGEX", help="only specs and scale cases whose name matches")
    p.add_argument("--corpus", type=Path, default=CORPUS, help=f"the corpus (default {CORPUS})")
    p.add_argument("--no-corpus", action="store_true", help="skip the shared corpus")
    p.add_argument("--no-grid", action="store_true", help="skip the generated grid family")
    p.add_argument("--no-scale", action="store_true",
                   help="skip the scale part (and the campaign, whole runs too)")  # fmt: skip
    p.add_argument("--no-campaign", action="store_true", help="skip the campaign part")
    p.add_argument("--no-explain", action="store_true",
                   help="skip the explain part (issue 12: explain vs the check, unrealizable "
                   "corpus specs; bench/explain_bench.py)")  # fmt: skip
    p.add_argument("--no-explicit", action="store_true", help="skip explicit extraction")
    p.add_argument("--no-plot", action="store_true", help="do not draw the picture")
    p.add_argument(
        "--slugs",
        metavar="PATH",
        default=os.environ.get("TEAMSYNTH_SLUGS") or None,
        help="run this slugs binary side by side (default $TEAMSYNTH_SLUGS; without either, "
        "SLUGS's figures come from verdicts.tsv)",
    )
    p.add_argument(
        "--sizes",
        metavar="N,N,...",
        help="grid sizes for both families (default static "
        f"{GRID_SIZES['static']}, moving {GRID_SIZES['moving']})",
    )
    p.add_argument(
        "--scale-limits",
        type=float,
        default=1.0,
        metavar="FACTOR",
        help="multiply every scale case's wall-time limit by FACTOR",
    )
    p.add_argument(
        "--structured-twins",
        action="store_true",
        help="also run structured corpus files that have a .slugsin twin",
    )
    p.add_argument("--out-dir", type=Path, default=OUT, help=f"where figures go (default {OUT})")
    p.add_argument("--output", type=Path, help="the specs' CSV (default OUT-DIR/bench.csv)")
    p.add_argument("--grid-dir", type=Path, help="where the grid specs go (default OUT-DIR/grids)")
    args = p.parse_args(argv)  # fmt: skip
    if args.timeout is None:
        args.timeout = 60.0 if args.quick else 300.0
    if args.repeat is not None and args.repeat < 1:
        p.error("--repeat must be at least 1")
    return args


def select_cases(args: argparse.Namespace, notes: list[str]) -> list[Case]:
    cases: list[Case] = []
    if not args.no_corpus:
        found = corpus_cases(args.semantics, args.structured_twins, notes, args.corpus)
        if args.quick:
            notes.append(f"--quick: {len(QUICK_CORPUS)} representative corpus specs of "
                         f"{len(found)}")  # fmt: skip
            found = [c for c in found if c.name in QUICK_CORPUS]
        cases += found
    if not args.no_grid:
        families = QUICK_GRID_SIZES if args.quick else GRID_SIZES
        if args.sizes:
            sizes = [int(x) for x in args.sizes.split(",") if x.strip()]
            families = {f: sizes for f in families}
        cases += grid_cases(args.grid_dir or args.out_dir / "grids", families)
    if args.only:
        pattern = re.compile(args.only)
        cases = [c for c in cases if pattern.search(c.name)]
    return cases


@dataclass
class Outputs:
    """Where this run's figures go; `save` rewrites them all (after every measurement)."""

    csv: Path
    scale_csv: Path
    json: Path
    png: Path
    meta: dict

    def save(self, rows: list[Row], semantics: str, scale_results: list) -> None:
        done = [r for r in rows if r.check is not None]
        write_csv(self.csv, done, semantics)
        scale.write_csv(self.scale_csv, scale_results)
        data = {
            **self.meta,
            "geometric_mean": geometric_mean(done),
            "specs": [csv_row(r, semantics) for r in done],
            "scale": [r.to_json() for r in scale_results],
        }
        write_atomically(self.json, json.dumps(data, indent=1) + "\n")


def outputs(args: argparse.Namespace, binary: str | None) -> Outputs:
    stem = "bench-quick" if args.quick else "bench"
    d = args.out_dir
    meta = {
        "title": f"teamsynth bench{' --quick' if args.quick else ''}, "
        f"{dt.datetime.now().isoformat(timespec='minutes')}, {args.semantics} semantics",
        "date": dt.date.today().isoformat(),
        "quick": args.quick,
        "semantics": args.semantics,
        "cpus": os.cpu_count(),
        "load_average": list(os.getloadavg()),
        "slugs_source": "measured" if binary else "verdicts.tsv",
        "slugs_binary": binary,
    }
    return Outputs(
        args.output or d / f"{stem}.csv",
        d / f"scale{'-quick' if args.quick else ''}.csv",
        d / f"{stem}.json",
        d / f"{stem}.png",
        meta,
    )


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    # a wide table; piped output (make bench > log) would otherwise be cut to 80 columns
    console = Console(width=None if sys.stdout.isatty() else 180)
    err = Console(stderr=True, highlight=False, width=None if sys.stderr.isatty() else 160)
    binary = None
    if args.slugs:
        from teamsynth.errors import TeamsynthError

        try:
            binary = slugs_side.slugs_binary(args.slugs)
        except TeamsynthError as e:
            err.print(f"error: {e}", markup=False)
            return 2
    notes: list[str] = []
    cases = select_cases(args, notes)
    scale_cases = [] if args.no_scale else scale.select(args.quick, args.only)
    out = outputs(args, binary)
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    err.print(
        f"[bold]teamsynth bench[/]: {len(cases)} specs, {len(scale_cases)} scale cases, "
        f"{args.semantics} semantics, timeout {args.timeout:g} s, {os.cpu_count()} CPUs, "
        f"load average {load}"
    )
    console.print(slugs_source_line(binary), markup=False, highlight=False)
    for note in notes:
        err.print(f"[dim]{note}[/]")
    base = run_worker("baseline", Case("-", "-", WORKER, "slugsin"), args.semantics, 60)
    err.print(f"[dim]worker baseline (interpreter + imports): {base.maxrss_mib:.0f} MiB, "
              f"{base.child_cpu_s:.2f} s CPU[/]")  # fmt: skip
    pace_start = pace.pace_s()
    err.print(f"[dim]machine pace at the start: {pace_start:.3f} s (bench/pace.py)[/]")
    rows: list[Row] = []
    scale_results: list = []
    campaign: dict | None = None
    live: dict | None = None
    started = time.monotonic()
    try:
        run_all(cases, args, rows, out, err, binary)
        run_scale(scale_cases, args, rows, scale_results, out, err)
        wanted = args.only is None or re.search(args.only, "campaign")
        if wanted and not (args.no_scale or args.no_campaign):  # issue 14: runs per minute
            import campaign_bench

            campaign = campaign_bench.bench_part(args.quick, args.out_dir, err.print)
        if not (args.no_explain or args.no_corpus):  # issue 12: explain within 20x the check
            import explain_bench

            quick = "8x8|16x16|baby|cinderella" if args.quick else None
            explained = explain_bench.bench_part(
                args.only or quick, 1, args.timeout, err.print, args.corpus
            )
            write_atomically(args.out_dir / "explain.json", json.dumps(explained, indent=1))
            for line in explain_bench.lines(explained):
                console.print(line, markup=False, highlight=False)
        live_wanted = args.only is None or re.search(args.only, "live")
        if live_wanted and not args.no_scale:  # issue 13: command latency, whole live runs
            import live_bench

            live = live_bench.bench_part(args.quick, args.out_dir, err.print)
    except KeyboardInterrupt:
        err.print("[yellow]interrupted: reporting what was measured[/]")
    rows = [r for r in rows if r.check is not None]
    pace_end = pace.pace_s()
    out.meta["pace_s"] = {"start": pace_start, "end": pace_end, "additions": pace.ADDITIONS}
    out.save(rows, args.semantics, scale_results)
    elapsed = time.monotonic() - started
    if rows:
        title = (
            f"teamsynth builtin vs SLUGS — {args.semantics} semantics, CPU seconds "
            "(× = SLUGS / teamsynth, > 1: teamsynth faster)"
        )
        console.print(table(rows, title))
        summary(console, rows, binary)
    if scale_results:
        console.print(scale.table(scale_results, "scale: whole runs (medians of runs)"))
        for line in scale.summary_lines(scale_results):
            console.print(line, markup=False, highlight=False)
    for line in campaign["lines"] if campaign else []:
        console.print(line, markup=False, highlight=False)
    for line in live["lines"] if live else []:
        console.print(line, markup=False, highlight=False)
    console.print(pace.line(pace_start, pace_end), markup=False, highlight=False)
    if not args.no_plot:
        import plot

        plot.draw(out.png, [csv_row(r, args.semantics) for r in rows],
                  [r.to_json() for r in scale_results], out.meta["title"])  # fmt: skip
    written = ", ".join(str(p) for p in (out.csv, out.scale_csv, out.json))
    drawn = "" if args.no_plot else f"; picture: {out.png}"
    console.print(f"[dim]{len(rows)} specs, {len(scale_results)} scale cases in "
                  f"{elapsed / 60:.1f} min; figures: {written}{drawn}[/]")  # fmt: skip
    return 1 if any(verdict_check(r) == "MISMATCH" for r in rows) else 0


def slugs_source_line(binary: str | None) -> str:
    if binary:
        return (f"SLUGS: run side by side in this bench ({binary}), a fresh process per spec, "
                "CPU time from its rusage: the ratios are measured")  # fmt: skip
    return ("SLUGS: no binary (TEAMSYNTH_SLUGS unset), so its CPU times are verdicts.tsv's, "
            "measured earlier on a machine of this kind, not in this run")  # fmt: skip


def run_all(
    cases: list[Case],
    args: argparse.Namespace,
    rows: list[Row],
    out: Outputs,
    err: Console,
    binary: str | None = None,
) -> None:
    """Measure every case in turn (and SLUGS beside it when `binary`), appending to `rows`
    and rewriting the figures after each."""
    stopped: set[str] = set()  # grid families whose extraction timed out at a smaller size
    compiled = args.out_dir / "slugsin"  # structured specs compiled for SLUGS
    for i, case in enumerate(cases, 1):
        s = case.slugs
        hint = "" if s is None else f"  (SLUGS: {s.verdict}, {s.check_s if s.check_s else '?'} s)"
        err.print(f"[bold][{i}/{len(cases)}][/] {case.suite} {case.name}{hint}")
        row = Row(case)
        rows.append(row)
        row.check = measure(case, "check", args, err.print)
        if binary:
            row.slugs_measured = slugs_beside(binary, case, "check", row.check, args, compiled,
                                              err.print)  # fmt: skip
        why = explicit_plan(row, args, stopped)
        if why:
            row.explicit_skipped = why
            row.explicit_skip_code = skip_code(why)
        else:
            row.explicit = measure(case, "explicit", args, err.print)
            if row.explicit.status != "ok" and case.suite == "grid":
                stopped.add(case.family)
            if binary and row.slugs_measured is not None:
                e = slugs_beside(binary, case, "explicit", row.explicit, args, compiled, err.print)
                row.slugs_measured = replace(row.slugs_measured, explicit_s=e.check_s)
        if verdict_check(row) == "MISMATCH" and row.slugs is not None:
            err.print(f"[bold red]    verdict MISMATCH: SLUGS says {row.slugs.verdict}[/]")
        out.save(rows, args.semantics, [])


def slugs_beside(
    binary: str,
    case: Case,
    mode: str,
    ours: Measure,
    args: argparse.Namespace,
    compiled: Path,
    say,
) -> Slugs:
    """SLUGS on the same spec, as many runs as ours had; its CPU time as `check_s`, a lower
    bound when it was killed at the budget."""
    path = slugs_side.slugsin_input(case.kind, case.path, compiled)
    run = slugs_side.measure_slugs(binary, path, mode, args.semantics, args.timeout,
                                   max(1, ours.runs))  # fmt: skip
    say(f"    SLUGS {mode}: {run.verdict}  {run.cpu_s:.2f} s CPU, {run.maxrss_mib:.0f} MiB"
        + (f"  ({run.message})" if run.message else ""))  # fmt: skip
    verdict = run.verdict if run.status == "ok" else "unknown"
    timed_out = run.status == "timeout"
    cpu = run.cpu_s if run.status in ("ok", "timeout") else None
    return Slugs(verdict, cpu, timed_out, None)


def run_scale(
    cases: list,
    args: argparse.Namespace,
    rows: list[Row],
    results: list,
    out: Outputs,
    err: Console,
) -> None:
    """The scale part, one case after another, saving the figures after each."""
    repeat = args.repeat or 3
    fast_s = 10.0 if args.quick else None  # --quick: a slow first run is not repeated
    for i, case in enumerate(cases, 1):
        limit = case.limit_s * args.scale_limits
        err.print(f"[bold][{i}/{len(cases)}][/] scale {case.name} (limit {limit:g} s)")
        results.append(scale.measure_case(case, args.out_dir / "scenarios", repeat,
                                          args.scale_limits, err.print, fast_s))  # fmt: skip
        out.save([r for r in rows if r.check is not None], args.semantics, results)


def geometric_mean(rows: list[Row]) -> float | None:
    """Of SLUGS/teamsynth over the specs a target applies to (bounds left out)."""
    ratios = [
        ratio(r.slugs.check_s, False, r.check)[0]
        for r in rows
        if target(r) and r.slugs and not r.slugs.check_lower_bound
    ]
    ratios = [x for x in ratios if x]
    if not ratios:
        return None
    return math.exp(sum(math.log(x) for x in ratios) / len(ratios))


def summary(console: Console, rows: list[Row], binary: str | None = None) -> None:
    mismatches = [r.case.name for r in rows if verdict_check(r) == "MISMATCH"]
    graded = [r for r in rows if target(r)]
    missed = [r.case.name for r in graded if target(r) == "missed"]
    if mismatches:
        console.print(f"[bold red]verdict mismatches with SLUGS: {', '.join(mismatches)}[/]")
    else:
        compared = sum(1 for r in rows if verdict_check(r) == "match")
        console.print(f"[green]verdicts: {compared} match SLUGS, no mismatch[/]")
    source = "measured in this run" if binary else "SLUGS's times from verdicts.tsv"
    if graded:
        mark = "[green]✓ met[/]" if not missed else "[bold red]✗ not met[/]"
        console.print(
            f"target (CPU time, {source}: ≥ 3× SLUGS on corpus specs it needs 1–10 s for, "
            f"≥ 10× above 10 s): {mark}, met on {len(graded) - len(missed)} of {len(graded)}"
            + (f"; missed on: {', '.join(missed)}" if missed else "")
        )
    geo = geometric_mean(rows)
    if geo is not None:
        console.print(f"geometric mean SLUGS/teamsynth over those specs ({source}): {geo:.2f}")


if __name__ == "__main__":
    raise SystemExit(main())
