"""The "explain" part of the bench (issue 12): on every unrealizable corpus spec, the CPU
time of `teamsynth explain` (core, the assumptions it needs, the environment's play) against
the builtin engine's realizability check of the same spec, with the issue's target of 20x.

Each spec is measured in a fresh process (`python bench/explain_bench.py --one PATH
SEMANTICS`): the child times, by process_time, the check (BuiltinBackend as `synthesize
--check-only` solves: explicit off, verdict only) and then the explanation, each from the
parsed spec, and prints them as JSON; the parent runs it
through bench/child.py like every other part. The figures are medians over `repeat` children.

    .venv/bin/python bench/explain_bench.py                 # every unrealizable spec
    .venv/bin/python bench/explain_bench.py --only 16x16    # a few
    .venv/bin/python bench/run.py --no-grid --no-scale      # the bench runs it too
"""

from __future__ import annotations

import argparse
import csv
import json
import re
import statistics
import sys
import time
from pathlib import Path

BENCH = Path(__file__).resolve().parent
ROOT = BENCH.parent
CORPUS = ROOT.parent / "shared" / "corpus"
OUT = ROOT / "build" / "bench"
#: the issue's bound: an explanation within this many times the realizability check
TARGET_RATIO = 20.0


def one(path: Path, semantics: str) -> dict:
    """In the child: both timings of one spec."""
    from teamsynth.explain.explanation import ExplainOptions, explain
    from teamsynth.explain.sources import spec_subject
    from teamsynth.synth.builtin import BuiltinBackend
    from teamsynth.synth.result import Semantics, SynthOptions

    subject = spec_subject(path)
    robotics = semantics == "robotics"
    options = SynthOptions(semantics=Semantics(semantics), explicit=False, verdict_only=True)
    start = time.process_time()
    verdict = BuiltinBackend().solve(subject.spec, options).verdict.value
    check_s = time.process_time() - start
    start = time.process_time()
    e = explain(subject, ExplainOptions(robotics=robotics))
    explain_s = time.process_time() - start
    return {
        "verdict": verdict,
        "check_cpu_s": check_s,
        "explain_cpu_s": explain_s,
        "solves": e.solves,
        "guarantees": len(e.guarantees),
        "assumptions": len(e.assumptions),
        "clauses": len(subject.clauses),
    }


def cases(only: str | None, corpus: Path = CORPUS) -> list[tuple[Path, str]]:
    table = corpus / "verdicts.tsv"
    if not table.exists():
        return []
    with table.open() as f:
        rows = [r for r in csv.DictReader(f, delimiter="\t") if r["verdict"] == "unrealizable"]
    found = []
    for r in rows:
        if only and not re.search(only, r["file"]):
            continue
        paths = sorted(corpus.glob(f"*/{r['file']}"))
        if paths:
            found.append((paths[0], r["semantics"]))
    return found


def bench_part(
    only: str | None, repeat: int, limit_s: float, say, corpus: Path = CORPUS
) -> list[dict]:
    """Every case measured; a row per case (`ratio`: explain / check, medians)."""
    from child import run_child

    rows = []
    todo = cases(only, corpus)
    for i, (path, semantics) in enumerate(todo, 1):
        say(f"[{i}/{len(todo)}] explain {path.name} ({semantics})")
        runs = []
        for _ in range(repeat):
            cmd = [sys.executable, str(Path(__file__)), "--one", str(path), semantics]
            child = run_child(cmd, limit_s, cwd=ROOT)
            if child.exit_code != 0:
                runs = []
                rows.append({"file": path.name, "semantics": semantics,
                             "error": "timeout" if child.killed else child.tail()})  # fmt: skip
                break
            runs.append(json.loads(child.stdout))
        if not runs:
            continue
        check = statistics.median(r["check_cpu_s"] for r in runs)
        spent = statistics.median(r["explain_cpu_s"] for r in runs)
        rows.append({
            "file": path.name, "semantics": semantics, **runs[0],
            "check_cpu_s": round(check, 4), "explain_cpu_s": round(spent, 4),
            "ratio": round(spent / check, 2) if check > 0 else None,
        })  # fmt: skip
    return rows


def lines(rows: list[dict]) -> list[str]:
    out = ["explain (issue 12): CPU s of the explanation vs the realizability check, "
           f"target <= {TARGET_RATIO:g}x"]  # fmt: skip
    for r in rows:
        if "error" in r:
            out.append(f"  {r['file']} ({r['semantics']}): {r['error']}")
            continue
        ok = "ok" if r["ratio"] is not None and r["ratio"] <= TARGET_RATIO else "MISSED"
        out.append(
            f"  {r['file']} ({r['semantics']}): check {r['check_cpu_s']:.3f} s, explain "
            f"{r['explain_cpu_s']:.3f} s = {r['ratio']}x {ok}; core {r['guarantees']} of "
            f"{r['clauses']} clauses + {r['assumptions']} assumptions, {r['solves']} solves"
        )
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--one", nargs=2, metavar=("PATH", "SEMANTICS"), help=argparse.SUPPRESS)
    p.add_argument("--only", metavar="REGEX")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--timeout", type=float, default=1800.0, help="per child, wall seconds")
    p.add_argument("--output", type=Path, default=OUT / "explain.json")
    args = p.parse_args(argv)
    if args.one:
        print(json.dumps(one(Path(args.one[0]), args.one[1])))
        return 0
    sys.path.insert(0, str(BENCH))
    rows = bench_part(args.only, args.repeat, args.timeout, lambda s: print(s, file=sys.stderr))
    from teamsynth.io import write_atomically

    write_atomically(args.output, json.dumps(rows, indent=1) + "\n")
    print("\n".join(lines(rows)))
    return 1 if any("error" in r or (r["ratio"] or 0) > TARGET_RATIO for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
