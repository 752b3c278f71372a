"""Solve with the built-in engine and insist that every strategy passes the verifier."""

from __future__ import annotations

from teamsynth.slugs.slugsin import Spec
from teamsynth.synth.builtin import BuiltinBackend
from teamsynth.synth.result import SynthOptions, SynthResult, Verdict
from teamsynth.synth.verify import verify


def solve_verified(spec: Spec, options: SynthOptions | None = None) -> SynthResult:
    result = BuiltinBackend().solve(spec, options or SynthOptions())
    if result.verdict is Verdict.REALIZABLE:
        report = verify(spec, result.strategy, result.semantics)
        assert report.ok, report.summary() + "\n" + "\n".join(map(str, report.problems))
    return result
