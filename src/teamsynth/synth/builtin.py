"""The built-in backend: SLUGS's GR(1) game solved in-process on CUDD (dd.cudd)."""

from __future__ import annotations

import dataclasses
import hashlib
import time
from dataclasses import dataclass

from teamsynth import __version__
from teamsynth.errors import SynthesisTimeout
from teamsynth.slugs.automaton import Automaton
from teamsynth.slugs.slugsin import Spec
from teamsynth.synth import cudd
from teamsynth.synth.deadline import Deadline
from teamsynth.synth.fixpoint import WinningIterates, realizable, winning_set
from teamsynth.synth.result import Semantics, Sizes, SynthOptions, SynthResult, Timings, Verdict
from teamsynth.synth.strategy import extract
from teamsynth.synth.symbolic import SymbolicSpec, build


@dataclass(frozen=True)
class SymbolicStrategy:
    """The engine's result kept in memory: the BDDs, for stepping or resynthesis later."""

    spec: SymbolicSpec
    iterates: WinningIterates


class BuiltinBackend:
    name = "builtin"
    semantics = frozenset(Semantics)

    def solve(self, spec: Spec, options: SynthOptions) -> SynthResult:
        sizes = Sizes(variables=len(spec.inputs) + len(spec.outputs))
        if spec.extra:
            names = ", ".join(f"[{name}]" for name, _ in spec.extra)
            return SynthResult(
                Verdict.UNSUPPORTED,
                self.name,
                options.semantics,
                sizes,
                message=f"the built-in engine does not solve specs with {names}; "
                "use --backend slugs",
            )
        start = time.monotonic()
        try:
            return self._solve(spec, options, sizes, start, Deadline(options.timeout))
        except SynthesisTimeout as e:
            return SynthResult(
                Verdict.TIMEOUT,
                self.name,
                options.semantics,
                sizes,
                Timings(time.monotonic() - start),
                message=e.message,
            )

    def _solve(
        self, spec: Spec, options: SynthOptions, sizes: Sizes, start: float, deadline: Deadline
    ) -> SynthResult:
        sym = build(spec, reorder=options.reorder)
        it = winning_set(sym, options.recycle, deadline, options.progress)
        robotics = options.semantics is Semantics.ROBOTICS
        ok = realizable(sym, it.winning, robotics)
        solved = time.monotonic()
        sizes = dataclasses.replace(sizes, winning_bdd_nodes=cudd.node_count(it.winning))
        log = f"{it.outer_iterations} outer iterations"
        # Reordering pays during the fixpoints; extraction only cofactors, where a reorder
        # between steps costs more than it saves (SLUGS turns it off there too).
        cudd.set_reordering(sym.mgr, False)
        if not ok:
            counter = None
            if options.counterstrategy:
                from teamsynth.synth.counterstrategy import counterstrategy

                if options.progress is not None:
                    options.progress("counterstrategy")
                counter = _with_meta(counterstrategy(sym, robotics, deadline), spec, options)
            return SynthResult(
                Verdict.UNREALIZABLE,
                self.name,
                options.semantics,
                sizes,
                Timings(solved - start, time.monotonic() - solved),
                counterstrategy=counter,
                log=log,
            )
        strategy = None
        if options.explicit:
            if options.progress is not None:
                options.progress("strategy extraction")
            strategy = _with_meta(extract(sym, it, deadline), spec, options)
            sizes = dataclasses.replace(sizes, strategy_nodes=len(strategy.nodes))
        return SynthResult(
            Verdict.REALIZABLE,
            self.name,
            options.semantics,
            sizes,
            Timings(solved - start, time.monotonic() - solved),
            strategy=strategy,
            symbolic=SymbolicStrategy(sym, it),
            log=log,
        )


def _with_meta(a: Automaton, spec: Spec, options: SynthOptions) -> Automaton:
    """Provenance added to an automaton's own "teamsynth" keys (which it keeps)."""
    meta = {
        **a.meta,
        "generator": f"teamsynth {__version__} builtin",
        "semantics": options.semantics.value,
        "spec_sha256": hashlib.sha256(spec.text.encode()).hexdigest() if spec.text else None,
    }
    return dataclasses.replace(a, meta=meta)
