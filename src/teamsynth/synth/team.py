"""Synthesize every agent of a scenario: compile, solve, and write each agent's files."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from teamsynth.compiler.compile import compile_agent
from teamsynth.io import write_atomically
from teamsynth.scenario.model import Scenario
from teamsynth.slugs.automaton import automaton_to_json
from teamsynth.synth.agent import solve_agent
from teamsynth.synth.backend import get_backend
from teamsynth.synth.result import SynthOptions, SynthResult


@dataclass(frozen=True)
class AgentOutcome:
    agent: str
    result: SynthResult
    #: the files written for this agent: structured slugs, slugsin and (if realizable) JSON
    files: tuple[Path, ...]
    #: all the agent took: compiling its texts, solving, writing its files (wall seconds)
    seconds: float = 0.0


def synthesize_team(
    scenario: Scenario,
    out_dir: Path,
    options: SynthOptions,
    backend: str = "builtin",
    progress: Callable[[str], None] | None = None,
) -> tuple[AgentOutcome, ...]:
    """Each agent on its synthesis-time map (no hidden obstacle known), in scenario order."""
    engine = get_backend(backend)
    outcomes = []
    for agent in scenario.agents:
        if progress is not None:
            progress(agent.name)
        began = time.monotonic()
        compiled = compile_agent(scenario, agent.name)
        structured = compiled.structured
        slugsin = compiled.slugsin()
        result = solve_agent(
            compiled, engine, dataclasses.replace(options, progress=progress), slugsin
        )
        base = out_dir / agent.name
        files = [base.with_suffix(".structuredslugs"), base.with_suffix(".slugsin")]
        write_atomically(files[0], structured)
        write_atomically(files[1], slugsin)
        if result.strategy is not None:
            files.append(base.with_suffix(".json"))
            write_atomically(files[2], automaton_to_json(result.strategy))
        outcomes.append(AgentOutcome(agent.name, result, tuple(files), time.monotonic() - began))
    return tuple(outcomes)


def compile_team(scenario: Scenario) -> dict[str, str]:
    """Each agent's structured slugs on its synthesis-time map, by agent name (scenario order)."""
    return {a.name: compile_agent(scenario, a.name).structured for a in scenario.agents}
