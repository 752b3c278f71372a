"""The built-in backend: SLUGS's GR(1) game solved in-process on CUDD (dd.cudd)."""

from __future__ import annotations

import time
from dataclasses import dataclass

from teamsynth.errors import SynthesisTimeout
from teamsynth.slugs.slugsin import Spec
from teamsynth.synth import cudd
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
            sym = build(spec, reorder=options.reorder)
            it = winning_set(sym, options.recycle, options.timeout, options.progress)
            ok = realizable(sym, it.winning, options.semantics is Semantics.ROBOTICS)
            solved = time.monotonic()
            sizes = Sizes(sizes.variables, winning_bdd_nodes=cudd.node_count(it.winning))
            if not ok:
                return SynthResult(
                    Verdict.UNREALIZABLE,
                    self.name,
                    options.semantics,
                    sizes,
                    Timings(solved - start),
                    log=f"{it.outer_iterations} outer iterations",
                )
            strategy = None
            if options.explicit:
                # Reordering pays during the fixpoints; extraction only cofactors, where
                # a reorder between steps costs more than it saves (SLUGS also turns it off).
                cudd.set_reordering(sym.mgr, False)
                deadline = None if options.timeout is None else start + options.timeout

                def timeout_check() -> None:
                    if deadline is not None and time.monotonic() > deadline:
                        raise SynthesisTimeout(
                            f"strategy extraction did not finish within {options.timeout:g} s"
                        )

                strategy = extract(sym, it, timeout_check)
                strategy = _with_meta(strategy, spec, options)
                sizes = Sizes(sizes.variables, sizes.winning_bdd_nodes, len(strategy.nodes))
            return SynthResult(
                Verdict.REALIZABLE,
                self.name,
                options.semantics,
                sizes,
                Timings(solved - start, time.monotonic() - solved),
                strategy=strategy,
                symbolic=SymbolicStrategy(sym, it),
                log=f"{it.outer_iterations} outer iterations",
            )
        except SynthesisTimeout as e:
            return SynthResult(
                Verdict.TIMEOUT,
                self.name,
                options.semantics,
                sizes,
                Timings(time.monotonic() - start),
                message=e.message,
            )


def _with_meta(a, spec: Spec, options: SynthOptions):
    import dataclasses
    import hashlib

    from teamsynth import __version__

    meta = {
        "generator": f"teamsynth {__version__} builtin",
        "semantics": options.semantics.value,
        "spec_sha256": hashlib.sha256(spec.text.encode()).hexdigest() if spec.text else None,
    }
    return dataclasses.replace(a, meta=meta)
