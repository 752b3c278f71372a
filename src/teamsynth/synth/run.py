"""Synthesize a spec file end to end: load, solve with a backend, write the automata."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from teamsynth.budget import Budget
from teamsynth.slugs.automaton import write_automaton
from teamsynth.slugs.load import load_spec
from teamsynth.synth.backend import get_backend
from teamsynth.synth.result import SynthOptions, SynthResult, Verdict


def synthesize_file(
    spec_path: str,
    options: SynthOptions,
    backend: str = "builtin",
    strategy_path: str | None = None,
    counterstrategy_path: str | None = None,
    progress: Callable[[str], None] | None = None,
) -> tuple[SynthResult, dict]:
    """Solve `spec_path`; write strategy/counterstrategy where asked. Returns result, summary.

    `options.timeout` counts from this call: reading, compiling and parsing the spec share it
    with the solve, and a timeout before the solve raises SynthesisTimeout naming the phase.
    """
    limits = Budget(options.timeout, progress)
    with limits.active():
        spec = load_spec(spec_path)
        engine = get_backend(backend)
        # what is left, for a backend that only takes a number (slugs' subprocess)
        solving = dataclasses.replace(options, timeout=limits.remaining(), progress=progress)
        result = engine.solve(spec, solving)
    summary = result.summary(spec_path)
    if strategy_path and result.strategy is not None:
        write_automaton(strategy_path, result.strategy)
        summary["strategy"] = strategy_path
    if counterstrategy_path and result.counterstrategy is not None:
        write_automaton(counterstrategy_path, result.counterstrategy)
        summary["counterstrategy"] = counterstrategy_path
    if result.verdict is Verdict.REALIZABLE and counterstrategy_path:
        summary["message"] = "realizable: no counterstrategy to write"
    return result, summary
