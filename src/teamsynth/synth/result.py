"""What a synthesis run returns, whichever backend ran it."""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal, get_args

from teamsynth.errors import InvariantViolation
from teamsynth.slugs.automaton import Automaton

if TYPE_CHECKING:  # both import this module: names for the annotation only
    from teamsynth.synth.assignable_graph import AssignableStrategy
    from teamsynth.synth.builtin import SymbolicStrategy
    from teamsynth.synth.graph import GraphStrategy


class Verdict(enum.Enum):
    REALIZABLE = "realizable"
    UNREALIZABLE = "unrealizable"
    TIMEOUT = "timeout"
    BACKEND_ERROR = "backend error"
    UNSUPPORTED = "unsupported"

    @property
    def exit_code(self) -> int:
        """CLI exit code: 0 realizable, 1 unrealizable, 2 the tool could not decide."""
        return {Verdict.REALIZABLE: 0, Verdict.UNREALIZABLE: 1}.get(self, 2)


class Semantics(enum.Enum):
    #: every initial input allowed by ENV_INIT has a SYS_INIT output that wins
    STANDARD = "standard"
    #: SLUGS's --sysInitRoboticsSemantics: every state allowed by both init sections wins
    ROBOTICS = "robotics"


#: the strategy layers a solve can be asked for (`SynthOptions.strategy_layers`), by the names
#: the engine's `fixpoint.Layers` gives them (a test keeps the two equal)
StrategyLayers = Literal["slugs", "attractor"]
STRATEGY_LAYERS: tuple[StrategyLayers, ...] = get_args(StrategyLayers)


@dataclass(frozen=True)
class SynthOptions:
    semantics: Semantics = Semantics.STANDARD
    #: build the explicit automaton (the strategy/counterstrategy in SLUGS's JSON schema)
    explicit: bool = True
    counterstrategy: bool = False
    #: warm-start the inner fixpoints from the previous outer iteration (same verdict, fewer steps)
    recycle: bool = True
    #: end an inner fixpoint as soon as its target repeats, skip priming X when A_i = TRUE and
    #: reuse the primed copy of a set (same iterates, one CPre fewer per loop)
    early_fixpoints: bool = True
    #: shrink Z after each guarantee rather than after all of them (same W, fewer rounds)
    z_per_goal: bool = True
    #: stop the outer loop once the initial states are lost (same verdict; no winning set)
    stop_when_lost: bool = True
    #: only the verdict is wanted (a realizability check): the fixpoints find W by a route
    #: with fewer steps (synth/fixpoint.py, `_middle_attractor`) and keep no strategy layers,
    #: and the result carries no strategy. Ignored where `explicit` asks for one
    verdict_only: bool = False
    #: the strategy layers: "slugs", SLUGS's, so that an extracted automaton is SLUGS's own;
    #: "attractor", that faster route's, a winning strategy whose moves may differ
    #: (synth/fixpoint.py, `Layers`); None, SLUGS's, unless the use has a default of its own
    #: (a run's controllers stepped on BDDs take the attractor route's: runtime/resynthesis.py)
    strategy_layers: StrategyLayers | None = None
    #: solve a spec without inputs by explicit graph search where one is at hand (same
    #: verdict and automaton as the fixpoints, in milliseconds: see synth/graph.py)
    graph: bool = True
    #: run the fixpoints without the variables that cannot influence the game where that is
    #: exact (the same verdict, and winning states wherever a play goes; where assumptions
    #: about them are dropped, the strategy may pick other winning moves: synth/influence.py)
    drop_irrelevant: bool = True
    reorder: bool = True
    #: use the variable order read off the formulas (integers compared with each other
    #: interleaved, see synth/order.py), without dynamic reordering, where it proves smaller
    static_order: bool = True
    #: build the BDDs in this variable order (top first) instead of the static or CUDD's
    #: own, reordering on as `reorder` says: resynthesis passes the order the agent's last
    #: solve ended with (see `reuse_order`); names the spec lacks are ignored
    start_order: tuple[str, ...] | None = None
    #: resynthesis starts each agent's solve from the variable order its previous solve
    #: settled on (same verdict; CUDD's reorderings are not found again)
    reuse_order: bool = True
    timeout: float | None = None
    slugs_path: str | None = None
    #: called now and then with a short note of what the backend is doing (for progress bars)
    progress: Callable[[str], None] | None = field(default=None, compare=False)


@dataclass(frozen=True)
class Sizes:
    variables: int
    winning_bdd_nodes: int | None = None
    strategy_nodes: int | None = None


@dataclass(frozen=True)
class Timings:
    realizability_s: float = 0.0
    extraction_s: float = 0.0

    @property
    def total_s(self) -> float:
        return self.realizability_s + self.extraction_s


@dataclass(frozen=True)
class SynthResult:
    """Verdict plus evidence. Realizable means a strategy is attached (explicit or symbolic),
    unless only the verdict was asked for (`verdict_only`)."""

    verdict: Verdict
    backend: str
    semantics: Semantics
    sizes: Sizes
    timings: Timings = field(default_factory=Timings)
    strategy: Automaton | None = None
    #: the builtin engine's strategy in memory: the BDDs of its fixpoints, or the solved graph
    #: of an input-free game (synth/graph.py); None from a backend that only returns files
    #: or an assignable spec solved by explicit search (synth/assignable_graph.py)
    symbolic: SymbolicStrategy | GraphStrategy | AssignableStrategy | None = None
    counterstrategy: Automaton | None = None
    log: str = ""
    message: str = ""
    #: solved for the verdict alone (SynthOptions.verdict_only): no strategy, though realizable
    verdict_only: bool = False

    def __post_init__(self) -> None:
        proof = self.strategy is not None or self.symbolic is not None or self.verdict_only
        if self.verdict is Verdict.REALIZABLE and not proof:
            raise InvariantViolation("a realizable result must carry a strategy")
        if self.verdict is not Verdict.REALIZABLE and self.strategy is not None:
            raise InvariantViolation(f"a {self.verdict.value} result cannot carry a strategy")

    def summary(self, source: str) -> dict[str, Any]:
        """What `synthesize` reports of the result of solving `source`, as plain data (the
        --json object, and the rows the terminal renders)."""
        return {
            "spec": source,
            "verdict": self.verdict.value,
            "backend": self.backend,
            "semantics": self.semantics.value,
            "variables": self.sizes.variables,
            "winning_bdd_nodes": self.sizes.winning_bdd_nodes,
            "strategy_nodes": self.sizes.strategy_nodes,
            "realizability_s": round(self.timings.realizability_s, 4),
            "extraction_s": round(self.timings.extraction_s, 4),
            "message": self.message or None,
        }
