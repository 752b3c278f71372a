"""The built-in backend: SLUGS's GR(1) game solved in-process on CUDD (dd.cudd)."""

from __future__ import annotations

import dataclasses
import hashlib
import time
from collections.abc import Callable
from dataclasses import dataclass

from teamsynth import __version__, budget
from teamsynth.budget import Budget
from teamsynth.errors import SynthesisTimeout
from teamsynth.slugs.automaton import Automaton
from teamsynth.slugs.slugsin import Spec
from teamsynth.synth import cudd, influence
from teamsynth.synth.backend import Capabilities, CheckedBackend
from teamsynth.synth.fixpoint import Layers, WinningIterates, realizable, winning_set
from teamsynth.synth.order import adopt_if_smaller, following, formula_orders
from teamsynth.synth.result import Semantics, Sizes, SynthOptions, SynthResult, Timings, Verdict
from teamsynth.synth.strategy import extract
from teamsynth.synth.symbolic import SymbolicSpec, build, memory_guard


@dataclass(frozen=True)
class SymbolicStrategy:
    """The engine's result kept in memory: the BDDs, for stepping or resynthesis later."""

    spec: SymbolicSpec
    iterates: WinningIterates


class BuiltinBackend(CheckedBackend):
    name = "builtin"
    capabilities = Capabilities(semantics=frozenset(Semantics), in_memory=True)

    def decide(self, spec: Spec, options: SynthOptions) -> SynthResult:
        sizes = Sizes(variables=len(spec.inputs) + len(spec.outputs))
        start = time.monotonic()
        # the caller's budget may have started earlier (a command's covers its parsing)
        limits = budget.current().within(options.timeout, options.progress)
        try:
            with limits.active():
                return self._solve(spec, options, sizes, start, limits)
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
        self, spec: Spec, options: SynthOptions, sizes: Sizes, start: float, deadline: Budget
    ) -> SynthResult:
        if options.start_order is not None:
            # the order an earlier solve settled on, kept: reordering again from it can cost
            # more than the solve (Digit's belief spec 13 s instead of 1.6 s)
            sym = build(spec, reorder=False, order=following(options.start_order, spec))
        else:
            orders = formula_orders(spec) if options.static_order else []
            # with reordering on, an order read off the formulas must first prove itself
            # (order.KEEP); with it off, the static order is the one to start from
            fixed = orders[0] if orders and not options.reorder else None
            sym = build(spec, reorder=options.reorder, order=fixed)
            if orders and options.reorder:
                adopt_if_smaller(sym, *orders)
        with memory_guard(sym.mgr):
            return self._decide(sym, spec, options, sizes, start, deadline)

    def _decide(
        self,
        sym: SymbolicSpec,
        spec: Spec,
        options: SynthOptions,
        sizes: Sizes,
        start: float,
        deadline: Budget,
    ) -> SynthResult:
        with deadline.running("solving"):
            robotics = options.semantics is Semantics.ROBOTICS
            smaller = influence.smaller_game(sym) if options.drop_irrelevant else None
            it = self._winning(sym if smaller is None else smaller.spec, sym, options, deadline)
            ok = realizable(sym, it.winning, robotics)
            if smaller is not None and (ok or smaller.exact):
                # the same iterates on every state a play reaches, from smaller relations
                it = dataclasses.replace(it, domain=smaller.domain, within=not smaller.exact)
            elif smaller is not None:  # lost without the dropped assumptions: ask the full game
                it = self._winning(sym, sym, options, deadline)
                ok = realizable(sym, it.winning, robotics)
        solved = time.monotonic()
        if it.complete:  # else `winning` only bounds the winning set: no size to report
            sizes = dataclasses.replace(sizes, winning_bdd_nodes=cudd.node_count(it.winning))
        log = f"{it.outer_iterations} outer iterations"
        # Reordering pays during the fixpoints; extraction only cofactors, where a reorder
        # between steps costs more than it saves (SLUGS turns it off there too).
        cudd.set_reordering(sym.mgr, False)
        if not ok:
            counter = None
            if options.counterstrategy:
                from teamsynth.synth.counterstrategy import counterstrategy

                with deadline.running("computing the counterstrategy"):
                    found = counterstrategy(sym, robotics, deadline)
                counter = with_provenance(found, spec.text, options)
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
            with deadline.running("extracting the strategy"):
                found = extract(sym, it, deadline)
            strategy = with_provenance(found, spec.text, options)
            sizes = dataclasses.replace(sizes, strategy_nodes=len(strategy.nodes))
        return SynthResult(
            Verdict.REALIZABLE,
            self.name,
            options.semantics,
            sizes,
            Timings(solved - start, time.monotonic() - solved),
            strategy=strategy,
            # the verdict-only route leaves no layers to step a controller by
            symbolic=None if _verdict_only(options) else SymbolicStrategy(sym, it),
            log=log,
            verdict_only=_verdict_only(options),
        )

    def _winning(
        self, game: SymbolicSpec, sym: SymbolicSpec, options: SynthOptions, deadline: Budget
    ) -> WinningIterates:
        """The fixpoints on `game` (`sym` itself or a smaller game of it)."""
        robotics = options.semantics is Semantics.ROBOTICS
        return winning_set(
            game,
            options.recycle,
            deadline,
            _outer_iterations(deadline),
            early=options.early_fixpoints,
            per_goal=options.z_per_goal,
            lost=_lost(sym, robotics) if options.stop_when_lost else None,
            layers=_layers(options),
        )


def _verdict_only(options: SynthOptions) -> bool:
    return options.verdict_only and not options.explicit


def _layers(options: SynthOptions) -> Layers:
    if _verdict_only(options):
        return Layers.NONE
    return Layers(options.strategy_layers or Layers.SLUGS.value)


def _lost(sym: SymbolicSpec, robotics: bool) -> Callable[[cudd.Function], bool]:
    """Whether the initial condition already fails on an iterate (which bounds W from above).
    Only ENV_INIT's states matter to it, and Z cut down to them first is a much smaller BDD
    to quantify (ENV_INIT mentions inputs only, so the cut commutes with ∃ out)."""
    return lambda z: not realizable(sym, z & sym.env_init, robotics)


def _outer_iterations(deadline: Budget) -> Callable[[str], None]:
    """The fixpoints' progress callback: of their steps, a user can follow the outer one."""

    def note(step: str) -> None:
        if step.startswith("Z"):
            deadline.noting(step)

    return note


def with_provenance(a: Automaton, text: str | None, options: SynthOptions) -> Automaton:
    """Provenance added to an automaton's own "teamsynth" keys (which it keeps); `text` is
    the spec's slugsin, hashed (None where no text was made)."""
    meta = {
        **a.meta,
        "generator": f"teamsynth {__version__} builtin",
        "semantics": options.semantics.value,
        "spec_sha256": hashlib.sha256(text.encode()).hexdigest() if text else None,
    }
    return dataclasses.replace(a, meta=meta)
