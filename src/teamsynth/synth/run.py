"""Synthesize a spec file end to end: load, solve with a backend, write the automata."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path

from teamsynth.io import write_atomically
from teamsynth.slugs.automaton import automaton_to_json
from teamsynth.slugs.load import load_spec
from teamsynth.synth.backend import get_backend
from teamsynth.synth.result import SynthOptions, SynthResult, Verdict
from teamsynth.view.terminal import result_summary


def synthesize_file(
    spec_path: str,
    options: SynthOptions,
    backend: str = "builtin",
    strategy_path: str | None = None,
    counterstrategy_path: str | None = None,
    progress: Callable[[str], None] | None = None,
) -> tuple[SynthResult, dict]:
    """Solve `spec_path`; write strategy/counterstrategy where asked. Returns result, summary."""
    spec = load_spec(spec_path)
    engine = get_backend(backend)
    result = engine.solve(spec, dataclasses.replace(options, progress=progress))
    summary = result_summary(result, spec_path)
    if strategy_path and result.strategy is not None:
        write_atomically(Path(strategy_path), automaton_to_json(result.strategy))
        summary["strategy"] = strategy_path
    if counterstrategy_path and result.counterstrategy is not None:
        write_atomically(Path(counterstrategy_path), automaton_to_json(result.counterstrategy))
        summary["counterstrategy"] = counterstrategy_path
    if result.verdict is Verdict.REALIZABLE and counterstrategy_path:
        summary["message"] = "realizable: no counterstrategy to write"
    return result, summary
