"""One scale run in a fresh process: load a scenario and simulate it, as `teamsynth simulate`.

Run by bench/scale.py as `python bench/scale_worker.py SCENARIO.yaml [--coordination MODE]
[--cycles N] [--steps N] [--collide] [--layers slugs|attractor]`, so that peak memory (read by the
parent from this process's rusage) belongs to one run. The synthesis times come from the
trace's `synthesis` events (`time_s`), the interface that stays put while the runtime's
internals change. Prints JSON Lines:

- `{"type": "synthesis", "tick", "agent", "objective", "verdict", "time_s"}` for each
  synthesis, as soon as its tick is recorded (so a run killed at its time limit still tells
  what it had done);
- last, `{"type": "end", "outcome", "message", "ticks", "run_s"}`, `run_s` being the wall
  seconds of loading the scenario and simulating it (no interpreter start-up); on a
  TeamsynthError the outcome is "error" and the message says why.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from teamsynth.synth.result import StrategyLayers


def _emit(line: dict) -> None:
    sys.stdout.write(json.dumps(line) + "\n")
    sys.stdout.flush()


def _synthesis_lines(tick, _world) -> None:
    for e in tick.events:
        if e["event"] == "synthesis":
            _emit(
                {
                    "type": "synthesis",
                    "tick": tick.tick,
                    "agent": e["agent"],
                    "objective": e.get("objective", ""),
                    "verdict": e.get("verdict", ""),
                    "time_s": e["time_s"],
                }
            )


def run(
    path: Path,
    coordination: str,
    cycles: int,
    steps: int | None,
    collide: bool = False,
    layers: StrategyLayers | None = None,
) -> dict:
    """Simulate, streaming synthesis lines; returns the end line. `collide`: every pair of
    agents can collide, whatever the scenario says (a scenario's `collisions:` for each)."""
    from teamsynth.errors import TeamsynthError
    from teamsynth.runtime.executor import RunOptions, simulate
    from teamsynth.scenario.load import load_scenario
    from teamsynth.scenario.model import CollisionRule
    from teamsynth.synth.result import SynthOptions

    start = time.perf_counter()
    synth = SynthOptions(strategy_layers=layers)
    options = RunOptions(cycles=cycles, steps=steps, coordination=coordination, synth=synth)
    try:
        scenario = load_scenario(path)
        if collide:
            names = [a.name for a in scenario.agents]
            rules = tuple(
                CollisionRule(frozenset((a, b)), True)
                for i, a in enumerate(names)
                for b in names[i + 1 :]
            )
            scenario = dataclasses.replace(scenario, collisions=rules)
        result = simulate(scenario, options, on_tick=_synthesis_lines)
    except TeamsynthError as e:
        return {"type": "end", "outcome": "error", "message": str(e),
                "run_s": time.perf_counter() - start}  # fmt: skip
    return {
        "type": "end",
        "outcome": result.outcome.value,
        "message": result.message,
        "ticks": result.trace.end.get("ticks"),
        "run_s": time.perf_counter() - start,
    }


def main(argv: list[str] | None = None) -> int:
    from teamsynth.synth.result import STRATEGY_LAYERS

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", type=Path)
    p.add_argument("--coordination", default="resynthesis", choices=("resynthesis", "assignable"))
    p.add_argument("--cycles", type=int, default=2)
    p.add_argument("--steps", type=int, default=None)
    p.add_argument("--collide", action="store_true", help="every pair of agents can collide")
    p.add_argument("--layers", default=None, choices=STRATEGY_LAYERS)
    args = p.parse_args(argv)
    _emit(run(args.scenario, args.coordination, args.cycles, args.steps, args.collide, args.layers))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
