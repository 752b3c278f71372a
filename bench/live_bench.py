"""The "live" part of `make bench` (issue 13): how soon a command goes out after the
observation that allows it, `teamsynth run --live` against `teamsynth robot-sim`, two
processes, on each transport, for the three case studies.

A command's latency is measured by the service: from the moment its transport received the
observation (the robot's arrival, its action done, or the report that cleared a held
waypoint) to the moment the command was written. It includes the reorder window (3 ms by
default: an observation waits that long for earlier-stamped ones) and the tick's blocks. A
resynthesis inside a tick delays that tick's commands: those show in the maximum, and the
syntheses' own times are reported beside, from the trace. Target: median under 10 ms.

    .venv/bin/python bench/live_bench.py            # all three, both transports
    .venv/bin/python bench/live_bench.py --quick    # door only
"""

from __future__ import annotations

import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

from teamsynth.io import write_atomically

BENCH = Path(__file__).resolve().parent
ROOT = BENCH.parent
OUT = ROOT / "build" / "bench"
CASES = ("door", "scouting", "chain")
TARGET_MS = 10.0


def teamsynth() -> list[str]:
    script = Path(sys.executable).with_name("teamsynth")
    if script.exists():
        return [str(script)]
    return [sys.executable, "-c", "from teamsynth.cli import main; main()"]


def live_run(case: str, transport: str, speed: float, workdir: Path) -> dict:
    """One live run; the service's end record with the syntheses' times added."""
    scenario = str(ROOT / "scenarios" / f"{case}.yaml")
    trace = workdir / f"{case}-{transport}.jsonl"
    url: list[str] = []
    if transport == "lcm":
        url = ["--lcm-url", f"udpm://239.255.76.67:{random.randint(20000, 60000)}?ttl=0"]
    service = [*teamsynth(), "run", scenario, "--live", transport, "-q", "--trace", str(trace)]
    sim = [*teamsynth(), "robot-sim", scenario, "--transport", transport, "--speed", str(speed)]
    sim += ["--timeout", "120"]
    if transport == "jsonl":  # two pipes: commands to the simulator, observations back
        to_sim_r, to_sim_w = os.pipe()
        to_service_r, to_service_w = os.pipe()
        s = subprocess.Popen([*service, *url], stdin=to_service_r, stdout=to_sim_w)
        r = subprocess.Popen([*sim, *url], stdin=to_sim_r, stdout=to_service_w)
        for fd in (to_sim_r, to_sim_w, to_service_r, to_service_w):
            os.close(fd)
    else:
        s = subprocess.Popen([*service, *url], stdout=subprocess.DEVNULL)
        r = subprocess.Popen([*sim, *url], stdout=subprocess.DEVNULL)
    s.wait(timeout=180)
    r.wait(timeout=30)
    lines = [json.loads(line) for line in trace.read_text().splitlines()]
    end = lines[-1]
    end["synthesis_times_s"] = [
        e["time_s"]
        for line in lines
        if line.get("type") == "tick"
        for e in line["events"]
        if e["event"] == "synthesis" and "time_s" in e
    ]
    end["returncode"] = s.returncode
    return end


def bench_part(quick: bool, out_dir: Path | None, say: Callable[[str], None]) -> dict:
    """Every case on both transports; the figures as lines, and as JSON in out_dir."""
    cases = CASES[:1] if quick else CASES
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for transport in ("jsonl", "lcm"):
            for case in cases:
                say(f"live: {case} over {transport}")
                end = live_run(case, transport, 10.0, Path(tmp))
                rows.append({"case": case, "transport": transport, **end})
    lines = ["live (issue 13): command latency after the observation that allows it, ms"]
    for row in rows:
        syntheses = row["synthesis_times_s"]
        lines.append(
            f"  {row['case']:9} {row['transport']:5} {row['outcome']:10} "
            f"{row.get('commands', 0):4} commands: median {1000 * row['latency_median_s']:.1f}, "
            f"p90 {1000 * row['latency_p90_s']:.1f}, max {1000 * row['latency_max_s']:.1f}; "
            f"{len(syntheses)} syntheses, median "
            f"{1000 * statistics.median(syntheses) if syntheses else 0:.0f} ms"
        )
    medians = [row["latency_median_s"] * 1000 for row in rows]
    met = all(m < TARGET_MS for m in medians)
    lines.append(
        f"  target: median under {TARGET_MS:g} ms: {'met' if met else 'MISSED'} "
        f"(worst median {max(medians):.1f} ms)"
    )
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
        write_atomically(out_dir / "live.json", json.dumps(rows, indent=1) + "\n")
    return {"rows": rows, "lines": lines, "met": met}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the door only")
    parser.add_argument("--out-dir", type=Path, default=OUT)
    args = parser.parse_args(argv)
    part = bench_part(args.quick, args.out_dir, lambda line: print(line, file=sys.stderr))
    print("\n".join(part["lines"]))
    return 0 if part["met"] else 1


if __name__ == "__main__":
    sys.exit(main())
