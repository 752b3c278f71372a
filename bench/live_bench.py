"""The "live" part of `make bench` (issue 13): how soon a command goes out after the
observation that allows it, `teamsynth run --live` against `teamsynth robot-sim`, two
processes, on each transport, for the three case studies.

A command's latency is measured by the service: from the moment its transport received the
observation (the robot's arrival, its action done, or the report that cleared a held
waypoint, or the landing of the synthesis a held agent waited for) to the moment the command
was written. It includes the reorder window (3 ms by default: an observation waits that long
for earlier-stamped ones) and the tick's blocks. A resynthesis runs in a worker thread
(live/pending.py): the agents it concerns hold, the others keep turning, and the commands
sent while one is pending are counted apart ("while pending"); the syntheses' own times are
reported beside, from the trace. Target: median under 10 ms. Each figure is the median of
`--repeat` runs (3).

The cases: the three case studies, door-belief (Digit models the quadcopter through belief:
syntheses of a second or more), and door-belief-three, door-belief with a third agent, a
pusher patrolling the west room's first column, which no synthesis for the door concerns
(Digit, nearer, is the one sent): its commands are the ones sent while Digit's synthesis is
pending.

    .venv/bin/python bench/live_bench.py            # every case, both transports
    .venv/bin/python bench/live_bench.py --quick    # door only, once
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
CASES = ("door", "scouting", "chain", "door-belief", "door-belief-three")
#: cases made from a shipped scenario with an agent added (YAML under its `agents:`)
ADDED_AGENTS = {
    "door-belief-three": (
        "door-belief",
        "  pusher:\n    capabilities: [push]\n    motion: omni\n    start: 66\n"
        "    patrol: [66, 15]\n",
    )
}
TARGET_MS = 10.0


def teamsynth() -> list[str]:
    script = Path(sys.executable).with_name("teamsynth")
    if script.exists():
        return [str(script)]
    return [sys.executable, "-c", "from teamsynth.cli import main; main()"]


def scenario_file(case: str, workdir: Path) -> Path:
    if case not in ADDED_AGENTS:
        return ROOT / "scenarios" / f"{case}.yaml"
    base, agent = ADDED_AGENTS[case]
    path = workdir / f"{case}.yaml"
    text = (ROOT / "scenarios" / f"{base}.yaml").read_text()
    path.write_text(text.rstrip("\n") + "\n" + agent)  # `agents:` is the file's last section
    return path


def live_run(case: str, transport: str, speed: float, workdir: Path) -> dict:
    """One live run; the service's end record with the syntheses' times added."""
    scenario = str(scenario_file(case, workdir))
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


def median_row(case: str, transport: str, runs: list[dict]) -> dict:
    """The runs' figures, each the median over the runs (the outcomes all kept)."""

    def med(key: str) -> float:
        values = [r[key] for r in runs if key in r]
        return statistics.median(values) if values else 0.0

    keys = ("commands", "latency_median_s", "latency_p90_s", "latency_max_s")
    pending = ("pending_commands", "pending_latency_median_s", "pending_latency_max_s")
    return {
        "case": case,
        "transport": transport,
        "outcomes": [r["outcome"] for r in runs],
        "runs": len(runs),
        **{k: med(k) for k in (*keys, *pending)},
        "syntheses": med("syntheses"),
        "synthesis_median_s": statistics.median(
            statistics.median(r["synthesis_times_s"] or [0]) for r in runs
        ),
        "synthesis_max_s": statistics.median(max(r["synthesis_times_s"] or [0]) for r in runs),
        "load_average": os.getloadavg()[0],
    }


def bench_part(
    quick: bool, out_dir: Path | None, say: Callable[[str], None], repeat: int = 3
) -> dict:
    """Every case on both transports, `repeat` runs each; the figures as lines, and as JSON
    in out_dir."""
    cases = CASES[:1] if quick else CASES
    repeat = 1 if quick else repeat
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for transport in ("jsonl", "lcm"):
            for case in cases:
                runs = []
                for i in range(repeat):
                    say(f"live: {case} over {transport} ({i + 1}/{repeat})")
                    runs.append(live_run(case, transport, 10.0, Path(tmp)))
                rows.append(median_row(case, transport, runs))
    lines = [
        "live (issue 13): command latency after the observation that allows it, ms "
        f"(medians of {repeat} runs)"
    ]
    for row in rows:
        done = "/".join(sorted(set(row["outcomes"])))
        pending = (
            f"; while pending {row['pending_commands']:.0f}: median "
            f"{1000 * row['pending_latency_median_s']:.1f}, "
            f"max {1000 * row['pending_latency_max_s']:.1f}"
            if row["pending_commands"]
            else ""
        )
        lines.append(
            f"  {row['case']:17} {row['transport']:5} {done:10} "
            f"{row['commands']:4.0f} commands: median {1000 * row['latency_median_s']:.1f}, "
            f"p90 {1000 * row['latency_p90_s']:.1f}, max {1000 * row['latency_max_s']:.1f}"
            f"{pending}; {row['syntheses']:.0f} syntheses, median "
            f"{1000 * row['synthesis_median_s']:.0f} ms, longest "
            f"{1000 * row['synthesis_max_s']:.0f} ms; load {row['load_average']:.1f}"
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
    parser.add_argument("--quick", action="store_true", help="the door only, once")
    parser.add_argument("--repeat", type=int, default=3, help="runs per case (medians)")
    parser.add_argument("--out-dir", type=Path, default=OUT)
    args = parser.parse_args(argv)
    say = lambda line: print(line, file=sys.stderr)  # noqa: E731
    part = bench_part(args.quick, args.out_dir, say, args.repeat)
    print("\n".join(part["lines"]))
    return 0 if part["met"] else 1


if __name__ == "__main__":
    sys.exit(main())
