"""Solve one compiled agent: by graph search where that is exact, else with the backend.

An agent spec without inputs is a one-player game; the builtin engine solves it on the
explicit graph built from the world (`spec.graph`, `synth.graph`), which makes no text and
no BDD. Every other spec, and every other backend, goes the usual way: the compiled
structured slugs, compiled to slugsin, parsed, solved.
"""

from __future__ import annotations

from teamsynth.compiler.compile import CompiledAgent
from teamsynth.compiler.graph import graph_game
from teamsynth.slugs.slugsin import parse_slugsin
from teamsynth.synth.backend import Backend
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.graph import solve_graph
from teamsynth.synth.result import SynthOptions, SynthResult, Verdict


def by_graph(compiled: CompiledAgent, backend: Backend, options: SynthOptions) -> bool:
    """Whether `solve_agent` takes the graph search for this spec (`compile_agent`'s own:
    a spec extended afterwards, as the assignable one is, is solved from its text)."""
    return options.graph and isinstance(backend, BuiltinBackend) and not compiled.encoding.inputs


def solve_agent(
    compiled: CompiledAgent, backend: Backend, options: SynthOptions, text: str | None = None
) -> SynthResult:
    """The agent's verdict and strategy; `text`, the slugsin where it was made anyway."""
    if by_graph(compiled, backend, options):
        result = solve_graph(graph_game(compiled), options, text)
        # a counterstrategy is the fixpoint engine's to build
        if result.verdict is not Verdict.UNREALIZABLE or not options.counterstrategy:
            return result
    spec = parse_slugsin(compiled.slugsin() if text is None else text, compiled.source)
    return backend.solve(spec, options)
